// The paper's D4RL numbers, which table.md prints beside a run's own (d4rl_plan.h).
#include <vector>

#include "synil/pipeline/d4rl_plan.h"

namespace synil {

const D4rlPaperRow* d4rlPaperRow(const std::string& robot, const std::string& kind) {
  // The paper's tables "Correlation coefficients between the synergy-based and true rewards in
  // D4RL" and "Performance of each algorithm in D4RL" (normalised return, 10 episodes).
  struct Entry {
    const char* robot;
    const char* kind;
    D4rlPaperRow row;
  };
  static const std::vector<Entry> rows{
      {"half_cheetah",
       "medium",
       {"halfcheetah-medium-v2", 0.9482, "42.7 ± 0.3", "45.4 ± 0.2", "47.4 ± 0.2"}},
      {"hopper", "medium", {"hopper-medium-v2", 0.9526, "54.4 ± 1.7", "46.6 ± 3.8", "54.4 ± 3.5"}},
      {"walker2d",
       "medium",
       {"walker2d-medium-v2", 0.5809, "71.7 ± 6.3", "72.0 ± 5.4", "80.0 ± 4.9"}},
      {"half_cheetah",
       "medium-replay",
       {"halfcheetah-medium-replay-v2", 0.8039, "37.1 ± 2.4", "40.6 ± 1.4", "44.3 ± 0.5"}},
      {"hopper",
       "medium-replay",
       {"hopper-medium-replay-v2", 0.5314, "14.4 ± 2.4", "99.9 ± 0.5", "66.5 ± 8.1"}},
      {"walker2d",
       "medium-replay",
       {"walker2d-medium-replay-v2", 0.8263, "15.5 ± 6.4", "74.5 ± 3.0", "69.5 ± 7.9"}},
      {"half_cheetah",
       "medium-expert",
       {"halfcheetah-medium-expert-v2", 0.9959, "60.9 ± 5.0", "90.9 ± 1.3", "87.0 ± 3.1"}},
      {"hopper",
       "medium-expert",
       {"hopper-medium-expert-v2", 0.8718, "51.4 ± 1.8", "80.9 ± 8.0", "2.2 ± 0.0"}},
      {"walker2d",
       "medium-expert",
       {"walker2d-medium-expert-v2", 0.8655, "80.0 ± 5.8", "108.9 ± 0.3", "110.7 ± 0.5"}},
  };
  for (const Entry& e : rows)
    if (robot == e.robot && kind == e.kind) return &e.row;
  return nullptr;
}

}  // namespace synil
