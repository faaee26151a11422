// Recovering an unindexed or truncated bag (bag_io.h: reindexBag).
//
// The rosbag C++ API has no reindex, so this runs Debian's `rosbag reindex` CLI (python3-rosbag)
// on the input with --output-dir pointing at a fresh temporary directory beside the output; the
// input file is only read. The result is opened with the C++ API to check it, then renamed into
// place without replacing anything. The CLI reads the file record by record and keeps every
// complete chunk; messages still in the writer's memory at the crash are lost.
#include <fcntl.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bag_common.h"
#include "child_process.h"
#include "synil/core/errors.h"
#include "synil/data/bag_io.h"

namespace synil {
namespace {

std::string rosbagCli() {
  if (const char* env = std::getenv("SYNIL_ROSBAG_CLI")) return env;
  return "/usr/bin/rosbag";
}

std::string directoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// Removes the temporary directory and what is in it (one level).
void removeTemp(const std::string& dir, const std::vector<std::string>& files) {
  for (const std::string& f : files) ::unlink((dir + "/" + f).c_str());
  ::rmdir(dir.c_str());
}

}  // namespace

std::string defaultReindexOutput(const std::string& input) {
  const std::string active = std::string(".bag") + kActiveSuffix;
  if (bag_detail::endsWith(input, active)) return input.substr(0, input.size() - 7);
  if (bag_detail::endsWith(input, ".bag"))
    return input.substr(0, input.size() - 4) + ".reindexed.bag";
  return input + ".reindexed.bag";
}

ReindexResult reindexBag(const std::string& input, const std::string& outputArg) {
  const std::string output = outputArg.empty() ? defaultReindexOutput(input) : outputArg;
  struct stat st;
  if (::stat(input.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw InputError(input + ": cannot open (no such file)");
  if (::stat(output.c_str(), &st) == 0)
    throw InputError(output + ": already exists, not overwriting it (choose --output)");
  {
    std::ifstream in(input, std::ios::binary);
    char magic[13] = {};
    in.read(magic, 13);
    if (std::string(magic, 13) != "#ROSBAG V2.0\n")
      throw InputError(input + ": not a rosbag 2.0 file (no '#ROSBAG V2.0' header)");
  }

  std::string tmpl = directoryOf(output) + "/.synil_reindex_XXXXXX";
  if (!::mkdtemp(tmpl.data()))
    throw std::runtime_error(directoryOf(output) +
                             ": cannot create a temporary directory: " + std::strerror(errno));
  const std::string tmp = tmpl;
  const std::string base = bag_detail::stem(input, "");
  const std::string recovered = tmp + "/" + base;
  const std::string log = tmp + "/reindex.log";
  const std::vector<std::string> tempFiles = {base, "reindex.log"};
  const std::string cli = rosbagCli();
  if (::access(cli.c_str(), X_OK) != 0) {
    removeTemp(tmp, tempFiles);
    throw std::runtime_error(cli +
                             " not found: install Debian's python3-rosbag (rosbag CLI), or "
                             "set SYNIL_ROSBAG_CLI");
  }
  const int status = detail::runLogged({cli, "reindex", "-q", "--output-dir", tmp, input}, log);
  const std::string messages = detail::readText(log);

  ReindexResult result;
  result.output = output;
  try {
    if (status != 0 || ::stat(recovered.c_str(), &st) != 0)
      throw InputError(input + ": rosbag reindex could not recover it (exit " +
                       std::to_string(status) + "): " + messages);
    rosbag::Bag bag;
    try {
      bag.open(recovered, rosbag::bagmode::Read);
      rosbag::View view(bag);
      for (const rosbag::MessageInstance& m : view) {
        ++result.messages;
        if (m.getDataType() == "synil/StateAction") ++result.stateActions;
        if (m.getTopic() == kMetadataTopic) result.hasMetadata = true;
      }
    } catch (const rosbag::BagException& e) {
      throw InputError(input + ": the reindexed bag is still unreadable (" + e.what() +
                       "): " + messages);
    }
    bag.close();
    if (result.messages == 0)
      throw InputError(input +
                       ": nothing could be recovered (no complete chunk before the end of "
                       "the file)");
    bag_detail::renameNoReplace(recovered, output);
  } catch (...) {
    removeTemp(tmp, tempFiles);
    throw;
  }
  removeTemp(tmp, tempFiles);
  return result;
}

}  // namespace synil
