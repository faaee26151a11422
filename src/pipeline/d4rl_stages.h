// The D4RL plan's data stage (d4rl_plan.h): one robot's behaviour data, made by synil_make_d4rl.
// The shared stages over each dataset are stage_builders.h's.
#pragma once

#include <string>

#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/pipeline_profile.h"
#include "synil/pipeline/task_scheduler.h"

namespace synil {

// "d4rl_hopper".
std::string d4rlDataStageId(const std::string& robot);
// The robot's datasets and reference returns: an ARS behaviour learner and its snapshots
// (d4rl.behaviour ars), or a rebuild from the committed SAC bundle (sac_bundle; InputError if the
// bundle is missing).
PipelineTask d4rlDataStage(const PipelineProfile& profile, const PipelineLayout& layout,
                           const std::string& robot);

}  // namespace synil
