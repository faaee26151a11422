// What the arm and the D4RL plans share: what a stage's stamp key is made of besides the profile
// sections it reads (the bytes of the files it reads and of the code it runs), the learning-curve
// plot, and the table task that ends both plans.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "synil/pipeline/pipeline_plan.h"

namespace synil {

// The whole file as a string; std::runtime_error naming it if it cannot be read.
std::string fileText(const std::string& path);
// %.17g: a double that reads back to the same value (command lines, keys).
std::string exactNumber(double v);
// FNV-1a over a file's bytes, continuing from `h` (a missing file hashes as its name).
uint64_t hashFile(const std::string& path, uint64_t h);

// The code a stage runs, as text for its key: synil's version and commit, the bytes of synil's
// libraries and of the stage's own programs (executables and scripts on its command line, plus
// `extra` programs it starts), so a rerun after an update or rebuild re-runs what changed.
class CodeKey {
 public:
  explicit CodeKey(const PipelineLayout& layout);
  std::string operator()(const std::vector<std::string>& command,
                         const std::vector<std::string>& extra = {}) const;

 private:
  std::string binDir_;
  uint64_t libraries_ = 0;
};

// "plot_curves": scripts/plot_learning_curves.py over the run directory's curves, into
// learning_curves.png; it waits for every training run in `trainIds`.
PipelineTask learningCurvesTask(const PipelineLayout& layout, std::vector<std::string> trainIds,
                                const std::string& description);

// The plan's last task, "table": table.md, written in-process by `writeTable` (when given) from
// the profile, the layout and the ids of every task in `earlier`; it waits for `deps`.
PipelineTask tableTask(const std::vector<PipelineTask>& earlier, std::vector<std::string> deps,
                       const PipelineProfile& profile, const PipelineLayout& layout,
                       const ResultsTableWriter& writeTable);

}  // namespace synil
