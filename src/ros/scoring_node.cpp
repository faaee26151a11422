#include "synil/ros/scoring_node.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <boost/make_shared.hpp>
#include <cmath>
#include <deque>
#include <memory>

#include "synil/StateAction.h"
#include "synil/SynergyScore.h"
#include "synil/core/errors.h"
#include "synil/core/running_stats.h"
#include "synil/core/stream_gaps.h"
#include "synil/core/streaming_scorer.h"
#include "synil/io/score_reference_io.h"
#include "synil/io/stats_io.h"
#include "synil/ros/master_watch.h"

namespace synil {
namespace {

// "" when the ~params file (if any) was tuned on data of these dimensions; else the error.
std::string tunedParamsProblem(const ScoringParams& p, int stateDim, int actionDim,
                               const std::string& source) {
  if (p.paramsPath.empty()) return "";
  try {
    checkTunedParamsMatch(p.tuned, stateDim, actionDim, p.paramsPath, source);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

class ScoringNode::Impl {
 public:
  Impl(ros::NodeHandle& nh, const ScoringParams& params, FatalHandler onFatal)
      : params_(params), onFatal_(std::move(onFatal)), stalls_(params.stallSeconds) {
    setUpView();
    if (!params_.referencePath.empty()) {
      reference_ = loadScoreReference(params_.referencePath);  // InputError: fatal in main
      feedback_.hasReference = true;
      feedback_.lowScore = reference_.reference.scoreAt(params_.grades.lowPercent);
      feedback_.highScore = reference_.reference.scoreAt(100.0 - params_.grades.highPercent);
    }
    if (params_.statsPath != "online") {
      stats_ = loadStats(params_.statsPath);  // InputError: fatal in main
      makeScorer(stats_);
      std::string problem = eefIndicesProblem(stats_.stateDim, params_.statsPath);
      if (problem.empty())
        problem = tunedParamsProblem(params_, stats_.stateDim, stats_.actionDim, params_.statsPath);
      if (problem.empty())
        problem = referenceProblem(stats_.stateDim, stats_.actionDim, &stats_.names,
                                   "~stats " + params_.statsPath);
      if (!problem.empty()) throw InputError(problem);
    } else {
      // H and eta are known now; the dimensions only at the first message.
      const std::string problem = referenceProblem(-1, -1, nullptr, "the node's parameters");
      if (!problem.empty()) throw InputError(problem);
    }
    scorePub_ = nh.advertise<SynergyScore>("synergy_score", 100);
    valuePub_ = nh.advertise<std_msgs::Float64>("synergy_score/value", 100);
    markerPub_ = nh.advertise<visualization_msgs::Marker>("synergy_score/trail", 2);
    feedbackPub_ = nh.advertise<visualization_msgs::MarkerArray>("synergy_score/feedback", 2);
    sub_ = nh.subscribe("arm/state_action", 1000, &Impl::onSample, this,
                        ros::TransportHints().tcpNoDelay());
    updater_.setHardwareID("synil_scoring");
    updater_.add("synergy scoring", this, &Impl::diagnose);
    diagnosticsTimer_ = nh.createSteadyTimer(ros::WallDuration(1.0), &Impl::onDiagnostics, this);
    masterWatch_ = std::make_unique<MasterWatch>(nh, "scoring", MasterWatch::Handlers{});
    markerTimer_ = nh.createSteadyTimer(ros::WallDuration(1.0 / params_.markerRate),
                                        &Impl::publishTrail, this);
    ROS_INFO("scoring: horizon %d, stride %d, eta %g, statistics %s", params_.synergy.horizon,
             params_.synergy.stride, params_.synergy.eta,
             online() ? "online (running)" : params_.statsPath.c_str());
    if (feedback_.hasReference)
      ROS_INFO(
          "scoring: reference %s (%ld valid of %ld windows, xi %.3f .. %.3f); grades: low "
          "below p%g (xi %.3f), high above p%g (xi %.3f)",
          reference_.path.c_str(), reference_.reference.size(), reference_.windows,
          reference_.reference.min(), reference_.reference.max(), params_.grades.lowPercent,
          feedback_.lowScore, 100.0 - params_.grades.highPercent, feedback_.highScore);
    else
      ROS_INFO(
          "scoring: no ~reference: the score is shown as xi alone (set ~reference to a "
          "synil_score CSV of trusted demonstrations for percentiles and grades)");
  }

  bool failed() const { return failed_; }

 private:
  bool online() const { return params_.statsPath == "online"; }

  void setUpView() {
    view_.frameId = params_.frameId;
    std::copy(params_.textPosition.begin(), params_.textPosition.end(), view_.textPosition.begin());
    std::copy(params_.historyOrigin.begin(), params_.historyOrigin.end(),
              view_.historyOrigin.begin());
    view_.textHeight = params_.textHeight;
    view_.historyLength = params_.historyLength;
    feedback_.thresholds = params_.grades;
  }

  // "" without a reference or when it fits live scores of these dimensions; else the error.
  std::string referenceProblem(int stateDim, int actionDim, const std::vector<std::string>* names,
                               const std::string& source) const {
    if (!feedback_.hasReference) return "";
    return scoreReferenceMismatch(reference_, params_.synergy.horizon, params_.synergy.eta,
                                  stateDim, actionDim, names, source);
  }

  // "" when every ~eef_indices entry lies inside a state of `stateDim` values; else the error,
  // naming where that dimension came from.
  std::string eefIndicesProblem(int stateDim, const std::string& source) const {
    for (int i : params_.eefIndices)
      if (i >= stateDim)
        return "~eef_indices: index " + std::to_string(i) + " is past the state dimension " +
               std::to_string(stateDim) + " of " + source +
               " (list the end effector's x, y, z state entries, or [] for no trail)";
    return "";
  }

  void makeScorer(const NormalizationStats& stats) {
    scorer_ = std::make_unique<StreamingScorer>(stats, params_.synergy);
    sample_.resize(stats.dims());
    normalized_.resize(stats.dims());
  }

  void onSample(const StateAction::ConstPtr& msg) {
    if (failed_) return;
    ++received_;
    if (!scorer_) {  // online: dimensions come from the first message
      // The parameters are checked once, here, as soon as the state size is known: a wrong
      // index is a configuration error, so the node stops instead of reading past the state.
      const std::string first = "the first arm/state_action message (episode " +
                                std::to_string(msg->episode_id) + ", step " +
                                std::to_string(msg->step) + ")";
      std::string problem = eefIndicesProblem(static_cast<int>(msg->state.size()), first);
      if (problem.empty())
        problem = tunedParamsProblem(params_, static_cast<int>(msg->state.size()),
                                     static_cast<int>(msg->action.size()), first);
      if (problem.empty())  // online statistics carry no dimension names: dimensions only
        problem = referenceProblem(static_cast<int>(msg->state.size()),
                                   static_cast<int>(msg->action.size()), nullptr, first);
      if (!problem.empty()) {
        ROS_FATAL("scoring: %s", problem.c_str());
        failed_ = true;
        if (onFatal_) onFatal_();
        return;
      }
      running_ = std::make_unique<RunningStats>(msg->state.size(), msg->action.size());
      stats_ = running_->snapshot();
      makeScorer(stats_);
    }
    if (static_cast<int>(msg->state.size()) != stats_.stateDim ||
        static_cast<int>(msg->action.size()) != stats_.actionDim) {
      ++droppedWrongDims_;
      ROS_WARN_THROTTLE(2.0,
                        "scoring: dropped a sample with %zu state / %zu action values; the "
                        "statistics are for %d / %d",
                        msg->state.size(), msg->action.size(), stats_.stateDim, stats_.actionDim);
      return;
    }
    std::copy(msg->state.begin(), msg->state.end(), sample_.begin());
    std::copy(msg->action.begin(), msg->action.end(), sample_.begin() + stats_.stateDim);
    for (double v : sample_)
      if (!std::isfinite(v)) {
        ++droppedNonFinite_;
        ROS_WARN_THROTTLE(2.0,
                          "scoring: dropped a sample with a non-finite value (episode %u, "
                          "step %u)",
                          msg->episode_id, msg->step);
        return;
      }
    const double stall = stalls_.observe(ros::WallTime::now().toSec());
    if (stall > 0.0)
      ROS_WARN("scoring: no input for %.2f s before episode %u, step %u (a stall, counted)", stall,
               msg->episode_id, msg->step);
    const bool sameEpisode = haveEpisode_ && msg->episode_id == episode_;
    if (sameEpisode && msg->step > nextStep_) {
      missingSteps_ += static_cast<long>(msg->step) - static_cast<long>(nextStep_);
      ROS_WARN_THROTTLE(2.0, "scoring: %u step(s) missing before step %u of episode %u",
                        msg->step - nextStep_, msg->step, msg->episode_id);
    }
    nextStep_ = msg->step + 1;
    if (!sameEpisode) {
      scorer_->reset();
      trail_.clear();
      history_.clear();
      feedback_.haveScore = false;
      episode_ = msg->episode_id;
      haveEpisode_ = true;
      ++episodes_;
    }
    WindowScore score;
    bool completed;
    if (running_) {
      running_->add(sample_.data());
      running_->normalize(sample_.data(), normalized_.data());
      completed = scorer_->pushNormalized(normalized_.data(), &score);
    } else {
      completed = scorer_->push(sample_.data(), sample_.data() + stats_.stateDim, &score);
    }
    if (completed) publishScore(*msg, score);
    if (!params_.eefIndices.empty()) {
      geometry_msgs::Point p;
      p.x = msg->state[params_.eefIndices[0]];
      p.y = msg->state[params_.eefIndices[1]];
      p.z = msg->state[params_.eefIndices[2]];
      trail_.push_back({p, trailUnit(feedback_, params_.scoreMin, params_.scoreMax)});
      if (static_cast<int>(trail_.size()) > params_.trailLength) trail_.pop_front();
    }
  }

  void publishScore(const StateAction& last, const WindowScore& score) {
    ++windows_;
    if (!score.valid) ++invalidWindows_;
    // A shared pointer: a subscriber in the same nodelet manager gets the message uncopied.
    const auto out = boost::make_shared<SynergyScore>();
    out->header.stamp = last.header.stamp;  // the sample that completed the window: latency origin
    out->episode_id = last.episode_id;
    out->window_start = static_cast<uint32_t>(score.windowStart);
    out->horizon = static_cast<uint32_t>(params_.synergy.horizon);
    out->valid = score.valid;
    out->synergy_level = score.synergyLevel;
    out->mean_std = score.meanStd;
    out->score = score.score;
    const Eigen::VectorXd& r2 = scorer_->lastR2();
    out->r2.assign(r2.data(), r2.data() + r2.size());
    out->has_reference = feedback_.hasReference;
    out->percentile = std::nan("");
    out->grade = SynergyScore::GRADE_NONE;
    if (score.valid && feedback_.hasReference) {
      out->percentile = reference_.reference.percentile(score.score);
      out->grade = static_cast<int8_t>(gradeOf(out->percentile, params_.grades));
    }
    scorePub_.publish(out);
    if (score.valid) {
      std_msgs::Float64 value;
      value.data = score.score;
      valuePub_.publish(value);
      feedback_.haveScore = true;
      feedback_.score = score.score;
      feedback_.percentile = out->percentile;
      feedback_.grade = static_cast<Grade>(out->grade);
      history_.push_back(trailUnit(feedback_, params_.scoreMin, params_.scoreMax));
      if (static_cast<int>(history_.size()) > params_.historyLength) history_.pop_front();
      if (feedback_.grade != Grade::kNone) ++graded_[static_cast<int>(feedback_.grade)];
    }
  }

  void publishTrail(const ros::SteadyTimerEvent&) {
    const ros::Time now = ros::Time::now();
    const double unit = trailUnit(feedback_, params_.scoreMin, params_.scoreMax);
    if (markerPub_.getNumSubscribers() > 0) {
      if (trail_.size() >= 2) {
        std::vector<geometry_msgs::Point> points;
        std::vector<double> units;
        for (const TrailPoint& tp : trail_) points.push_back(tp.point), units.push_back(tp.unit);
        visualization_msgs::Marker m = trailMarker(view_, points, units);
        m.header.stamp = now;
        markerPub_.publish(m);
      }
      // The latest score (and percentile, grade) as text at a fixed place above the workspace.
      visualization_msgs::Marker text = textMarker(view_, feedback_, unit);
      text.header.stamp = now;
      markerPub_.publish(text);
    }
    if (feedbackPub_.getNumSubscribers() > 0) {
      visualization_msgs::MarkerArray all = historyMarkers(view_, history_, feedback_);
      const visualization_msgs::MarkerArray legend =
          legendMarkers(view_, feedback_, params_.scoreMin, params_.scoreMax);
      all.markers.insert(all.markers.end(), legend.markers.begin(), legend.markers.end());
      for (auto& m : all.markers) m.header.stamp = now;
      feedbackPub_.publish(all);
    }
  }

  void onDiagnostics(const ros::SteadyTimerEvent& event) {
    const double dt = (event.current_real - event.last_real).toSec();
    if (dt > 0) {
      inputRate_ = (received_ - receivedAtLast_) / dt;
      windowRate_ = (windows_ - windowsAtLast_) / dt;
    }
    receivedAtLast_ = received_;
    windowsAtLast_ = windows_;
    updater_.force_update();
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
    const long dropped = droppedWrongDims_ + droppedNonFinite_;
    if (online())
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                     "online statistics: scores use running normalisation, not a training "
                     "dataset's (start with ~stats FILE for comparable scores)");
    else if (dropped > 0)
      status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%ld input samples dropped",
                      dropped);
    else
      status.summary(diagnostic_msgs::DiagnosticStatus::OK, "scoring");
    status.add("statistics", online() ? "online" : params_.statsPath);
    status.add("horizon", params_.synergy.horizon);
    status.add("stride", params_.synergy.stride);
    status.add("input_rate_hz", inputRate_);
    status.add("windows_per_s", windowRate_);
    status.add("samples_received", received_);
    status.add("windows_published", windows_);
    status.add("invalid_windows", invalidWindows_);
    status.add("dropped_wrong_dimensions", droppedWrongDims_);
    status.add("dropped_non_finite", droppedNonFinite_);
    status.add("missing_steps", missingSteps_);
    status.add("stalls", stalls_.stalls().count);
    status.add("stalled_seconds", stalls_.stalls().totalSeconds);
    status.add("master_outages", masterWatch_->outages());
    status.add("episodes", episodes_);
    status.add("reference", feedback_.hasReference ? reference_.path : "none");
    if (feedback_.hasReference) {
      status.add("reference_valid_windows", reference_.reference.size());
      status.add("grade_low_windows", graded_[0]);
      status.add("grade_middle_windows", graded_[1]);
      status.add("grade_high_windows", graded_[2]);
    }
  }

  struct TrailPoint {
    geometry_msgs::Point point;
    double unit;  // colour value (trailUnit) when the point was reached
  };

  ScoringParams params_;
  FatalHandler onFatal_;
  bool failed_ = false;  // a fatal configuration error: input is ignored from then on
  NormalizationStats stats_;
  std::unique_ptr<StreamingScorer> scorer_;
  std::unique_ptr<RunningStats> running_;
  std::vector<double> sample_, normalized_;
  std::deque<TrailPoint> trail_;
  uint32_t episode_ = 0, nextStep_ = 0;
  bool haveEpisode_ = false;
  long missingSteps_ = 0;  // step numbers skipped within an episode
  StreamGapDetector stalls_;
  ScoreReferenceFile reference_;
  FeedbackView view_;
  FeedbackState feedback_;
  std::deque<double> history_;  // colour values of the episode's last valid windows
  long graded_[3] = {0, 0, 0};  // valid windows per grade (low, middle, high)
  long received_ = 0, windows_ = 0, invalidWindows_ = 0, droppedWrongDims_ = 0,
       droppedNonFinite_ = 0, episodes_ = 0, receivedAtLast_ = 0, windowsAtLast_ = 0;
  double inputRate_ = 0.0, windowRate_ = 0.0;
  ros::Publisher scorePub_, valuePub_, markerPub_, feedbackPub_;
  ros::Subscriber sub_;
  ros::SteadyTimer diagnosticsTimer_, markerTimer_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<MasterWatch> masterWatch_;
};

ScoringNode::ScoringNode(ros::NodeHandle& nh, const ScoringParams& params, FatalHandler onFatal)
    : impl_(std::make_unique<Impl>(nh, params, std::move(onFatal))) {}

ScoringNode::~ScoringNode() = default;

bool ScoringNode::failed() const { return impl_->failed(); }

}  // namespace synil
