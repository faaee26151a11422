// The scoring node's private parameters, read once and checked (docs/nodes.md, scoring).
#include <algorithm>
#include <cmath>

#include "synil/core/errors.h"
#include "synil/ros/ros_params.h"
#include "synil/ros/scoring_node.h"

namespace synil {

ScoringParams readScoringParams(const ros::NodeHandle& pnh) {
  ScoringParams params;
  ScoringParams* p = &params;
  std::string problem;
  if (!pnh.getParam("stats", p->statsPath))
    problem = "~stats is required: a statistics file from `synil_score --stats-out`, or 'online'";
  readParam(pnh, "horizon", p->synergy.horizon, &problem);
  readParam(pnh, "stride", p->synergy.stride, &problem);
  readParam(pnh, "eta", p->synergy.eta, &problem);
  readParam(pnh, "eef_indices", p->eefIndices, &problem);
  readParam(pnh, "score_min", p->scoreMin, &problem);
  readParam(pnh, "score_max", p->scoreMax, &problem);
  readParam(pnh, "trail_length", p->trailLength, &problem);
  readParam(pnh, "marker_rate", p->markerRate, &problem);
  readParam(pnh, "stall_seconds", p->stallSeconds, &problem);
  readParam(pnh, "frame_id", p->frameId, &problem);
  readParam(pnh, "reference", p->referencePath, &problem);
  readParam(pnh, "grade_low_percent", p->grades.lowPercent, &problem);
  readParam(pnh, "grade_high_percent", p->grades.highPercent, &problem);
  readParam(pnh, "text_position", p->textPosition, &problem);
  readParam(pnh, "text_height", p->textHeight, &problem);
  readParam(pnh, "history_origin", p->historyOrigin, &problem);
  readParam(pnh, "history_length", p->historyLength, &problem);
  if (problem.empty() && pnh.getParam("params", p->paramsPath)) {
    if (pnh.hasParam("horizon") || pnh.hasParam("eta")) {
      problem =
          "~params (" + p->paramsPath + ") sets horizon and eta: leave ~horizon and ~eta unset";
    } else {
      try {
        p->tuned = loadTunedParams(p->paramsPath);
        p->synergy.horizon = p->tuned.synergy.horizon;
        p->synergy.eta = p->tuned.synergy.eta;
      } catch (const InputError& e) {
        problem = std::string("~params: ") + e.what();
      }
    }
  }
  if (!problem.empty()) {
  } else if (!synil::synergyParamsProblem(p->synergy).empty()) {
    problem = "~" + synil::synergyParamsProblem(p->synergy);
  } else if (!(p->scoreMax > p->scoreMin)) {
    problem = "~score_max must be > ~score_min";
  } else if (p->trailLength < 2) {
    problem = "~trail_length must be >= 2";
  } else if (!(p->markerRate > 0.0)) {
    problem = "~marker_rate must be > 0";
  } else if (!(p->stallSeconds > 0.0)) {
    problem = "~stall_seconds must be > 0";
  } else if (p->eefIndices.size() != 0 && p->eefIndices.size() != 3) {
    problem = "~eef_indices must list 3 state indices (x, y, z) or be empty";
  }
  for (int i : p->eefIndices)
    if (i < 0) problem = "~eef_indices must be >= 0";
  if (problem.empty()) {
    const std::string grades = gradeThresholdsProblem(p->grades);
    const auto finite3 = [](const std::vector<double>& v) {
      return v.size() == 3 &&
             std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    if (!grades.empty())
      problem = "~" + grades;
    else if (!finite3(p->textPosition))
      problem = "~text_position must be 3 finite numbers (x, y, z in ~frame_id)";
    else if (!finite3(p->historyOrigin))
      problem = "~history_origin must be 3 finite numbers (x, y, z in ~frame_id)";
    else if (!(p->textHeight > 0.0) || !std::isfinite(p->textHeight))
      problem = "~text_height must be > 0";
    else if (p->historyLength < 2)
      problem = "~history_length must be >= 2";
  }
  if (!problem.empty()) throw InputError(problem);
  return params;
}

}  // namespace synil
