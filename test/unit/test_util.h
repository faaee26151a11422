// Helpers the unit tests share: a private temporary directory (so no test writes fixed names
// into the shared temp directory, where two runs at once would collide, and nothing is left
// behind), reading and writing small files, and running a tool with its output captured.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "synil/core/dataset.h"
#include "synil/core/errors.h"

namespace synil_test {

// A fresh, uniquely named directory under the system temp directory (TMPDIR or /tmp), removed
// with everything in it when the object goes.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "synil_test") {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    if (!::mkdtemp(pattern.data()))
      throw std::runtime_error("mkdtemp failed for " + pattern);  // no test can run without it
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;  // a destructor must not throw; a leftover is all that can happen
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // A path inside the directory.
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// A fresh directory that lives until the test program ends: for helpers that hand out paths.
inline std::string freshTempDir(const std::string& prefix = "synil_test") {
  static std::vector<std::unique_ptr<TempDir>> dirs;
  dirs.push_back(std::make_unique<TempDir>(prefix));
  return dirs.back()->path();
}

// A path in one fresh directory shared by the whole test program (removed when it ends).
inline std::string tempPath(const std::string& name) {
  static const TempDir dir("synil_test");
  return dir.file(name);
}

inline std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// A plain comma-separated file (no quoting) as one map per row, keyed by the header's names.
inline std::vector<std::map<std::string, std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& text) {
    std::vector<std::string> cells;
    std::stringstream s(text);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!text.empty() && text.back() == ',') cells.push_back("");
    return cells;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size(); ++i) row[header[i]] = i < cells.size() ? cells[i] : "";
    rows.push_back(row);
  }
  return rows;
}

inline bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// A profile with one of its lines replaced, written into `dir` as p.yaml: for tests of an
// optional profile field (left out, set to each value, set to garbage). Throws if the line is
// not in the profile, so a renamed field fails the test instead of testing nothing.
class ProfileWithLine {
 public:
  ProfileWithLine(const TempDir& dir, const std::string& profilePath, const std::string& line)
      : dir_(dir), text_(readAll(profilePath)), line_(line), at_(text_.find(line)) {
    if (at_ == std::string::npos)
      throw std::runtime_error(profilePath + " has no line '" + line + "'");
  }
  std::string with(const std::string& replacement) const {
    std::string changed = text_;
    changed.replace(at_, line_.size(), replacement);
    writeFile(dir_.file("p.yaml"), changed);
    return dir_.file("p.yaml");
  }

 private:
  const TempDir& dir_;
  std::string text_, line_;
  size_t at_;
};

struct RunResult {
  int exitCode = -1;  // -1 when the command did not exit normally
  std::string out, err;
};

// Runs a shell command with stdout and stderr captured through files in `dir`.
inline RunResult runCapture(const std::string& command, const std::string& dir) {
  const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  const int status = std::system((command + " >" + out + " 2>" + err).c_str());
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readAll(out);
  r.err = readAll(err);
  return r;
}

// The message of the synil::InputError `f` throws, or "(no InputError)".
inline std::string inputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const synil::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// Two episodes are the same to the bit: samples, final state, rewards and metadata.
inline void expectSameEpisode(const synil::Episode& a, const synil::Episode& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.states.rows(), b.states.rows()) << a.name;
  ASSERT_EQ(a.states.cols(), b.states.cols());
  ASSERT_EQ(a.actions.cols(), b.actions.cols());
  EXPECT_TRUE((a.states.array() == b.states.array()).all()) << a.name;
  EXPECT_TRUE((a.actions.array() == b.actions.array()).all()) << a.name;
  ASSERT_EQ(a.finalState.size(), b.finalState.size()) << a.name;
  EXPECT_TRUE((a.finalState.array() == b.finalState.array()).all()) << a.name;
  ASSERT_EQ(a.rewards.size(), b.rewards.size()) << a.name;
  EXPECT_TRUE((a.rewards.array() == b.rewards.array()).all()) << a.name;
  EXPECT_EQ(a.info.operatorId, b.info.operatorId);
  EXPECT_EQ(a.info.tier, b.info.tier);
  EXPECT_EQ(a.info.task, b.info.task);
  EXPECT_EQ(a.info.seed, b.info.seed);
  EXPECT_EQ(a.info.success, b.info.success);
  EXPECT_EQ(a.info.dropped, b.info.dropped);
}

}  // namespace synil_test
