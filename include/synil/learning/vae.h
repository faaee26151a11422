// A β-VAE over the rows of a matrix: DemInf's learned representation of the states and of the
// actions, whose encoder means the KSG estimator then compares (docs/peer_scorers.md; the
// reference: jhejna/demonstration-information, openx/algs/beta_vae.py and
// configs/quality/vae_robomimic_state.py). LibTorch stays behind the pimpl.
#pragma once

#include <cstdint>
#include <memory>

#include "synil/core/dataset.h"

namespace synil {

// The reference's robomimic-state values, except the stopping rule (docs/peer_scorers.md).
struct VaeParams {
  int latentDim = 0;           // required; DemInf's robomimic state VAEs use the input size − 1
  int hidden = 512;            // encoder and decoder: 2 hidden ReLU layers of this width
  double beta = 0.05;          // weight of the KL term
  double learningRate = 1e-4;  // Adam
  int batchSize = 256;
  long maxSteps = 50000;  // the reference trains exactly this many
  // Early stopping on the held-out loss, checked every evalEvery steps: training ends when
  // `patience` checks in a row bring no new best, and the best weights are kept.
  int evalEvery = 500;
  int patience = 5;
  std::uint32_t seed = 0;
  int threads = 1;
};

struct VaeFit {
  long steps = 0;                      // steps trained
  double heldOutReconstruction = 0.0;  // mean over held-out rows of the squared error (in the
                                       // standardised columns) of decode(encoder mean)
  double heldOutMeanBaseline = 0.0;    // the same for predicting every row as the training mean
};

class Vae {
 public:
  // Trains on `train` (columns standardised with train's statistics), stopping on `heldOut`
  // (rows never trained on, the same columns). Throws std::invalid_argument on bad sizes.
  static Vae train(const RowMatrix& train, const RowMatrix& heldOut, const VaeParams& params,
                   VaeFit* fit = nullptr);
  ~Vae();
  Vae(Vae&&) noexcept;
  Vae& operator=(Vae&&) noexcept;

  int inputDim() const;
  int latentDim() const;
  RowMatrix encodeMean(const RowMatrix& rows) const;   // rows x latentDim
  RowMatrix reconstruct(const RowMatrix& rows) const;  // decode(encodeMean), original units

 private:
  struct Impl;
  explicit Vae(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace synil
