// synil_pusht_fidelity: how faithfully PushTTask (Chipmunk2D) reproduces recorded Push-T
// demonstrations: the seeded resets, an open-loop replay of every demo and one step from every
// recorded state (docs/pusht.md).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "pusht_replay.h"
#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/errors.h"
#include "synil/io/hdf5_io.h"
#include "synil/sim/pusht_task_reward.h"

namespace {

const char* kUsage =
    R"(usage: synil_pusht_fidelity --input pusht.hdf5 [--agent-key agent_pos] [--block-key block_pose]
                             [--demos N] [--csv per_demo.csv] [--goal X,Y,ANGLE]...

Replays Push-T demonstrations in robomimic's layout (data/demo_<i>/obs/<agent-key> T x 2,
obs/<block-key> T x 3, actions T x 2: what diffusion_policy's demo_pusht.py records) on
PushTTask and prints:
  reset      demos demo_N whose first state equals PushTTask::reset(N) (demo_pusht.py records
             episode N with seed N) within 1e-4
  open loop  from each demo's first state, its recorded actions in turn: block position [px],
             block angle [rad] and agent position [px] errors over all steps (median, p95,
             max), the errors at each demo's last step
  goals      per goal: recorded vs replayed final coverage; demos with coverage > 0.95 at the
             recorded last state and after the last action (replayed, no recorded state);
             demos consistent with having ended at PushTEnv's done for that goal (after the
             last action > 0.95, at every recorded state after the first <= 0.95)
  one step   from every recorded state t (velocities assumed, see below), action t, against
             state t+1 (median, p95), for each velocity assumption:
             agent pd: the velocity the PD law implies from states t-1, t and action t-1;
             fd: finite differences over the last 0.1 s; zero: PushTEnv's reset_to_state;
             and, from the replay's own states and exact velocities in a fresh space, what
             the missing cached contact impulses alone cost

  --demos N          only the first N demos
  --csv FILE         one row per demo (open-loop errors, coverages for the first goal)
  --goal X,Y,A       a goal for the coverage checks, repeatable (default: the environment's
                     256,256,0.7853981633974483 and docs/real_human.md's median end pose
                     355.76,354.97,0.7833)

exit status: 0 ok, 2 bad input, 1 internal error
)";

struct Summary {
  double median, p95, max;
};
Summary summarise(const std::vector<double>& v) {
  return {synil::quantile(v, 0.5), synil::quantile(v, 0.95), synil::quantile(v, 1.0)};
}
void printErrors(const char* label, const synil::PushTStateErrors& e) {
  const Summary p = summarise(e.block_position), a = summarise(e.block_angle),
                g = summarise(e.agent_position);
  std::printf(
      "  %-24s block pos median %.4g p95 %.4g max %.4g px | angle median %.4g p95 %.4g max %.4g "
      "rad | agent median %.3g p95 %.3g px\n",
      label, p.median, p.p95, p.max, a.median, a.p95, a.max, g.median, g.p95);
}

synil::PlanarPose parsePose(const std::string& flag, const std::string& text) {
  const std::vector<std::string> parts = synil::commaList(text);
  if (parts.size() != 3) throw synil::InputError(flag + ": expected X,Y,ANGLE, got '" + text + "'");
  double v[3];
  for (int k = 0; k < 3; ++k) {
    char* end = nullptr;
    v[k] = std::strtod(parts[k].c_str(), &end);
    if (end == parts[k].c_str() || *end != '\0' || !std::isfinite(v[k]))
      throw synil::InputError(flag + ": '" + parts[k] + "' is not a number");
  }
  return {v[0], v[1], v[2]};
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int {
    std::string input, csv, agentKey = "agent_pos", blockKey = "block_pose";
    int maxDemos = -1;
    std::vector<synil::PlanarPose> goals;
    synil::CommandLine args(argc, argv, kUsage);
    while (args.next()) {
      if (args.is("--input"))
        input = args.value();
      else if (args.is("--agent-key"))
        agentKey = args.value();
      else if (args.is("--block-key"))
        blockKey = args.value();
      else if (args.is("--demos"))
        maxDemos = args.integer(1);
      else if (args.is("--csv"))
        csv = args.value();
      else if (args.is("--goal"))
        goals.push_back(parsePose("--goal", args.value()));
      else
        args.unknown();
    }
    synil::requireOption(input, "--input");
    if (goals.empty()) goals = {synil::kPushTGoalPose, {355.76, 354.97, 0.7833}};
    synil::RobomimicReadOptions read;
    read.obsKeys = {agentKey, blockKey};
    std::vector<synil::PushTDemo> demos =
        synil::pushTDemos(synil::readRobomimicHdf5(input, read), input);
    if (maxDemos > 0 && static_cast<size_t>(maxDemos) < demos.size()) demos.resize(maxDemos);

    // Resets.
    int resetMatches = 0, resetChecked = 0;
    for (const auto& d : demos) {
      if (d.seed < 0 || d.seed > 0xffffffffL) continue;
      ++resetChecked;
      synil::PushTTask task;
      task.reset(static_cast<uint32_t>(d.seed));
      const synil::PushTState s = task.state();
      bool same = true;
      for (int k = 0; k < synil::pusht::kStateDim; ++k)
        same = same && std::abs(s[k] - d.states[0][k]) <= 1e-4;
      resetMatches += same;
    }
    std::printf("%s: %zu demos\n", input.c_str(), demos.size());
    std::printf("reset: %d of %d demo_N first states equal PushTTask::reset(N) within 1e-4\n",
                resetMatches, resetChecked);

    // Open loop.
    std::vector<synil::PushTOpenLoop> replays;
    synil::PushTStateErrors all, last;
    for (const auto& d : demos) {
      replays.push_back(synil::replayOpenLoop(d));
      all.append(replays.back().errors);
      last.add(replays.back().final_simulated, d.states.back());
    }
    std::printf("open loop (%zu steps):\n", all.block_position.size());
    printErrors("all steps", all);
    printErrors("each demo's last step", last);

    // Goals.
    std::FILE* out = nullptr;
    if (!csv.empty()) {
      out = std::fopen(csv.c_str(), "w");
      if (!out) throw synil::InputError(csv + ": cannot open for writing");
      std::fprintf(out,
                   "demo,steps,final_block_pos_err_px,final_angle_err_rad,median_block_pos_err_px,"
                   "recorded_final_coverage,replayed_final_coverage,replayed_terminal_coverage\n");
    }
    std::printf("goals (%zu demos):\n", demos.size());
    for (size_t g = 0; g < goals.size(); ++g) {
      std::vector<double> diff;
      int recSuccess = 0, termSuccess = 0, endedAtDone = 0;
      for (size_t i = 0; i < demos.size(); ++i) {
        const auto& d = demos[i];
        const auto rec = synil::pushTOutcome(d.states.back(), goals[g]);
        const auto fin = synil::pushTOutcome(replays[i].final_simulated, goals[g]);
        const auto term = synil::pushTOutcome(replays[i].terminal_simulated, goals[g]);
        diff.push_back(std::abs(fin.coverage - rec.coverage));
        recSuccess += rec.success;
        termSuccess += term.success;
        bool earlier = false;
        for (size_t t = 1; t < d.states.size() && !earlier; ++t)
          earlier = synil::pushTOutcome(d.states[t], goals[g]).success;
        endedAtDone += term.success && !earlier;
        if (out && g == 0)
          std::fprintf(out, "%s,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", d.name.c_str(),
                       d.states.size(), last.block_position[i], last.block_angle[i],
                       synil::quantile(replays[i].errors.block_position, 0.5), rec.coverage,
                       fin.coverage, term.coverage);
      }
      const Summary cd = summarise(diff);
      std::printf(
          "  (%.2f, %.2f, %.4f): final coverage |replayed - recorded| median %.3g max %.3g; "
          "> 0.95 at the recorded last state %d, after the last action %d; ended at done %d\n",
          goals[g].x, goals[g].y, goals[g].angle, cd.median, cd.max, recSuccess, termSuccess,
          endedAtDone);
    }
    if (out) std::fclose(out);

    // One step.
    using VS = synil::PushTVelocitySource;
    const struct {
      const char* label;
      synil::PushTVelocityAssumption a;
    } assumptions[] = {{"agent pd, block fd", {VS::kPdConsistent, VS::kFiniteDifference}},
                       {"agent pd, block zero", {VS::kPdConsistent, VS::kZero}},
                       {"agent fd, block fd", {VS::kFiniteDifference, VS::kFiniteDifference}},
                       {"agent zero, block zero", {VS::kZero, VS::kZero}}};
    std::printf("one step:\n");
    for (const auto& as : assumptions) {
      synil::PushTStateErrors e;
      for (const auto& d : demos) e.append(synil::replayOneStep(d, as.a));
      printErrors(as.label, e);
    }
    synil::PushTStateErrors fresh;
    for (const auto& d : demos) fresh.append(synil::replayOneStepFromReplay(d));
    std::printf(
        "one step from the replay's own states and velocities, in a fresh space (against "
        "the replay, not the recording):\n");
    printErrors("no cached impulses", fresh);
    return synil::kExitOk;
  });
}
