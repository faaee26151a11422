// Synergy score of a window of normalised [s; a] samples (docs/method.md §3–4).
//
// For the centred H x N window X, the eigenvalues of the N x N covariance XᵀX/H are the same
// non-zero values as those of the H x H Gram matrix XXᵀ/H; the scorer decomposes whichever is
// smaller. All workspaces are allocated once, in the constructor: scoring a window allocates
// nothing.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <vector>

#include "synil/core/dataset.h"
#include "synil/core/symmetric_eigenvalues.h"

namespace synil {

constexpr double kPaperEta = 0.05;
// A window whose variance, averaged over its variables (z-scored units), is at or below this is
// degenerate ("no movement", docs/method.md §4): the variables moved ~1e-6 of their dataset std,
// which is rounding noise, not motion, so ζ and ln σ̄ would be noise too.
constexpr double kDegenerateMeanVariance = 1e-12;

// Which reading of the paper's σ̄, "the mean value of the standard deviation of columns of X_t"
// (docs/method.md §4). kPerVariable (the default): each variable's std over the window's H
// steps, averaged over the N variables. kPerStep (the literal reading of the paper's
// variables-as-rows X_t): at each step the std across the N variables, averaged over the H steps.
enum class MeanStdReading { kPerVariable, kPerStep };
// "per_variable" | "per_step"; throws std::invalid_argument naming `where` otherwise.
MeanStdReading parseMeanStdReading(const std::string& text, const std::string& where);
const char* meanStdReadingName(MeanStdReading reading);

struct SynergyParams {
  int horizon = 20;
  int stride = 20;
  double eta = kPaperEta;
  MeanStdReading meanStd = MeanStdReading::kPerVariable;
};

// What is wrong with H, S and eta, as "horizon must be an integer >= 2, got 1" (the first
// problem), or "" if nothing: H >= 2 (one step has no covariance), S >= 1, eta finite and >= 0.
// Every reader of the three (config files, node parameters, artefacts, options) checks with this,
// prefixing the message with where the values came from.
std::string synergyParamsProblem(const SynergyParams& params);

struct WindowScore {
  long windowStart = 0;
  bool valid = false;
  double synergyLevel = 0.0;  // ζ
  double meanStd = 0.0;       // σ̄
  double score = 0.0;         // ξ
};

// Window start indices t = 0, S, 2S, ... while t + H <= T (docs/method.md §3). Empty when T < H.
std::vector<long> windowStarts(long steps, int horizon, int stride);
long windowCount(long steps, int horizon, int stride);

// ζ from eigenvalues sorted in decreasing order (size N, negatives treated as 0); also fills
// r2 (size N) with R2(1..N) when r2 is non-null. Returns 0 when the total is 0.
double synergyLevelFromEigenvalues(const Eigen::Ref<const Eigen::VectorXd>& descending,
                                   Eigen::Ref<Eigen::VectorXd>* r2 = nullptr);

class SynergyScorer {
 public:
  enum class Path { kAuto, kCovariance, kGram };

  SynergyScorer(int dims, int horizon, double eta, Path path = Path::kAuto);

  // Scores one window: `window` is H x N, normalised, not necessarily centred.
  WindowScore scoreWindow(const Eigen::Ref<const RowMatrix>& window);
  // Scores from the window's centred covariance (N x N, population) directly; used by the
  // streaming scorer, which maintains the covariance incrementally.
  WindowScore scoreCovariance(const Eigen::Ref<const Eigen::MatrixXd>& covariance);

  // R2(1..N) of the last scored window (valid until the next call).
  const Eigen::VectorXd& lastR2() const { return r2_; }
  Path path() const { return path_; }
  int dims() const { return dims_; }
  int horizon() const { return horizon_; }
  double eta() const { return eta_; }

 private:
  WindowScore finish(double totalVariance, double meanStd);
  // Eigenvalues of the lower triangle of `product` into eigenDescending_ (zero-padded to N).
  void decompose(const Eigen::Ref<const Eigen::MatrixXd>& product);

  int dims_;
  int horizon_;
  double eta_;
  Path path_;
  RowMatrix centred_;            // H x N
  Eigen::MatrixXd product_;      // N x N covariance or H x H Gram
  Eigen::VectorXd columnMeans_;  // N
  SymmetricEigenvalues eigenvalues_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> fallback_;  // if the fast QL ever fails
  Eigen::VectorXd productEigenvalues_;                       // H or N, of the decomposed product
  Eigen::VectorXd eigenDescending_;                          // N (zeros past rank)
  Eigen::VectorXd r2_;                                       // N
};

// ξ = ln ζ + η ln σ̄ (docs/method.md §4) of a valid window's ζ and σ̄: lets a caller that has ζ and
// σ̄ of a window re-weigh it for another η without decomposing it again (synil_tune).
double synergyScore(double synergyLevel, double meanStd, double eta);

// σ̄ in the literal per-step reading (MeanStdReading::kPerStep) of a normalised H x N window:
// the population std across the N entries of each row, averaged over the H rows. The window is
// not centred first (the paper's X_t, not X_t − X̄_t).
double meanStdPerStep(const Eigen::Ref<const RowMatrix>& window);

// ξ and its parts under both readings of σ̄, for the tables that set what the raw score carries
// beside what the reward model keeps of it. NaN in every field of an invalid window.
struct WindowScoreParts {
  bool valid = false;
  double xi = std::nan(""), lnZeta = std::nan(""), lnMeanStd = std::nan("");
  double lnMeanStdPerStep = std::nan(""), xiPerStep = std::nan("");
};
WindowScoreParts scoreParts(SynergyScorer& scorer, const Eigen::Ref<const RowMatrix>& window);

// Scores every window of one normalised episode (T x N rows) into `out` (appended).
void scoreEpisodeWindows(SynergyScorer& scorer, const Eigen::Ref<const RowMatrix>& normalized,
                         int stride, std::vector<WindowScore>& out);

}  // namespace synil
