// A Dataset as bytes and back, exactly (every field, every bit of every value): how a dataset
// read in an isolated child process (isolated_read.h) reaches its parent. Private to synil_io;
// not a file format (no version, same process image on both ends).
#pragma once

#include <string>

#include "synil/core/dataset.h"

namespace synil {
namespace detail {

std::string datasetToBytes(const Dataset& dataset);
// Throws std::runtime_error on bytes that are not a whole datasetToBytes answer.
Dataset datasetFromBytes(const std::string& bytes);

}  // namespace detail
}  // namespace synil
