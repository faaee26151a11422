// Where synil's shared files (config/, scripts/) are, in one place for every tool and node.
#pragma once

#include <string>

namespace synil {

// The directory holding config/ and scripts/: $SYNIL_SHARE_DIR if set; else <prefix>/share/synil
// of the prefix the binary runs from (found from libsynil_core.so's or the executable's own
// location, never from a path recorded at build time). In the catkin devel space that directory
// links config/ to the source tree, and the source tree is returned. Throws InputError naming
// every place looked at when none has a config/ directory.
std::string shareDir();
// shareDir() + "/" + relative, e.g. sharePath("config/operators.yaml").
std::string sharePath(const std::string& relative);

// The built-in arm task's model and the scripted operators' parameters.
std::string defaultArmModelPath();
// config/mujoco/arm_<task>.xml of a built-in task ("can", "square").
std::string defaultTaskModelPath(const std::string& task);
std::string defaultOperatorsPath();

}  // namespace synil
