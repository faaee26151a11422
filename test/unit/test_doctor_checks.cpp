// synil_doctor's health rules: each one fires on a crafted copy of a clean simulated
// demonstration and stays silent on the clean demonstrations themselves.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "synil/eval/doctor.h"
#include "synil/eval/doctor_checks.h"
#include "synil/io/stats_io.h"
#include "synil/sim/arm_dataset.h"
#include "synil/sim/demonstrator.h"

namespace synil {
namespace {

const std::string kSrc = SYNIL_SOURCE_DIR;

// Six successful demos of the built-in arm task (two smooth operators, one okay), made once.
const Dataset& cleanDemos() {
  static const Dataset data = [] {
    CollectOptions options;
    options.operators = {"better_operator_1", "better_operator_2", "okay_operator_1"};
    options.keptPerOperator = 2;
    options.maxAttemptsPerOperator = 10;
    return collectArmDemonstrations(kSrc + "/config/mujoco/arm_can.xml",
                                    loadOperatorParams(kSrc + "/config/operators.yaml"), options);
  }();
  return data;
}

// Stamps at the nominal 20 Hz.
std::vector<double> regularStamps(long steps) {
  std::vector<double> s;
  for (long t = 0; t < steps; ++t) s.push_back(100.0 + 0.05 * static_cast<double>(t));
  return s;
}

struct Crafted {
  Dataset data;
  std::vector<EpisodeEvidence> evidence;
};

// The clean demos plus one modified copy of the first, named "crafted" (evidence: regular stamps,
// a synil bag with metadata).
template <typename Modify>
Crafted craft(Modify modify) {
  Crafted c{cleanDemos(), {}};
  Episode e = c.data.episodes.front();
  e.name = "crafted";
  EpisodeEvidence ev;
  ev.synilBag = true;
  ev.hasMetadata = true;
  modify(e, ev);
  if (ev.stamps.empty()) ev.stamps = regularStamps(e.steps());
  if (ev.metadataSteps < 0) ev.metadataSteps = e.steps();
  c.data.episodes.push_back(e);
  for (const Episode& clean : cleanDemos().episodes) {
    EpisodeEvidence good;
    good.synilBag = good.hasMetadata = true;
    good.metadataSteps = clean.steps();
    good.stamps = regularStamps(clean.steps());
    c.evidence.push_back(good);
  }
  c.evidence.push_back(ev);
  return c;
}

std::vector<Finding> findingsOf(const std::vector<Finding>& all, const std::string& episode,
                                const std::string& check = "") {
  std::vector<Finding> out;
  for (const Finding& f : all)
    if (f.episode == episode && (check.empty() || f.check == check)) out.push_back(f);
  return out;
}

std::vector<Finding> run(const Crafted& c) {
  return runHealthChecks(c.data, c.evidence, {}, CheckParams{});
}

// The clean demos raise nothing above info (an idle head or tail may be reported as info).
void expectCleanDemosQuiet(const std::vector<Finding>& findings) {
  for (const Episode& e : cleanDemos().episodes)
    for (const Finding& f : findingsOf(findings, e.name))
      EXPECT_EQ(f.severity, Severity::kInfo) << e.name << " " << f.check << ": " << f.message;
}

const Finding& only(const std::vector<Finding>& findings, const std::string& check) {
  const std::vector<Finding> matching = findingsOf(findings, "crafted", check);
  EXPECT_EQ(matching.size(), 1u) << check;
  static const Finding none{};
  for (const Finding& f : findings)
    if (f.episode == "crafted" && f.check == check) return f;
  return none;
}

TEST(DoctorChecks, CleanDemosAndAnUnchangedCopyRaiseNothing) {
  ASSERT_EQ(cleanDemos().episodes.size(), 6u);
  const Crafted c = craft([](Episode&, EpisodeEvidence&) {});
  const std::vector<Finding> findings = run(c);
  expectCleanDemosQuiet(findings);
  for (const Finding& f : findingsOf(findings, "crafted"))
    EXPECT_EQ(f.severity, Severity::kInfo) << f.check << ": " << f.message;
}

TEST(DoctorChecks, NonMonotonicTimestampsFail) {
  const Crafted c = craft([](Episode& e, EpisodeEvidence& ev) {
    ev.stamps = regularStamps(e.steps());
    ev.stamps[40] = ev.stamps[38];  // back in time between steps 39 and 40
  });
  const std::vector<Finding> findings = run(c);
  const Finding& f = only(findings, "time.non_monotonic");
  EXPECT_EQ(f.severity, Severity::kFail);
  EXPECT_EQ(f.firstStep, 39);
  EXPECT_EQ(f.lastStep, 40);
  expectCleanDemosQuiet(findings);
}

TEST(DoctorChecks, IrregularIntervalsAndAPauseWarn) {
  const Crafted c = craft([](Episode& e, EpisodeEvidence& ev) {
    ev.stamps.clear();
    double t = 0.0;
    for (long k = 0; k < e.steps(); ++k) {
      ev.stamps.push_back(t);
      t += k % 5 == 0 ? 0.1 : 0.05;  // every 5th interval is twice as long: 20 % irregular
      if (k == 60) t += 2.0;         // and one 2 s hole after step 60
    }
  });
  const std::vector<Finding> findings = run(c);
  const Finding& irregular = only(findings, "time.irregular");
  EXPECT_EQ(irregular.severity, Severity::kWarn);
  EXPECT_NEAR(irregular.value, 0.2, 0.02);
  // The message names the band and the median the share was counted against.
  EXPECT_NE(irregular.message.find("outside [median/1.5, median*1.5] (median 0.05 s)"),
            std::string::npos)
      << irregular.message;
  const Finding& pause = only(findings, "time.pause");
  EXPECT_EQ(pause.firstStep, 60);
  EXPECT_EQ(pause.lastStep, 61);
  EXPECT_NEAR(pause.value, (0.1 + 2.0) / 0.05, 1e-6);  // step 60 is a long one too
}

TEST(DoctorChecks, DroppedStepsWarnAndFailAboveTheShare) {
  const Crafted few = craft([](Episode&, EpisodeEvidence& ev) { ev.stepGaps = 3; });
  const Finding& warn = only(run(few), "steps.dropped");
  EXPECT_EQ(warn.severity, Severity::kWarn);
  EXPECT_EQ(warn.value, 3.0);
  // The recorder's own count (metadata) can exceed the gaps seen in the step numbers.
  const Crafted many = craft([](Episode& e, EpisodeEvidence&) { e.info.dropped = e.steps() / 4; });
  EXPECT_EQ(only(run(many), "steps.dropped").severity, Severity::kFail);
  const Crafted late = craft([](Episode&, EpisodeEvidence& ev) { ev.firstStep = 4; });
  const Finding& start = only(run(late), "steps.late_start");
  EXPECT_EQ(start.severity, Severity::kWarn);
  EXPECT_EQ(start.value, 4.0);
  const Crafted veryLate = craft([](Episode& e, EpisodeEvidence& ev) { ev.firstStep = e.steps(); });
  EXPECT_EQ(only(run(veryLate), "steps.late_start").severity, Severity::kFail);
  const Crafted duplicates = craft([](Episode&, EpisodeEvidence& ev) { ev.duplicateSteps = 2; });
  EXPECT_EQ(only(run(duplicates), "steps.duplicate").value, 2.0);
}

TEST(DoctorChecks, NonFiniteValuesFailWithTheirSteps) {
  const Crafted c = craft([](Episode& e, EpisodeEvidence&) {
    e.states(7, 2) = std::numeric_limits<double>::quiet_NaN();
    e.actions(9, 1) = std::numeric_limits<double>::infinity();
  });
  const std::vector<Finding> findings = run(c);
  const Finding& f = only(findings, "values.non_finite");
  EXPECT_EQ(f.severity, Severity::kFail);
  EXPECT_EQ(f.firstStep, 7);
  EXPECT_EQ(f.lastStep, 9);
  EXPECT_EQ(f.value, 2.0);
  EXPECT_NE(f.message.find("s_2"), std::string::npos) << f.message;
  expectCleanDemosQuiet(findings);
}

TEST(DoctorChecks, ActionsHeldAtTheirLimitWarn) {
  const Crafted c = craft([](Episode& e, EpisodeEvidence&) {
    // a_0 saturates at 2 (beyond every clean value, so 2 becomes the dataset's maximum) for the
    // first half of the episode.
    for (long t = 0; t < e.steps() / 2; ++t) e.actions(t, 0) = 2.0;
  });
  const std::vector<Finding> findings = run(c);
  const Finding& f = only(findings, "action.clipped");
  EXPECT_NEAR(f.value, 0.5, 0.01);
  EXPECT_NE(f.message.find("a_0"), std::string::npos) << f.message;
  expectCleanDemosQuiet(findings);
}

TEST(DoctorChecks, AFrozenCommandWhileTheArmMovesWarns) {
  const Crafted c = craft([](Episode& e, EpisodeEvidence&) {
    for (long t = 51; t < 80; ++t) e.actions.row(t) = e.actions.row(50);
  });
  const std::vector<Finding> findings = run(c);
  const Finding& f = only(findings, "action.frozen");
  EXPECT_EQ(f.firstStep, 50);
  EXPECT_EQ(f.lastStep, 79);
  expectCleanDemosQuiet(findings);
}

TEST(DoctorChecks, ASpikeIsAJump) {
  const Crafted c = craft([](Episode& e, EpisodeEvidence&) { e.states(70, 0) += 0.5; });  // 50 cm
  const std::vector<Finding> findings = run(c);
  const std::vector<Finding> jumps = findingsOf(findings, "crafted", "motion.jump");
  ASSERT_EQ(jumps.size(), 1u);
  EXPECT_NE(jumps[0].message.find("s_0"), std::string::npos) << jumps[0].message;
  EXPECT_EQ(jumps[0].firstStep, 69);
  EXPECT_EQ(jumps[0].lastStep, 71);
  expectCleanDemosQuiet(findings);
}

TEST(DoctorChecks, AStateThatNeverMovesWhileCommandedIsStuck) {
  const Crafted c = craft([](Episode& e, EpisodeEvidence&) { e.states.col(1).setConstant(0.1); });
  const std::vector<Finding> findings = run(c);
  const Finding& f = only(findings, "state.stuck");
  EXPECT_EQ(f.firstStep, 0);
  EXPECT_NEAR(f.value, 1.0, 1e-12);
  EXPECT_NE(f.message.find("s_1"), std::string::npos) << f.message;
  expectCleanDemosQuiet(findings);
}

// 40 copies of the first row before and 60 of the last after: an operator who waited.
Episode padded(const Episode& clean, long head, long tail) {
  Episode e = clean;
  const long t = clean.steps();
  e.states.resize(head + t + tail, clean.states.cols());
  e.actions.resize(head + t + tail, clean.actions.cols());
  for (long k = 0; k < head; ++k) {
    e.states.row(k) = clean.states.row(0);
    e.actions.row(k) = clean.actions.row(0);
  }
  e.states.middleRows(head, t) = clean.states;
  e.actions.middleRows(head, t) = clean.actions;
  for (long k = 0; k < tail; ++k) {
    e.states.row(head + t + k) = clean.states.row(t - 1);
    e.actions.row(head + t + k) = clean.actions.row(t - 1);
  }
  return e;
}

TEST(DoctorChecks, IdleHeadAndTailGiveTrimBounds) {
  const Episode& clean = cleanDemos().episodes.front();
  const Crafted c =
      craft([&](Episode& e, EpisodeEvidence&) { e = padded(clean, 40, 60), e.name = "crafted"; });
  // The demo's own idle ends, measured in the same dataset (the same per-dimension scales).
  const IdleBounds own = idleBounds(clean, profileDataset(c.data), c.data.stateDim, CheckParams{});
  const std::vector<Finding> findings = run(c);
  const Finding& head = only(findings, "idle.head");
  const Finding& tail = only(findings, "idle.tail");
  // The padding adds exactly its length to whatever idle time the demo itself had.
  EXPECT_EQ(head.lastStep + 1, 40 + own.keepFirst);
  EXPECT_EQ(tail.firstStep - 1, 40 + own.keepLast);
  EXPECT_EQ(tail.lastStep, clean.steps() + 99);
  EXPECT_EQ(head.severity, Severity::kWarn);  // 100 idle steps are > 25 % of the episode
  expectCleanDemosQuiet(findings);
  // An episode that never moves is a failure of its own.
  const Crafted still = craft([](Episode& e, EpisodeEvidence&) {
    for (long t = 1; t < e.steps(); ++t)
      e.states.row(t) = e.states.row(0), e.actions.row(t) = e.actions.row(0);
  });
  EXPECT_EQ(only(run(still), "idle.whole").severity, Severity::kFail);
}

TEST(DoctorChecks, AnEpisodeFarShorterThanTheOthersIsALengthOutlier) {
  Dataset d = cleanDemos();
  const long clean = d.episodes.size();
  for (int copy = 0; copy < 4; ++copy) d.episodes.push_back(d.episodes[copy]);
  Episode cut = d.episodes.front();
  cut.name = "crafted";
  cut.states = cut.states.topRows(2).eval();
  cut.actions = cut.actions.topRows(2).eval();
  d.episodes.push_back(cut);
  std::vector<Finding> findings;
  checkLengthOutliers(d, CheckParams{}, findings);
  ASSERT_EQ(findingsOf(findings, "crafted", "length.outlier").size(), 1u);
  EXPECT_LT(findingsOf(findings, "crafted").front().value, -3.5);
  for (long i = 0; i < clean; ++i) EXPECT_TRUE(findingsOf(findings, d.episodes[i].name).empty());
}

TEST(DoctorChecks, MetadataThatDisagreesWithTheContentWarns) {
  const Crafted steps =
      craft([](Episode& e, EpisodeEvidence& ev) { ev.metadataSteps = e.steps() + 3; });
  EXPECT_EQ(only(run(steps), "meta.steps_mismatch").value, 3.0);
  const Crafted missing = craft([](Episode&, EpisodeEvidence& ev) { ev.hasMetadata = false; });
  EXPECT_EQ(only(run(missing), "meta.missing").severity, Severity::kWarn);
  const Crafted success = craft([](Episode& e, EpisodeEvidence&) {
    e.info.success = true;
    e.rewards = Eigen::VectorXd::Zero(e.steps());  // success claimed, never rewarded
  });
  EXPECT_EQ(only(run(success), "meta.success_mismatch").severity, Severity::kWarn);
  const Crafted agreeing = craft([](Episode& e, EpisodeEvidence&) {
    e.info.success = true;
    e.rewards = Eigen::VectorXd::Zero(e.steps());
    e.rewards[e.steps() - 1] = 1.0;
  });
  EXPECT_TRUE(findingsOf(run(agreeing), "crafted", "meta.success_mismatch").empty());
}

TEST(DoctorChecks, StatisticsFileFromOtherDataIsFlagged) {
  const Dataset& d = cleanDemos();
  NormalizationStats shifted = computeStats(d);
  shifted.mean[3] += 2.0 * shifted.scale[3];
  const DoctorReport r =
      runDoctor(d, {}, {}, &shifted, "other_stats.yaml", DoctorParams{}, "demos");
  ASSERT_EQ(r.datasetFindings.size(), 1u);
  EXPECT_EQ(r.datasetFindings[0].check, "stats.shift");
  EXPECT_NEAR(r.datasetFindings[0].value, 2.0, 1e-9);
  EXPECT_EQ(r.statistics, "other_stats.yaml");
  NormalizationStats own = computeStats(d);
  EXPECT_TRUE(
      runDoctor(d, {}, {}, &own, "own.yaml", DoctorParams{}, "demos").datasetFindings.empty());
  NormalizationStats wrong = own;
  wrong.stateDim -= 1;
  const DoctorReport bad = runDoctor(d, {}, {}, &wrong, "wrong.yaml", DoctorParams{}, "demos");
  ASSERT_EQ(bad.datasetFindings.size(), 1u);
  EXPECT_EQ(bad.datasetFindings[0].check, "stats.mismatch");
  EXPECT_EQ(bad.datasetFindings[0].severity, Severity::kFail);
  EXPECT_EQ(bad.statistics, "this input");
}

}  // namespace
}  // namespace synil
