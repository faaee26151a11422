// The HDF5 readers themselves, calling libhdf5 in this process. hdf5_io.h's public readers run
// them in an isolated child (hdf5_isolated.cpp): only code already in such a child, or reading a
// file it has just written, calls these directly.
#pragma once

#include <string>
#include <vector>

#include "synil/io/hdf5_io.h"

namespace synil {
namespace detail {

Dataset readRobomimicHdf5Direct(const std::string& path, const RobomimicReadOptions& options);
std::vector<std::string> robomimicObsKeysDirect(const std::string& path);
Dataset readD4rlHdf5Direct(const std::string& path);
// Robomimic demo order: demo_2 before demo_10; names without a number after the numbered ones.
bool demoNameLess(const std::string& a, const std::string& b);
// A file with the HDF5 signature: robomimic, D4RL or unknown.
Hdf5Layout detectHdf5LayoutDirect(const std::string& path);

}  // namespace detail
}  // namespace synil
