// The scoring node's text marker must be readable in rviz/synil.rviz's default view while an arm
// demonstration runs: along the ray from that view's camera to the text (and to the corners of the
// text's box), no arm geometry may lie in the way, at any step of a demonstration by each scripted
// operator. The arm's bounding volume at a step is the axis-aligned box of the bounding spheres of
// its geoms (every body under `base` in config/mujoco/arm_can.xml, placed by MuJoCo's kinematics at
// the simulated joint positions); the camera is the Orbit view in rviz/synil.rviz.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "synil/core/package_paths.h"
#include "synil/ros/score_markers.h"
#include "synil/sim/arm_task.h"
#include "synil/sim/can_task.h"
#include "synil/sim/demonstrator.h"

namespace {

struct Camera {
  Eigen::Vector3d eye, forward, right, up;
};

// rviz's OrbitViewController: eye = focal + distance * (cos p cos y, cos p sin y, sin p).
Camera defaultRvizCamera() {
  const YAML::Node root = YAML::LoadFile(std::string(SYNIL_SOURCE_DIR) + "/rviz/synil.rviz");
  const YAML::Node view = root["Visualization Manager"]["Views"]["Current"];
  EXPECT_EQ(view["Class"].as<std::string>(), "rviz/Orbit");
  const double d = view["Distance"].as<double>(), p = view["Pitch"].as<double>(),
               y = view["Yaw"].as<double>();
  const Eigen::Vector3d focal(view["Focal Point"]["X"].as<double>(),
                              view["Focal Point"]["Y"].as<double>(),
                              view["Focal Point"]["Z"].as<double>());
  Camera c;
  c.eye = focal +
          d * Eigen::Vector3d(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), std::sin(p));
  c.forward = (focal - c.eye).normalized();
  c.right = c.forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  c.up = c.right.cross(c.forward);
  return c;
}

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  void add(const Eigen::Vector3d& centre, double radius) {
    lo = lo.cwiseMin(centre - Eigen::Vector3d::Constant(radius));
    hi = hi.cwiseMax(centre + Eigen::Vector3d::Constant(radius));
  }
};

// Whether the segment a -> b meets the box (slab method).
bool segmentHitsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector3d d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (a[k] < box.lo[k] || a[k] > box.hi[k]) return false;
      continue;
    }
    double ta = (box.lo[k] - a[k]) / d[k], tb = (box.hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// The text's centre and the corners of its box (two lines of the longest text, "p 100 middle"),
// facing the camera (TEXT_VIEW_FACING).
std::vector<Eigen::Vector3d> textPoints(const Camera& c) {
  const Eigen::Vector3d centre(synil::kDefaultTextPosition[0], synil::kDefaultTextPosition[1],
                               synil::kDefaultTextPosition[2]);
  const double halfHeight = synil::kDefaultTextHeight;                  // two lines
  const double halfWidth = 0.5 * 0.6 * synil::kDefaultTextHeight * 12;  // ~0.6 h per character
  std::vector<Eigen::Vector3d> points{centre};
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      points.push_back(centre + sx * halfWidth * c.right + sy * halfHeight * c.up);
  return points;
}

class ArmGeometry {
 public:
  ArmGeometry() {
    char error[1000] = "";
    model_ = mj_loadXML(synil::defaultArmModelPath().c_str(), nullptr, error, sizeof(error));
    if (!model_) throw std::runtime_error(error);
    data_ = mj_makeData(model_);
    const int base = mj_name2id(model_, mjOBJ_BODY, "base");
    for (int g = 0; g < model_->ngeom; ++g)
      if (model_->body_rootid[model_->geom_bodyid[g]] == base) geoms_.push_back(g);
  }
  ~ArmGeometry() {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  int geomCount() const { return static_cast<int>(geoms_.size()); }

  // One box per arm geom at joint positions q: its bounding sphere's (MuJoCo's geom_rbound).
  std::vector<Box> geomBoxesAt(const std::vector<double>& q) {
    const auto& names = synil::ArmTask::jointNames();
    for (size_t j = 0; j < names.size() && j < q.size(); ++j)
      data_->qpos[model_->jnt_qposadr[mj_name2id(model_, mjOBJ_JOINT, names[j].c_str())]] = q[j];
    mj_kinematics(model_, data_);
    std::vector<Box> boxes(geoms_.size());
    for (size_t i = 0; i < geoms_.size(); ++i)
      boxes[i].add(Eigen::Map<const Eigen::Vector3d>(data_->geom_xpos + 3 * geoms_[i]),
                   model_->geom_rbound[geoms_[i]]);
    return boxes;
  }

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::vector<int> geoms_;
};

}  // namespace

TEST(FeedbackView, TextIsInsideTheDefaultView) {
  const Camera c = defaultRvizCamera();
  const double halfFov = 0.5 * 0.785398;  // rviz (Ogre) default vertical field of view, 45 deg
  const double halfWidthFov = 19.5 * M_PI / 180.0;  // the render area's (see below)
  for (const Eigen::Vector3d& p : textPoints(c)) {
    const Eigen::Vector3d v = p - c.eye;
    const double depth = v.dot(c.forward);
    ASSERT_GT(depth, 0.0);
    EXPECT_LT(std::abs(std::atan2(v.dot(c.up), depth)), halfFov) << p.transpose();
    EXPECT_LT(std::abs(std::atan2(v.dot(c.right), depth)), halfWidthFov) << p.transpose();
  }
  // The legend and sparkline panel behind the bins: inside the view too, horizontally within
  // 19.5 deg (rviz/synil.rviz's render area measured under Xvfb: 615 x 708 px, so
  // atan(615 / 708 * tan 22.5 deg) = 19.8 deg); its labels' left edge included (kLegendLabelWidth
  // holds them, right-aligned).
  const Eigen::Vector3d origin(synil::kDefaultHistoryOrigin[0], synil::kDefaultHistoryOrigin[1],
                               synil::kDefaultHistoryOrigin[2]);
  for (double across : {0.0, synil::kFeedbackPanelWidth})
    for (double up : {0.0, synil::kHistoryHeight}) {
      const Eigen::Vector3d v = origin + Eigen::Vector3d(0.0, -across, up) - c.eye;
      const double depth = v.dot(c.forward);
      EXPECT_LT(std::abs(std::atan2(v.dot(c.up), depth)), halfFov) << across << " " << up;
      EXPECT_LT(std::abs(std::atan2(v.dot(c.right), depth)), 19.5 * M_PI / 180.0)
          << across << " " << up;
    }
  // Readable: two lines of kDefaultTextHeight seen from the camera span at least 2 deg (about
  // 35 px of an 800 px-high view).
  const double distance = (textPoints(c)[0] - c.eye).norm();
  EXPECT_GT(2.0 * synil::kDefaultTextHeight / distance, 2.0 * M_PI / 180.0);
}

TEST(FeedbackView, ArmNeverBlocksTheTextAlongTheViewRay) {
  const Camera c = defaultRvizCamera();
  const std::vector<Eigen::Vector3d> text = textPoints(c);
  ArmGeometry arm;
  ASSERT_GT(arm.geomCount(), 10);
  const auto operators = synil::loadOperatorParams(synil::defaultOperatorsPath());
  Box all;  // the arm's reach over every demonstration, to show it is not a trivial check
  for (const char* name : {"better_operator_1", "worse_operator_2"}) {
    synil::CanTask task(synil::defaultArmModelPath());
    synil::ScriptedOperator op(synil::findOperator(operators, name));
    const uint32_t seed = 3;
    synil::Observation obs = task.reset(seed);
    op.reset(seed);
    int steps = 0;
    for (; steps < synil::kHorizon && !task.success(); ++steps) {
      for (const Box& box : arm.geomBoxesAt(task.jointPositions())) {
        all.add(box.lo, 0.0), all.add(box.hi, 0.0);
        for (const Eigen::Vector3d& p : text)
          ASSERT_FALSE(segmentHitsBox(c.eye, p, box))
              << name << " step " << steps << ": an arm geom (box " << box.lo.transpose() << " .. "
              << box.hi.transpose() << ") is between the camera and the text point "
              << p.transpose();
      }
      obs = task.step(op.act(obs));
    }
    EXPECT_GT(steps, 50) << name;
  }
  // The arm does move through the space in front of the camera (the box is not degenerate).
  EXPECT_GT(all.hi.z(), 0.5);
  EXPECT_GT(all.hi.x() - all.lo.x(), 0.3);
}
