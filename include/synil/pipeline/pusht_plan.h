// The pusht profile (config/pusht.yaml, docs/pusht.md): policies trained on the 151 human Push-T
// demonstrations and run on PushTTask in-process. pusht_data writes the demonstrations with the
// coverage reward toward the goal they end at and actions on [-1, 1] (synil_pusht_reward); then
// synergy scores, the SSRR reward model, BC / SynIL / IQL with the true coverage reward / IQL with
// the sparse success reward per seed, each with a learning curve and evaluated on 50 seeded
// resets; table.md and the curves (scripts/pusht_table.py). pipeline.curation adds BC rows on the
// demos synil_curate keeps (curation_stages.h), the oracle's label being the max coverage reward
// toward the environment's goal.
#pragma once

#include <string>
#include <vector>

#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/pipeline_profile.h"
#include "synil/pipeline/plan_method.h"
#include "synil/pipeline/task_scheduler.h"

namespace synil {

const std::vector<PlanMethod>& pushTMethods();
// InputError naming `where` unless `ids` are distinct ids of pushTMethods().
void checkPushTMethods(const std::vector<std::string>& ids, const std::string& where);

// The human demonstrations, relative to the source tree.
inline constexpr const char* kPushTHumanDemos = "data/real_human/pusht_human/pusht-human.hdf5";

// Where a pusht run keeps its dataset, under layout.runDir (the rest is PipelineLayout's).
std::string pushTDataset(const PipelineLayout& layout);
// With pipeline.curation: the same demos rewarded toward the environment's goal, the oracle's
// label source (docs/pusht.md).
std::string pushTLabelDataset(const PipelineLayout& layout);

// InputError unless the profile's pipeline.benchmark is pusht.
std::vector<PipelineTask> planPushTPipeline(const PipelineProfile& profile,
                                            const PipelineLayout& layout);

}  // namespace synil
