// Health rules of synil_doctor (doctor_checks.h); thresholds and their reasons in docs/doctor.md.
#include "synil/eval/doctor_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "synil/core/errors.h"

namespace synil {
namespace {

constexpr double kMadToStd = 1.4826;  // MAD of a normal distribution x this = its std

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
}

double quantile99(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double position = 0.99 * static_cast<double>(v.size() - 1);
  const size_t below = static_cast<size_t>(position);
  const size_t above = std::min(below + 1, v.size() - 1);
  return v[below] + (position - static_cast<double>(below)) * (v[above] - v[below]);
}

double robustSpread(const std::vector<double>& v) {
  const double m = median(v);
  std::vector<double> dev(v.size());
  for (size_t i = 0; i < v.size(); ++i) dev[i] = std::fabs(v[i] - m);
  return kMadToStd * median(dev);
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), fmt, a, b, c, d);
  return buffer;
}

double value(const Episode& e, int stateDim, long t, int d) {
  return d < stateDim ? e.states(t, d) : e.actions(t, d - stateDim);
}

Finding make(const char* check, Severity s, const Episode& e, long first, long last, double v,
             std::string message) {
  return Finding{check, s, e.name, first, last, v, std::move(message)};
}

}  // namespace

const char* severityName(Severity severity) {
  switch (severity) {
    case Severity::kInfo:
      return "info";
    case Severity::kWarn:
      return "warn";
    case Severity::kFail:
      return "fail";
  }
  return "fail";
}

Severity parseSeverity(const std::string& text, const std::string& what) {
  if (text == "info") return Severity::kInfo;
  if (text == "warn") return Severity::kWarn;
  if (text == "fail") return Severity::kFail;
  throw InputError(what + ": severity must be info, warn or fail, got '" + text + "'");
}

DatasetProfile profileDataset(const Dataset& data) {
  const int n = data.dims();
  DatasetProfile p;
  p.minimum.assign(n, INFINITY);
  p.maximum.assign(n, -INFINITY);
  p.scale.assign(n, 1.0);
  p.discrete.assign(n, true);
  p.deltaScale.assign(n, 0.0);
  std::vector<double> sum(n, 0.0), sumSq(n, 0.0);
  std::vector<long> count(n, 0);
  std::vector<std::set<double>> distinct(n);
  std::vector<std::vector<double>> deltas(n);
  for (const Episode& e : data.episodes) {
    for (int d = 0; d < n; ++d) {
      for (long t = 0; t < e.steps(); ++t) {
        const double x = value(e, data.stateDim, t, d);
        if (!std::isfinite(x)) continue;
        p.minimum[d] = std::min(p.minimum[d], x);
        p.maximum[d] = std::max(p.maximum[d], x);
        sum[d] += x;
        sumSq[d] += x * x;
        ++count[d];
        if (distinct[d].size() <= 2) distinct[d].insert(x);
        if (t + 1 < e.steps()) {
          const double dx = value(e, data.stateDim, t + 1, d) - x;
          if (std::isfinite(dx) && dx != 0.0) deltas[d].push_back(std::fabs(dx));
        }
      }
    }
  }
  for (int d = 0; d < n; ++d) {
    p.discrete[d] = distinct[d].size() <= 2;
    if (count[d] > 0) {
      const double mean = sum[d] / count[d];
      const double var = std::max(0.0, sumSq[d] / count[d] - mean * mean);
      if (std::sqrt(var) > 1e-8) p.scale[d] = std::sqrt(var);
    }
    p.deltaScale[d] = quantile99(deltas[d]);
  }
  return p;
}

std::vector<double> stepMotion(const Episode& e, const DatasetProfile& profile, int stateDim) {
  const int n = static_cast<int>(profile.scale.size());
  std::vector<double> motion(static_cast<size_t>(std::max<long>(0, e.steps() - 1)), 0.0);
  for (long t = 0; t + 1 < e.steps(); ++t)
    for (int d = 0; d < n; ++d) {
      if (profile.discrete[d]) continue;
      const double dx = std::fabs(value(e, stateDim, t + 1, d) - value(e, stateDim, t, d));
      motion[t] = std::max(motion[t], dx / profile.scale[d]);
    }
  return motion;
}

IdleBounds idleBounds(const Episode& e, const DatasetProfile& profile, int stateDim,
                      const CheckParams& p) {
  const std::vector<double> motion = stepMotion(e, profile, stateDim);
  IdleBounds b;
  b.keepLast = e.steps() - 1;
  long first = 0;
  while (first < static_cast<long>(motion.size()) && motion[first] < p.idleMotion) ++first;
  if (first == static_cast<long>(motion.size())) {
    b.neverMoves = true;
    return b;
  }
  long last = static_cast<long>(motion.size()) - 1;
  while (last >= 0 && motion[last] < p.idleMotion) --last;
  // motion[t] is the change from t to t+1: steps first..last+1 take part in the movement.
  b.keepFirst = first;
  b.keepLast = last + 1;
  return b;
}

void checkTimestamps(const Episode& e, const EpisodeEvidence& ev, const CheckParams& p,
                     std::vector<Finding>& out) {
  const std::vector<double>& s = ev.stamps;
  if (s.size() < 3) return;
  std::vector<double> dt;
  long backwards = 0, firstBack = -1;
  for (size_t t = 1; t < s.size(); ++t) {
    const double d = s[t] - s[t - 1];
    if (d <= 0.0) {
      ++backwards;
      if (firstBack < 0) firstBack = static_cast<long>(t);
    } else {
      dt.push_back(d);
    }
  }
  if (backwards > 0)
    out.push_back(make("time.non_monotonic", Severity::kFail, e, firstBack - 1, firstBack,
                       backwards,
                       format("time stamps do not increase at %.0f step(s), first at step %.0f",
                              backwards, firstBack)));
  if (dt.empty()) return;
  const double med = median(dt);
  long irregular = 0, firstIrregular = -1, lastIrregular = -1, gapAt = -1;
  double longest = 0.0;
  for (size_t t = 1; t < s.size(); ++t) {
    const double d = s[t] - s[t - 1];
    if (d <= 0.0) continue;
    if (d > med * p.irregularFactor || d < med / p.irregularFactor) {
      ++irregular;
      if (firstIrregular < 0) firstIrregular = static_cast<long>(t) - 1;
      lastIrregular = static_cast<long>(t);
    }
    if (d > longest) longest = d, gapAt = static_cast<long>(t);
  }
  const double share = static_cast<double>(irregular) / static_cast<double>(s.size() - 1);
  if (share > p.irregularShareWarn)
    out.push_back(make("time.irregular", Severity::kWarn, e, firstIrregular, lastIrregular, share,
                       format("%.1f%% of the step intervals are outside [median/%.2g, median*%.2g]"
                              " (median %.4g s)",
                              100.0 * share, p.irregularFactor, p.irregularFactor, med)));
  if (longest > p.gapFactor * med)
    out.push_back(make("time.pause", Severity::kWarn, e, gapAt - 1, gapAt, longest / med,
                       format("the stream pauses %.3g s between steps %.0f and the next (%.1f x the"
                              " median interval)",
                              longest, static_cast<double>(gapAt - 1), longest / med)));
}

void checkStepGaps(const Episode& e, const EpisodeEvidence& ev, const CheckParams& p,
                   std::vector<Finding>& out) {
  const long dropped = std::max(e.info.dropped, ev.stepGaps);
  if (dropped > 0) {
    const double share = static_cast<double>(dropped) / static_cast<double>(e.steps() + dropped);
    out.push_back(make(
        "steps.dropped", share > p.droppedShareFail ? Severity::kFail : Severity::kWarn, e, -1, -1,
        static_cast<double>(dropped),
        format("%.0f step(s) dropped (%.1f%% of the episode; %.0f seen as gaps in"
               " the step numbers)",
               static_cast<double>(dropped), 100.0 * share, static_cast<double>(ev.stepGaps))));
  }
  if (ev.firstStep > 0) {
    // A recorder that subscribed late (the start race) loses the first steps: the episode then
    // starts mid-motion instead of at the reset state.
    const double share =
        static_cast<double>(ev.firstStep) / static_cast<double>(e.steps() + ev.firstStep);
    out.push_back(make("steps.late_start",
                       share > p.droppedShareFail ? Severity::kFail : Severity::kWarn, e, -1, -1,
                       static_cast<double>(ev.firstStep),
                       "the recording starts at step " + std::to_string(ev.firstStep) +
                           ": the first steps of the episode are missing (a recorder that "
                           "started late)"));
  }
  if (ev.duplicateSteps > 0)
    out.push_back(make("steps.duplicate", Severity::kWarn, e, -1, -1,
                       static_cast<double>(ev.duplicateSteps),
                       format("%.0f message(s) repeat a step number (the first one is kept)",
                              static_cast<double>(ev.duplicateSteps))));
}

void checkNonFinite(const Dataset& d, const Episode& e, std::vector<Finding>& out) {
  long count = 0, first = -1, last = -1;
  for (long t = 0; t < e.steps(); ++t) {
    bool bad = false;
    for (int k = 0; k < d.dims(); ++k) bad = bad || !std::isfinite(value(e, d.stateDim, t, k));
    if (!bad) continue;
    ++count;
    if (first < 0) first = t;
    last = t;
  }
  if (count == 0) return;
  const NonFiniteValue v = findNonFinite(e);
  out.push_back(
      make("values.non_finite", Severity::kFail, e, first, last, static_cast<double>(count),
           std::to_string(count) + " step(s) hold NaN/Inf, first " + std::to_string(v.value) +
               " at step " + std::to_string(v.step) + ", column " + d.dimensionName(v.dimension)));
}

void checkClippedActions(const Dataset& d, const Episode& e, const DatasetProfile& profile,
                         const CheckParams& p, std::vector<Finding>& out) {
  for (int a = 0; a < d.actionDim; ++a) {
    const int k = d.stateDim + a;
    if (profile.discrete[k] || !(profile.maximum[k] > profile.minimum[k])) continue;
    const double tolerance = 1e-9 * (profile.maximum[k] - profile.minimum[k]);
    long atLimit = 0, first = -1, last = -1;
    for (long t = 0; t < e.steps(); ++t) {
      const double x = e.actions(t, a);
      if (x >= profile.maximum[k] - tolerance || x <= profile.minimum[k] + tolerance) {
        ++atLimit;
        if (first < 0) first = t;
        last = t;
      }
    }
    const double share = e.steps() > 0 ? static_cast<double>(atLimit) / e.steps() : 0.0;
    if (share > p.clippedShareWarn)
      out.push_back(
          make("action.clipped", Severity::kWarn, e, first, last, share,
               d.dimensionName(k) + format(" sits at its limit (%.4g or %.4g) in %.1f%% of"
                                           " the steps",
                                           profile.minimum[k], profile.maximum[k], 100.0 * share)));
  }
}

void checkFrozenActions(const Dataset& d, const Episode& e, const DatasetProfile& profile,
                        const CheckParams& p, std::vector<Finding>& out) {
  const std::vector<double> motion = stepMotion(e, profile, d.stateDim);
  auto report = [&](long first, long last) {
    const long length = last - first + 1;
    if (length < p.frozenMinSteps) return;
    // A zero command is no command (a rate device inside its deadband): idle, not stale.
    bool commanding = false;
    for (int a = 0; a < d.actionDim; ++a)
      commanding = commanding || (!profile.discrete[d.stateDim + a] && e.actions(first, a) != 0.0);
    if (!commanding) return;
    // Frozen means a stale command while the robot moves; a still robot is idle, not frozen.
    double stateMotion = 0.0;
    for (long t = first; t < last; ++t)
      for (int s = 0; s < d.stateDim; ++s)
        if (!profile.discrete[s])
          stateMotion = std::max(stateMotion,
                                 std::fabs(e.states(t + 1, s) - e.states(t, s)) / profile.scale[s]);
    if (stateMotion < p.idleMotion) return;
    out.push_back(
        make("action.frozen", Severity::kWarn, e, first, last, static_cast<double>(length),
             format("the same non-zero action is repeated exactly for %.0f steps (%.0f..%.0f)"
                    " while the state moves",
                    static_cast<double>(length), static_cast<double>(first),
                    static_cast<double>(last))));
  };
  long runStart = 0;
  for (long t = 1; t <= e.steps(); ++t) {
    const bool same = t < e.steps() && e.actions.row(t) == e.actions.row(t - 1);
    if (same) continue;
    report(runStart, t - 1);
    runStart = t;
  }
}

void checkJumps(const Dataset& d, const Episode& e, const DatasetProfile& profile,
                const CheckParams& p, std::vector<Finding>& out) {
  if (e.steps() < 3) return;
  for (int k = 0; k < d.dims(); ++k) {
    if (profile.discrete[k]) continue;
    std::vector<double> delta(static_cast<size_t>(e.steps() - 1));
    for (long t = 0; t + 1 < e.steps(); ++t)
      delta[t] = value(e, d.stateDim, t + 1, k) - value(e, d.stateDim, t, k);
    // The episode's own spread (1.4826 x MAD), but never below the dataset's ordinary fast step:
    // demonstrations move in phases (still, then fast), so the MAD of one episode's changes is
    // tiny and every fast phase would otherwise be a "jump".
    const double spread = std::max(robustSpread(delta), profile.deltaScale[k]);
    if (!(spread > 0.0)) continue;
    const double centre = median(delta);
    long count = 0, first = -1, last = -1;
    double worst = 0.0;
    for (long t = 0; t + 1 < e.steps(); ++t) {
      const double factor = std::fabs(delta[t] - centre) / spread;
      if (factor <= p.jumpFactor) continue;
      ++count;
      if (first < 0) first = t;
      last = t + 1;
      worst = std::max(worst, factor);
    }
    if (count > 0)
      out.push_back(
          make("motion.jump", Severity::kWarn, e, first, last, worst,
               d.dimensionName(k) + format(" jumps %.0f time(s), up to %.1f x its robust spread of"
                                           " per-step changes (%.3g)",
                                           static_cast<double>(count), worst, spread)));
  }
}

void checkStuckDimensions(const Dataset& d, const Episode& e, const DatasetProfile& profile,
                          const CheckParams& p, std::vector<Finding>& out) {
  const long steps = e.steps();
  if (steps < p.stuckMinSteps) return;
  for (int s = 0; s < d.stateDim; ++s) {
    if (profile.discrete[s] || !(profile.maximum[s] > profile.minimum[s])) continue;
    long bestFirst = 0, bestLength = 1, runStart = 0;
    for (long t = 1; t <= steps; ++t) {
      if (t < steps && e.states(t, s) == e.states(t - 1, s)) continue;
      if (t - runStart > bestLength) bestLength = t - runStart, bestFirst = runStart;
      runStart = t;
    }
    if (bestLength < p.stuckMinSteps || bestLength < p.stuckFraction * steps) continue;
    // "Commanded to move": the continuous actions change during the run.
    long moving = 0;
    for (long t = bestFirst; t + 1 < bestFirst + bestLength; ++t)
      for (int a = 0; a < d.actionDim; ++a)
        if (!profile.discrete[d.stateDim + a] && e.actions(t + 1, a) != e.actions(t, a)) {
          ++moving;
          break;
        }
    if (moving < bestLength / 4) continue;
    out.push_back(make("state.stuck", Severity::kWarn, e, bestFirst, bestFirst + bestLength - 1,
                       static_cast<double>(bestLength) / steps,
                       d.dimensionName(s) +
                           format(" stays at %.6g for %.0f of %.0f steps while the actions change",
                                  e.states(bestFirst, s), static_cast<double>(bestLength),
                                  static_cast<double>(steps))));
  }
}

void checkIdle(const Dataset& d, const Episode& e, const DatasetProfile& profile,
               const CheckParams& p, std::vector<Finding>& out) {
  if (e.steps() < 2) return;
  const IdleBounds b = idleBounds(e, profile, d.stateDim, p);
  if (b.neverMoves) {
    out.push_back(make("idle.whole", Severity::kFail, e, 0, e.steps() - 1, 1.0,
                       "nothing moves in the whole episode"));
    return;
  }
  const long head = b.keepFirst, tail = e.steps() - 1 - b.keepLast;
  const double share = static_cast<double>(head + tail) / e.steps();
  const Severity s = share > p.idleShareWarn ? Severity::kWarn : Severity::kInfo;
  const std::string trim = " (suggested trim keeps steps " + std::to_string(b.keepFirst) + ".." +
                           std::to_string(b.keepLast) + ")";
  if (head >= p.idleMinSteps)
    out.push_back(make("idle.head", s, e, 0, head - 1, static_cast<double>(head),
                       std::to_string(head) + " idle step(s) at the start" + trim));
  if (tail >= p.idleMinSteps)
    out.push_back(make("idle.tail", s, e, b.keepLast + 1, e.steps() - 1, static_cast<double>(tail),
                       std::to_string(tail) + " idle step(s) at the end" + trim));
}

void checkLengthOutliers(const Dataset& d, const CheckParams& p, std::vector<Finding>& out) {
  if (d.episodes.size() < 5) return;  // too few episodes for a robust spread
  std::vector<double> lengths;
  for (const Episode& e : d.episodes) lengths.push_back(static_cast<double>(e.steps()));
  const double med = median(lengths);
  const double spread = std::max({robustSpread(lengths), 0.25 * med, 1.0});
  for (const Episode& e : d.episodes) {
    const double z = (static_cast<double>(e.steps()) - med) / spread;
    if (std::fabs(z) > p.lengthRobustZ)
      out.push_back(make("length.outlier", Severity::kWarn, e, -1, -1, z,
                         format("%.0f steps, %.1f robust spreads from the median length %.0f",
                                static_cast<double>(e.steps()), z, med)));
  }
}

void checkMetadata(const Episode& e, const EpisodeEvidence& ev, std::vector<Finding>& out) {
  if (ev.synilBag && !ev.hasMetadata)
    out.push_back(make("meta.missing", Severity::kWarn, e, -1, -1, 0.0,
                       "the bag has no episode metadata (written at close): operator, task, "
                       "seed and success are unknown"));
  if (ev.metadataSteps >= 0 && ev.metadataSteps != e.steps())
    out.push_back(make("meta.steps_mismatch", Severity::kWarn, e, -1, -1,
                       static_cast<double>(ev.metadataSteps - e.steps()),
                       "the metadata says " + std::to_string(ev.metadataSteps) +
                           " steps, the data holds " + std::to_string(e.steps())));
  // docs/method.md §6: success is a reward on the last transition in D4RL/robomimic data.
  if (e.rewards.size() == e.steps() && e.steps() > 0 && (ev.hasMetadata || e.info.success)) {
    const bool rewarded = e.rewards.maxCoeff() > 0.0;
    if (rewarded != e.info.success)
      out.push_back(make("meta.success_mismatch", Severity::kWarn, e, -1, -1, e.rewards.maxCoeff(),
                         std::string("the success flag says ") +
                             (e.info.success ? "success" : "failure") + " but the rewards " +
                             (rewarded ? "reach " : "never exceed ") +
                             format("%.3g", e.rewards.maxCoeff())));
  }
}

std::vector<Finding> runHealthChecks(const Dataset& data,
                                     const std::vector<EpisodeEvidence>& evidence,
                                     const std::vector<UnreadableSource>& unreadable,
                                     const CheckParams& params) {
  std::vector<Finding> out;
  for (const UnreadableSource& u : unreadable)
    // The readers' messages already name the file; the others get it prepended.
    out.push_back(Finding{"load.unreadable", Severity::kFail, u.episode, -1, -1, 0.0,
                          u.reason.rfind(u.path, 0) == 0 ? u.reason : u.path + ": " + u.reason});
  const DatasetProfile profile = profileDataset(data);
  const EpisodeEvidence none;
  for (size_t i = 0; i < data.episodes.size(); ++i) {
    const Episode& e = data.episodes[i];
    const EpisodeEvidence& ev = i < evidence.size() ? evidence[i] : none;
    checkMetadata(e, ev, out);
    checkStepGaps(e, ev, params, out);
    checkTimestamps(e, ev, params, out);
    if (findNonFinite(e).found) {
      checkNonFinite(data, e, out);
      continue;
    }
    checkClippedActions(data, e, profile, params, out);
    checkFrozenActions(data, e, profile, params, out);
    checkJumps(data, e, profile, params, out);
    checkStuckDimensions(data, e, profile, params, out);
    checkIdle(data, e, profile, params, out);
  }
  checkLengthOutliers(data, params, out);
  return out;
}

}  // namespace synil
