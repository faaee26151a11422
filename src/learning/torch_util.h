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

// torch intra-op threads AND the BLAS's own pool (Debian's torch calls OpenBLAS, whose pthread
// pool ignores torch::set_num_threads: left at its default it oversubscribes 2 shared cores).
void setThreads(int threads);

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

// target <- (1 - rate) target + rate source, parameter by parameter (the critics' target
// networks of IQL and SAC).
void polyak(torch::nn::Module& target, const torch::nn::Module& source, double rate);
// A deep copy of a network (a target network's start).
torch::nn::Sequential cloneNet(const torch::nn::Sequential& net);

// Module weights in and out of a sub-archive named `key`.
void writeModule(torch::serialize::OutputArchive& archive, const std::string& key,
                 const torch::nn::Module& module);
void readModule(torch::serialize::InputArchive& archive, const std::string& key,
                torch::nn::Module& module, const std::string& path);

}  // namespace detail
}  // namespace synil
