// What a stage's stamp key is made of besides the profile sections it reads: the bytes of the
// files it reads and of the code it runs (the stages themselves: stage_builders.h).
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

}  // namespace synil
