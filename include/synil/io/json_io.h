// JSON files: written with nlohmann::json doing the escaping and the file replaced atomically
// (synil/core/atomic_file.h), so a reader (the pipeline's results table, a plot script) sees the
// old file or the new one, never a half-written one; read with errors that name the file.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "synil/core/atomic_file.h"
#include "synil/core/errors.h"

namespace synil {

// Throws std::runtime_error naming `path` if the directory is not writable or a write fails;
// `path` is then left as it was.
inline void writeJsonAtomically(const std::string& path, const nlohmann::json& value) {
  // Invalid UTF-8 (say, in a file name) is written as U+FFFD rather than failing the write.
  const std::string text =
      value.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

// The whole file as JSON; InputError "PATH: cannot open the WHAT" or "PATH: not JSON: ...".
inline nlohmann::json readJsonFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the " + what);
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
  return j;
}

// The field `name` of the object `j` read from `path`; InputError naming both when missing.
inline const nlohmann::json& jsonField(const nlohmann::json& j, const std::string& path,
                                       const char* name) {
  if (!j.is_object() || !j.contains(name))
    throw InputError(path + ": missing field '" + name + "'");
  return j.at(name);
}

}  // namespace synil
