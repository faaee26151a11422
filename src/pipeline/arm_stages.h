// The arm plan's own stages (pipeline_plan.h): collecting the demonstrations and choosing the
// synergy parameters from them; the shared ones are stage_builders.h's.
#pragma once

#include <vector>

#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/pipeline_profile.h"
#include "synil/pipeline/task_scheduler.h"

namespace synil {

constexpr int kArmOperators = 6;  // two better, two okay, two worse (config/operators.yaml)

// The can task is the default and its commands and stage keys stay as they were; another task
// adds its name to the commands that run the sim (these arguments) and to their keys.
std::vector<std::string> armTaskArgs(const PipelineProfile& profile);
std::string armTaskKey(const PipelineProfile& profile);

// "collect": kArmOperators x demosPerOperator kept demonstrations into layout.demos(), by the
// recorder launch or in-process; checked whole by checkDemonstrations.
PipelineTask collectStage(const PipelineProfile& profile, const PipelineLayout& layout);
// The programs the recorder launch starts (part of the collect stage's code key).
const std::vector<std::string>& recorderPrograms();

// synergy: {horizon: auto and/or eta: auto} (docs/tuning.md): "tune" (synil_tune chooses them
// from the demonstrations; a fixed value stays fixed) and "plot_tuning".
std::vector<PipelineTask> tuneStages(const PipelineProfile& profile, const PipelineLayout& layout);

}  // namespace synil
