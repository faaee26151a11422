// Private to the learning library (never installed, never included by a public header): the MLP
// builder and the archive helpers every saved artefact (reward model, policy) shares.
#pragma once

#include <torch/torch.h>

#include <string>

#include "synil/core/dataset.h"
#include "synil/core/normalizer.h"

namespace synil {
namespace detail {

constexpr int kHiddenLayers = 2;

// in -> hidden -> ReLU -> hidden -> ReLU -> out (docs/method.md §5, §6: 2 hidden ReLU layers).
torch::nn::Sequential makeMlp(int in, int hidden, int out);

// float32 copy of a row-major double matrix (rows x cols).
torch::Tensor toFloatTensor(const RowMatrix& rows);

// Statistics as float64 tensors (exact) plus their names, under `prefix` in the archive.
void writeStats(torch::serialize::OutputArchive& archive, const NormalizationStats& stats);
NormalizationStats readStats(torch::serialize::InputArchive& archive, const std::string& path);

void writeString(torch::serialize::OutputArchive& archive, const std::string& key,
                 const std::string& value);
// Throws InputError naming the file when the key is missing (not a synil artefact).
std::string readString(torch::serialize::InputArchive& archive, const std::string& key,
                       const std::string& path);

// Opens a torch archive; InputError naming the file when it is missing or not an archive.
void openArchive(torch::serialize::InputArchive& archive, const std::string& path);
// Writes via PATH.partial and a rename, so a crash never leaves a half-written artefact.
void saveArchive(torch::serialize::OutputArchive& archive, const std::string& path);

// Moves `parameters` into one contiguous buffer (each becomes a view of it, with its gradient a
// view of a second buffer) and returns that buffer as a leaf whose gradient is the second one.
// An optimiser over the buffer does per op one kernel over all of them instead of one per
// parameter: the same elementwise arithmetic, a tenth of the dispatches for a 2 x 256 MLP.
// Gradients must then be zeroed, never set to none (AccumulateGrad adds into the views).
torch::Tensor flattenParameters(const std::vector<torch::Tensor>& parameters);

// A deep copy of a network (a target network's start).
torch::nn::Sequential cloneNet(const torch::nn::Sequential& net);

// The twin critics' target networks in one buffer laid out as flattenParameters(q1 then q2),
// so one soft update covers both. The targets are never trained: no gradient buffers.
torch::Tensor flattenTargets(const torch::nn::Sequential& q1Target,
                             const torch::nn::Sequential& q2Target);

// Module weights in and out of a sub-archive named `key`.
void writeModule(torch::serialize::OutputArchive& archive, const std::string& key,
                 const torch::nn::Module& module);
void readModule(torch::serialize::InputArchive& archive, const std::string& key,
                torch::nn::Module& module, const std::string& path);

}  // namespace detail
}  // namespace synil
