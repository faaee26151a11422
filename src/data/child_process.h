// Running a helper program as a child process (the LeRobot converter, `rosbag reindex`), its
// output captured in a log file. Internal to synil_data.
#pragma once

#include <string>
#include <vector>

namespace synil::detail {

// Runs args[0] (a path, no PATH lookup) with args[1..], stdout and stderr to `logPath`; the exit
// status, or -1 if it did not run to an exit (could not start, or a signal).
int runLogged(const std::vector<std::string>& args, const std::string& logPath);

// The whole file as text ("" when it cannot be read).
std::string readText(const std::string& path);

}  // namespace synil::detail
