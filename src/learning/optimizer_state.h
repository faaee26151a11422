// Private to the learning library: reading a saved torch optimiser state, with named errors, and
// that of an Adam which steps one flat parameter buffer (detail::flattenParameters), either as
// that optimiser saved it or from the per-parameter state an Adam over the same parameters one
// by one saved (SAC's checkpoints of format 1). Adam's arithmetic is elementwise, so the flat state
// is the per-parameter moments concatenated in the buffer's order, and training continues
// bit-identically from either.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

namespace synil {
namespace detail {

// Reads the optimiser sub-archive `key` into `optimizer`; InputError naming `path` and `key` when
// it is missing or holds another number of parameters.
void readOptimizer(torch::serialize::InputArchive& archive, const std::string& key,
                   torch::optim::Optimizer& optimizer, const std::string& path);

// Reads the optimiser sub-archive `key` into `flat` (an Adam over the one buffer). InputError
// naming `path` and `key` when it is missing, not an Adam state of one tensor, or its moments are
// not the buffer's size (another network's state).
void readFlatAdam(torch::serialize::InputArchive& archive, const std::string& key,
                  torch::optim::Adam& flat, const std::string& path);

// Reads the sub-archive `key`, saved by an Adam over `parameters` one by one, converts it and
// sets it as the state of `flat`, an Adam over the buffer flattenParameters(parameters) made.
// InputError naming `path` and `key` when the count or a shape of the saved moments differs from
// `parameters`, or their step counts differ (one flat state has one step count).
void readPerParameterAdamAsFlat(torch::serialize::InputArchive& archive, const std::string& key,
                                const std::vector<torch::Tensor>& parameters,
                                torch::optim::Adam& flat, const std::string& path);

}  // namespace detail
}  // namespace synil
