#include "synil/sim/pusht_coverage.h"

// Without the rescaling robustness policy: it snaps coordinates to an integer grid, which costs
// ~1e-7 of the area here, while these polygons (no near-degenerate input) need no help.
#define BOOST_GEOMETRY_NO_ROBUSTNESS

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>

namespace synil {

namespace bg = boost::geometry;
using Point = bg::model::d2::point_xy<double>;
// Counter-clockwise, closed: what bg::correct makes of the outline.
using Polygon = bg::model::polygon<Point, false, true>;
using MultiPolygon = bg::model::multi_polygon<Polygon>;

std::array<std::array<double, 2>, 8> pushTOutline() {
  // The bar and the stem of add_tee share the edge y = 30, x in [-15, 15]; one outline of their
  // union has the same area as pusht_env.py's MultiPolygon of the two.
  return {{{-60, 0}, {60, 0}, {60, 30}, {15, 30}, {15, 120}, {-15, 120}, {-15, 30}, {-60, 30}}};
}

namespace {

Polygon placedT(const PlanarPose& pose) {
  const double c = std::cos(pose.angle), s = std::sin(pose.angle);
  Polygon polygon;
  for (const auto& v : pushTOutline())
    bg::append(polygon.outer(), Point(pose.x + c * v[0] - s * v[1], pose.y + s * v[0] + c * v[1]));
  bg::correct(polygon);  // closes the ring (and keeps the orientation the type declares)
  return polygon;
}

}  // namespace

double pushTCoverage(const PlanarPose& block, const PlanarPose& goal) {
  const Polygon goalT = placedT(goal);
  MultiPolygon overlap;
  bg::intersection(placedT(block), goalT, overlap);
  return std::clamp(bg::area(overlap) / bg::area(goalT), 0.0, 1.0);
}

double pushTReward(double coverage) {
  return std::clamp(coverage / kPushTSuccessCoverage, 0.0, 1.0);
}

}  // namespace synil
