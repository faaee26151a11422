// synil_doctor: per-episode health checks, motor quality and a 0–100 score, ranked, with a JSON
// for CI and a Markdown report (docs/doctor.md).
//
// Exit codes: 0 ok; 3 a finding at or above --fail-on; 2 bad input; 1 internal error.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "dataset_load_args.h"
#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/errors.h"
#include "synil/core/package_paths.h"
#include "synil/eval/doctor.h"
#include "synil/eval/doctor_input.h"
#include "synil/eval/doctor_report.h"
#include "synil/io/stats_io.h"

namespace {

using synil::kExitBadInput;
using synil::kExitInternal;
using synil::kExitOk;
constexpr int kExitFindings = 3;

const char* kUsage =
    R"(usage: synil_doctor --input DATA [--stats-in stats.yaml] [--params checks.yaml]
                    [--json FILE.json] [--report DIR] [--fail-on info|warn|fail|never]
                    [--horizon H] [--stride S] [--eta E] [--hz HZ] [--rows N] [--quiet]
                    [--format auto|csv|bags|bag|robomimic|d4rl|lerobot] [--obs-keys K1,K2,..]
                    [--filter-key KEY] [--topics topics.yaml]

Checks every episode of a demonstration dataset before training: health rules (time stamps,
dropped steps, NaN/Inf, clipped or frozen actions, jumps, stuck state, idle head/tail, length
outliers, metadata vs content), motor quality from the synergy score of every window, and a
0-100 score per episode; prints the ranking (docs/doctor.md explains every check and the score).

  --input PATH      a directory of synil bags, a bag, a robomimic/D4RL HDF5 file, a CSV or a
                    LeRobot dataset directory (as synil_score); unreadable bags are reported
                    as failures, not errors
  --stats-in FILE   normalise with saved statistics (synil_score --stats-out) and check that
                    the data matches them; default: statistics of this input
  --params FILE     YAML overriding check thresholds (keys as in the JSON's "params")
  --json FILE       the report as JSON (schema in docs/doctor.md), written atomically
  --report DIR      DIR/report.md, DIR/doctor.json and PNGs (scripts/plot_doctor_report.py)
  --fail-on S       exit 3 if any finding is at least S (default fail; never: always 0)
  --horizon H, --stride S, --eta E   window scoring as synil_score (20, H, 0.05)
  --hz HZ           step rate used for times when the data has no stamps (default 20)
  --rows N          terminal table rows (default 20: the 10 best and 10 worst; 0 = all)
  --quiet           no table
  --format, --obs-keys, --filter-key, --topics   as synil_score
  -h, --help        this text

exit status: 0 ok, 3 findings at or above --fail-on, 2 bad input, 1 internal error
)";

struct Options {
  std::string input, statsIn, paramsFile, json, reportDir, failOn = "fail";
  synil::DatasetLoadOptions load;
  synil::DoctorParams params;
  bool strideGiven = false, quiet = false;
  int rows = 20;
};

template <typename T>
void override(const YAML::Node& node, const char* key, T& value) {
  if (node[key]) value = node[key].as<T>();
}

void loadParams(const std::string& path, synil::DoctorParams& p) {
  YAML::Node n;
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw synil::InputError(path + ": cannot read check parameters: " + e.what());
  }
  const std::vector<std::string> known = {
      "low_quantile",         "worst_windows",  "control_hz",         "irregular_factor",
      "irregular_share_warn", "gap_factor",     "dropped_share_fail", "clipped_share_warn",
      "frozen_min_steps",     "jump_factor",    "stuck_fraction",     "stuck_min_steps",
      "idle_motion",          "idle_min_steps", "idle_share_warn",    "length_robust_z",
      "stats_shift_warn"};
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw synil::InputError(path + ": unknown check parameter '" + key + "'");
  }
  try {
    synil::CheckParams& c = p.checks;
    override(n, "low_quantile", p.lowQuantile);
    override(n, "worst_windows", p.worstWindows);
    override(n, "control_hz", c.controlHz);
    override(n, "irregular_factor", c.irregularFactor);
    override(n, "irregular_share_warn", c.irregularShareWarn);
    override(n, "gap_factor", c.gapFactor);
    override(n, "dropped_share_fail", c.droppedShareFail);
    override(n, "clipped_share_warn", c.clippedShareWarn);
    override(n, "frozen_min_steps", c.frozenMinSteps);
    override(n, "jump_factor", c.jumpFactor);
    override(n, "stuck_fraction", c.stuckFraction);
    override(n, "stuck_min_steps", c.stuckMinSteps);
    override(n, "idle_motion", c.idleMotion);
    override(n, "idle_min_steps", c.idleMinSteps);
    override(n, "idle_share_warn", c.idleShareWarn);
    override(n, "length_robust_z", c.lengthRobustZ);
    override(n, "stats_shift_warn", c.statsShiftWarn);
  } catch (const YAML::Exception& e) {
    throw synil::InputError(path + ": a check parameter is not a number: " + e.what());
  }
}

Options parseOptions(int argc, char** argv) {
  Options o;
  synil::CommandLine args(argc, argv, kUsage, {"--quiet"});
  double hz = 0.0;
  while (args.next()) {
    if (args.is("--quiet"))
      o.quiet = true;
    else if (args.is("--input"))
      o.input = args.value();
    else if (args.is("--stats-in"))
      o.statsIn = args.value();
    else if (args.is("--params"))
      o.paramsFile = args.value();
    else if (args.is("--json"))
      o.json = args.value();
    else if (args.is("--report"))
      o.reportDir = args.value();
    else if (args.is("--fail-on")) {
      o.failOn = args.value();
      if (o.failOn != "never") synil::parseSeverity(o.failOn, "--fail-on");
    } else if (synil::parseDatasetLoadOption(args, o.load))
      continue;
    else if (args.is("--horizon"))
      o.params.synergy.horizon = args.integer(2);
    else if (args.is("--stride")) {
      o.params.synergy.stride = args.integer(1);
      o.strideGiven = true;
    } else if (args.is("--eta")) {
      o.params.synergy.eta = args.number();
      if (!(o.params.synergy.eta >= 0.0) || !std::isfinite(o.params.synergy.eta))
        throw synil::InputError("--eta: must be a finite number >= 0, got '" + args.value() + "'");
    } else if (args.is("--hz")) {
      hz = args.number();
      if (!(hz > 0.0) || !std::isfinite(hz))
        throw synil::InputError("--hz: must be a finite number > 0, got '" + args.value() + "'");
    } else if (args.is("--rows"))
      o.rows = args.integer(0);
    else
      args.unknown();
  }
  synil::requireOption(o.input, "--input");
  if (!o.paramsFile.empty()) loadParams(o.paramsFile, o.params);
  if (hz > 0.0) o.params.checks.controlHz = hz;
  if (!o.strideGiven) o.params.synergy.stride = o.params.synergy.horizon;
  return o;
}

void writeReportDir(const Options& o, const synil::DoctorReport& report, const std::string& json) {
  std::filesystem::create_directories(o.reportDir);
  const std::string jsonPath = o.reportDir + "/doctor.json";
  synil::writeTextAtomically(jsonPath, json);
  synil::writeTextAtomically(o.reportDir + "/report.md", synil::doctorMarkdown(report));
  const std::string command = "/usr/bin/python3 '" +
                              synil::sharePath("scripts/plot_doctor_report.py") + "' '" + jsonPath +
                              "' '" + o.reportDir + "'";
  if (std::system(command.c_str()) != 0)
    std::fprintf(stderr,
                 "warning: the plots were not drawn (%s failed); report.md and "
                 "doctor.json are complete\n",
                 command.c_str());
}

int run(const Options& o) {
  const auto start = std::chrono::steady_clock::now();
  synil::DoctorInput in = synil::loadDoctorInput(o.input, o.load);
  for (const std::string& w : in.warnings) std::fprintf(stderr, "note: %s\n", w.c_str());
  if (in.data.episodes.empty() && in.unreadable.empty())
    throw synil::InputError(o.input + ": no episodes");
  synil::NormalizationStats stats;
  if (!o.statsIn.empty()) stats = synil::loadStats(o.statsIn);
  const synil::DoctorReport report =
      synil::runDoctor(in.data, in.evidence, in.unreadable, o.statsIn.empty() ? nullptr : &stats,
                       o.statsIn, o.params, o.input);
  const std::string json = synil::doctorJson(report);
  if (!o.json.empty()) synil::writeTextAtomically(o.json, json);
  if (!o.reportDir.empty()) writeReportDir(o, report, json);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet) std::fputs(synil::doctorTable(report, o.rows).c_str(), stdout);
  std::printf("synil_doctor: %zu episodes checked in %.2f s%s%s\n", report.episodes.size(), seconds,
              o.json.empty() ? "" : ("; JSON " + o.json).c_str(),
              o.reportDir.empty() ? "" : ("; report " + o.reportDir + "/report.md").c_str());
  if (o.failOn == "never") return kExitOk;
  return synil::doctorExitCode(report, synil::parseSeverity(o.failOn, "--fail-on")) ? kExitFindings
                                                                                    : kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int { return run(parseOptions(argc, argv)); });
}
