#include "stage_key.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "synil/core/version.h"
#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/task_scheduler.h"

namespace synil {

namespace fs = std::filesystem;

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string exactNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

uint64_t hashFile(const std::string& path, uint64_t h) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fnv1a64(path) ^ h;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i)
      h = (h ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ull;
  }
  return h;
}

CodeKey::CodeKey(const PipelineLayout& layout) : binDir_(layout.binDir) {
  libraries_ = fnv1a64(std::string(kSynilVersion) + " " + kSynilGitHash);
  std::vector<std::string> libs;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(fs::path(binDir_).parent_path(), error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("libsynil_", 0) == 0 && entry.path().extension() == ".so")
      libs.push_back(entry.path().string());
  }
  std::sort(libs.begin(), libs.end());
  for (const std::string& lib : libs) libraries_ = hashFile(lib, libraries_);
}

std::string CodeKey::operator()(const std::vector<std::string>& command,
                                const std::vector<std::string>& extra) const {
  uint64_t h = libraries_;
  for (const std::string& arg : command)
    if (arg.rfind(binDir_ + "/", 0) == 0 || (arg.size() > 3 && arg.substr(arg.size() - 3) == ".py"))
      h = hashFile(arg, h);
  for (const std::string& program : extra) h = hashFile(binDir_ + "/" + program, h);
  char text[40];
  std::snprintf(text, sizeof text, "\ncode %016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace synil
