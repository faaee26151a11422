#include "synil/core/package_paths.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "synil/core/errors.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

bool hasConfig(const fs::path& dir) {
  std::error_code error;
  return fs::is_directory(dir / "config", error);
}

// The file this code was loaded from: libsynil_core.so in <prefix>/lib, or an executable that
// compiled it in. No build-time path: an installed binary can only find its own prefix.
fs::path loadedObject() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&hasConfig), &info) == 0 || !info.dli_fname) return {};
  std::error_code error;
  const fs::path object = fs::canonical(info.dli_fname, error);
  return error ? fs::path() : object;
}

fs::path executable() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : exe;
}

}  // namespace

std::string shareDir() {
  if (const char* env = std::getenv("SYNIL_SHARE_DIR"); env && *env) {
    if (!hasConfig(env))
      throw InputError(std::string("SYNIL_SHARE_DIR is '") + env + "', which has no config/");
    return env;
  }
  // <prefix>/share/synil beside <prefix>/lib/libsynil_core.so, or beside an executable in
  // <prefix>/lib/synil/. The devel space's share/synil holds only a link config -> the source
  // tree's config/ (CMakeLists.txt), so its canonical parent is the source tree there, and the
  // install space's own directory when installed.
  std::vector<fs::path> candidates;
  for (const fs::path& file : {loadedObject(), executable()}) {
    if (file.empty()) continue;
    candidates.push_back(file.parent_path().parent_path() / "share" / "synil");
    candidates.push_back(file.parent_path().parent_path().parent_path() / "share" / "synil");
  }
  std::string looked = "$SYNIL_SHARE_DIR (unset)";
  for (const fs::path& dir : candidates) {
    if (hasConfig(dir)) {
      std::error_code error;
      const fs::path real = fs::canonical(dir / "config", error);
      return error ? dir.lexically_normal().string() : real.parent_path().string();
    }
    looked += ", " + dir.lexically_normal().string();
  }
  throw InputError("cannot find synil's config/: not in " + looked);
}

std::string sharePath(const std::string& relative) { return shareDir() + "/" + relative; }

std::string defaultArmModelPath() { return sharePath("config/mujoco/arm_can.xml"); }
std::string defaultTaskModelPath(const std::string& task) {
  return sharePath("config/mujoco/arm_" + task + ".xml");
}
std::string defaultOperatorsPath() { return sharePath("config/operators.yaml"); }

}  // namespace synil
