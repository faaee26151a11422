#include "torch_util.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "synil/core/atomic_file.h"
#include "synil/core/errors.h"
#include "synil/learning/compute_threads.h"

// Exported by OpenBLAS when it is the BLAS torch was loaded with, by libgomp when torch runs
// on OpenMP; null otherwise.
extern "C" void openblas_set_num_threads(int threads) __attribute__((weak));
extern "C" int openblas_get_num_threads() __attribute__((weak));
extern "C" int omp_get_max_threads() __attribute__((weak));

namespace synil {

void applyComputeThreads(int threads) {
  if (threads < 1)
    throw std::invalid_argument("compute threads must be >= 1, not " + std::to_string(threads));
  // With the OpenMP backend this is also omp_set_num_threads for the calling thread.
  torch::set_num_threads(threads);
  if (openblas_set_num_threads != nullptr) openblas_set_num_threads(threads);
}

ComputeThreads currentComputeThreads() {
  ComputeThreads now;
  now.torchIntraOp = torch::get_num_threads();
  now.openblas = openblas_get_num_threads != nullptr ? openblas_get_num_threads() : -1;
  now.openmp = omp_get_max_threads != nullptr ? omp_get_max_threads() : -1;
  return now;
}

namespace detail {

torch::nn::Sequential makeMlp(int in, int hidden, int out) {
  torch::nn::Sequential net;
  int width = in;
  for (int layer = 0; layer < kHiddenLayers; ++layer) {
    net->push_back(torch::nn::Linear(width, hidden));
    net->push_back(torch::nn::ReLU());
    width = hidden;
  }
  net->push_back(torch::nn::Linear(width, out));
  return net;
}

torch::Tensor toFloatTensor(const RowMatrix& rows) {
  torch::Tensor t = torch::from_blob(const_cast<double*>(rows.data()), {rows.rows(), rows.cols()},
                                     torch::kFloat64);
  return t.to(torch::kFloat32).contiguous();
}

namespace {

torch::Tensor doubleTensor(const Eigen::VectorXd& v) {
  return torch::from_blob(const_cast<double*>(v.data()), {v.size()}, torch::kFloat64).clone();
}

Eigen::VectorXd fromDoubleTensor(const torch::Tensor& t, long expected, const std::string& what,
                                 const std::string& path) {
  if (t.dim() != 1 || t.size(0) != expected || t.scalar_type() != torch::kFloat64)
    throw InputError(path + ": '" + what + "' is not " + std::to_string(expected) +
                     " float64 values");
  torch::Tensor c = t.contiguous();
  return Eigen::Map<const Eigen::VectorXd>(c.data_ptr<double>(), expected);
}

}  // namespace

void writeStats(torch::serialize::OutputArchive& archive, const NormalizationStats& stats) {
  archive.write("stats/mean", doubleTensor(stats.mean));
  archive.write("stats/std", doubleTensor(stats.std));
  archive.write("stats/scale", doubleTensor(stats.scale));
  archive.write("stats/dims", torch::tensor({static_cast<int64_t>(stats.stateDim),
                                             static_cast<int64_t>(stats.actionDim),
                                             static_cast<int64_t>(stats.count)}));
  std::string names;
  for (const std::string& n : stats.names) names += n + "\n";
  writeString(archive, "stats/names", names);
}

NormalizationStats readStats(torch::serialize::InputArchive& archive, const std::string& path) {
  NormalizationStats stats;
  torch::Tensor dims;
  if (!archive.try_read("stats/dims", dims) || dims.numel() != 3)
    throw InputError(path + ": no normalisation statistics ('stats/dims') in the file");
  stats.stateDim = static_cast<int>(dims[0].item<int64_t>());
  stats.actionDim = static_cast<int>(dims[1].item<int64_t>());
  stats.count = dims[2].item<int64_t>();
  for (const char* key : {"mean", "std", "scale"}) {
    torch::Tensor t;
    if (!archive.try_read(std::string("stats/") + key, t))
      throw InputError(path + ": missing 'stats/" + key + "'");
    Eigen::VectorXd v = fromDoubleTensor(t, stats.dims(), std::string("stats/") + key, path);
    if (std::string(key) == "mean") stats.mean = v;
    if (std::string(key) == "std") stats.std = v;
    if (std::string(key) == "scale") stats.scale = v;
  }
  std::istringstream names(readString(archive, "stats/names", path));
  for (std::string line; std::getline(names, line);) stats.names.push_back(line);
  for (int d = 0; d < stats.dims(); ++d)
    if (stats.std[d] < kConstantDimensionStd) stats.constantDimensions.push_back(d);
  return stats;
}

void writeString(torch::serialize::OutputArchive& archive, const std::string& key,
                 const std::string& value) {
  archive.write(key, c10::IValue(value));
}

std::string readString(torch::serialize::InputArchive& archive, const std::string& key,
                       const std::string& path) {
  c10::IValue value;
  if (!archive.try_read(key, value) || !value.isString())
    throw InputError(path + ": missing field '" + key + "' (not a synil artefact of this kind?)");
  return value.toStringRef();
}

void openArchive(torch::serialize::InputArchive& archive, const std::string& path) {
  if (!std::ifstream(path)) throw InputError(path + ": cannot open for reading");
  try {
    archive.load_from(path);
  } catch (const c10::Error& e) {
    throw InputError(path + ": cannot read as a synil/torch archive (" +
                     std::string(e.what_without_backtrace()) + ")");
  }
}

void saveArchive(torch::serialize::OutputArchive& archive, const std::string& path) {
  replaceFileAtomically(path, [&](const std::string& temporary) {
    try {
      archive.save_to(temporary);
    } catch (const c10::Error& e) {
      throw std::runtime_error(path + ": cannot write (" + std::string(e.what_without_backtrace()) +
                               ")");
    }
  });
}

void writeModule(torch::serialize::OutputArchive& archive, const std::string& key,
                 const torch::nn::Module& module) {
  torch::serialize::OutputArchive sub;
  module.save(sub);
  archive.write(key, sub);
}

void readModule(torch::serialize::InputArchive& archive, const std::string& key,
                torch::nn::Module& module, const std::string& path) {
  torch::serialize::InputArchive sub;
  if (!archive.try_read(key, sub)) throw InputError(path + ": missing network '" + key + "'");
  try {
    module.load(sub);
  } catch (const c10::Error& e) {
    throw InputError(path + ": network '" + key + "' does not match its recorded shape (" +
                     std::string(e.what_without_backtrace()) + ")");
  }
}

torch::Tensor flattenParameters(const std::vector<torch::Tensor>& parameters) {
  if (parameters.empty()) throw std::logic_error("flattenParameters: no parameters");
  int64_t total = 0;
  for (const torch::Tensor& p : parameters) total += p.numel();
  const torch::TensorOptions options = parameters.front().options().requires_grad(false);
  torch::Tensor flat = torch::empty({total}, options), grad = torch::zeros({total}, options);
  torch::NoGradGuard noGrad;
  int64_t offset = 0;
  for (const torch::Tensor& p : parameters) {
    const int64_t n = p.numel();
    torch::Tensor data = flat.narrow(0, offset, n).view(p.sizes());
    data.copy_(p);
    torch::Tensor& variable = const_cast<torch::Tensor&>(p);  // a handle: the same parameter
    variable.set_data(data);
    variable.mutable_grad() = grad.narrow(0, offset, n).view(p.sizes());
    offset += n;
  }
  flat.set_requires_grad(true);
  flat.mutable_grad() = grad;
  return flat;
}

torch::nn::Sequential cloneNet(const torch::nn::Sequential& net) {
  return std::dynamic_pointer_cast<torch::nn::SequentialImpl>(net->clone());
}

torch::Tensor flattenTargets(const torch::nn::Sequential& q1Target,
                             const torch::nn::Sequential& q2Target) {
  std::vector<torch::Tensor> targets = q1Target->parameters();
  for (const auto& p : q2Target->parameters()) targets.push_back(p);
  torch::Tensor flat = flattenParameters(targets);
  for (auto& p : targets) p.mutable_grad() = torch::Tensor();
  flat.mutable_grad() = torch::Tensor();
  flat.set_requires_grad(false);
  return flat;
}

}  // namespace detail
}  // namespace synil
