#include "synil/core/synergy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace synil {

std::string synergyParamsProblem(const SynergyParams& p) {
  if (p.horizon < 2) return "horizon must be an integer >= 2, got " + std::to_string(p.horizon);
  if (p.stride < 1) return "stride must be an integer >= 1, got " + std::to_string(p.stride);
  if (!std::isfinite(p.eta) || p.eta < 0.0)
    return "eta must be a finite number >= 0, got " + std::to_string(p.eta);
  return "";
}

long windowCount(long steps, int horizon, int stride) {
  if (horizon <= 0 || stride <= 0) throw std::invalid_argument("horizon and stride must be > 0");
  return steps < horizon ? 0 : (steps - horizon) / stride + 1;
}

std::vector<long> windowStarts(long steps, int horizon, int stride) {
  std::vector<long> starts;
  const long count = windowCount(steps, horizon, stride);
  starts.reserve(static_cast<size_t>(count));
  for (long w = 0; w < count; ++w) starts.push_back(w * stride);
  return starts;
}

double synergyLevelFromEigenvalues(const Eigen::Ref<const Eigen::VectorXd>& descending,
                                   Eigen::Ref<Eigen::VectorXd>* r2) {
  const Eigen::Index n = descending.size();
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) total += std::max(descending[i], 0.0);
  if (!(total > 0.0)) {
    if (r2) r2->setZero();
    return 0.0;
  }
  double cumulative = 0.0;
  double sumR2 = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    cumulative += std::max(descending[i], 0.0);
    const double r2n = std::min(cumulative / total, 1.0);
    if (r2) (*r2)[i] = r2n;
    sumR2 += r2n;
  }
  return sumR2 / static_cast<double>(n);
}

SynergyScorer::SynergyScorer(int dims, int horizon, double eta, Path path)
    : dims_(dims),
      horizon_(horizon),
      eta_(eta),
      path_(path),
      eigenvalues_(path == Path::kGram || (path == Path::kAuto && horizon < dims) ? horizon
                                                                                  : dims) {
  if (dims <= 0) throw std::invalid_argument("SynergyScorer: dims must be > 0");
  if (horizon <= 1) throw std::invalid_argument("SynergyScorer: horizon must be > 1");
  if (!std::isfinite(eta)) throw std::invalid_argument("SynergyScorer: eta must be finite");
  if (path_ == Path::kAuto) path_ = horizon < dims ? Path::kGram : Path::kCovariance;
  const int productSize = path_ == Path::kGram ? horizon : dims;
  centred_.resize(horizon, dims);
  product_.resize(productSize, productSize);
  columnMeans_.resize(dims);
  fallback_ = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(productSize);
  eigenDescending_.resize(dims);
  productEigenvalues_.resize(productSize);
  r2_.resize(dims);
}

WindowScore SynergyScorer::scoreWindow(const Eigen::Ref<const RowMatrix>& window) {
  if (window.rows() != horizon_ || window.cols() != dims_)
    throw std::invalid_argument("SynergyScorer: window is " + std::to_string(window.rows()) + "x" +
                                std::to_string(window.cols()) + ", expected " +
                                std::to_string(horizon_) + "x" + std::to_string(dims_));
  const double invH = 1.0 / horizon_;
  columnMeans_.noalias() = window.colwise().sum().transpose() * invH;
  centred_ = window.rowwise() - columnMeans_.transpose();

  // σ̄ needs each variable's own variance whichever product is decomposed.
  double meanStd = 0.0;
  double totalVariance = 0.0;
  for (int j = 0; j < dims_; ++j) {
    const double variance = centred_.col(j).squaredNorm() * invH;
    totalVariance += variance;
    meanStd += std::sqrt(variance);
  }
  meanStd /= dims_;
  if (!(totalVariance / dims_ > kDegenerateMeanVariance)) return finish(totalVariance, meanStd);

  product_.setZero();
  if (path_ == Path::kGram) {
    product_.selfadjointView<Eigen::Lower>().rankUpdate(centred_, invH);  // H x H
  } else {
    product_.selfadjointView<Eigen::Lower>().rankUpdate(centred_.transpose(), invH);  // N x N
  }
  decompose(product_);
  return finish(totalVariance, meanStd);
}

WindowScore SynergyScorer::scoreCovariance(const Eigen::Ref<const Eigen::MatrixXd>& covariance) {
  if (path_ != Path::kCovariance)
    throw std::logic_error("SynergyScorer: scoreCovariance needs the covariance path");
  if (covariance.rows() != dims_ || covariance.cols() != dims_)
    throw std::invalid_argument("SynergyScorer: covariance must be " + std::to_string(dims_) + "x" +
                                std::to_string(dims_));
  double meanStd = 0.0;
  double totalVariance = 0.0;
  for (int j = 0; j < dims_; ++j) {
    const double variance = std::max(covariance(j, j), 0.0);
    totalVariance += variance;
    meanStd += std::sqrt(variance);
  }
  meanStd /= dims_;
  if (!(totalVariance / dims_ > kDegenerateMeanVariance)) return finish(totalVariance, meanStd);
  decompose(covariance);
  return finish(totalVariance, meanStd);
}

void SynergyScorer::decompose(const Eigen::Ref<const Eigen::MatrixXd>& product) {
  const Eigen::Index k = product.rows();  // H (Gram) or N (covariance)
  const Eigen::Index used = std::min<Eigen::Index>(k, dims_);
  // Both products have the same min(H, N) leading eigenvalues; the rest are zero.
  eigenDescending_.setZero();
  if (eigenvalues_.compute(product, productEigenvalues_)) {
    eigenDescending_.head(used) = productEigenvalues_.head(used);
    return;
  }
  fallback_.compute(product, Eigen::EigenvaluesOnly);  // ascending
  for (Eigen::Index i = 0; i < used; ++i) eigenDescending_[i] = fallback_.eigenvalues()[k - 1 - i];
}

WindowScore SynergyScorer::finish(double totalVariance, double meanStd) {
  WindowScore result;
  if (!(totalVariance / dims_ > kDegenerateMeanVariance) || !(meanStd > 0.0)) {
    r2_.setZero();
    return result;  // degenerate: valid = false, values 0 — never NaN
  }
  Eigen::Ref<Eigen::VectorXd> r2(r2_);
  result.synergyLevel = synergyLevelFromEigenvalues(eigenDescending_, &r2);
  result.meanStd = meanStd;
  result.score = synergyScore(result.synergyLevel, meanStd, eta_);
  result.valid = std::isfinite(result.score);
  if (!result.valid) result = WindowScore{};
  return result;
}

MeanStdReading parseMeanStdReading(const std::string& text, const std::string& where) {
  if (text == "per_variable") return MeanStdReading::kPerVariable;
  if (text == "per_step") return MeanStdReading::kPerStep;
  throw std::invalid_argument(where + ": '" + text + "' is not per_variable or per_step");
}

const char* meanStdReadingName(MeanStdReading reading) {
  return reading == MeanStdReading::kPerStep ? "per_step" : "per_variable";
}

double meanStdPerStep(const Eigen::Ref<const RowMatrix>& window) {
  if (window.rows() == 0 || window.cols() == 0) return 0.0;
  double sum = 0.0;
  for (Eigen::Index t = 0; t < window.rows(); ++t) {
    const double mean = window.row(t).mean();
    sum += std::sqrt((window.row(t).array() - mean).square().mean());
  }
  return sum / window.rows();
}

WindowScoreParts scoreParts(SynergyScorer& scorer, const Eigen::Ref<const RowMatrix>& window) {
  WindowScoreParts parts;
  const WindowScore w = scorer.scoreWindow(window);
  if (!w.valid) return parts;
  const double perStep = meanStdPerStep(window);
  parts.valid = true;
  parts.xi = w.score;
  parts.lnZeta = std::log(w.synergyLevel);
  parts.lnMeanStd = std::log(w.meanStd);
  parts.lnMeanStdPerStep = perStep > 0.0 ? std::log(perStep) : std::nan("");
  parts.xiPerStep =
      perStep > 0.0 ? synergyScore(w.synergyLevel, perStep, scorer.eta()) : std::nan("");
  return parts;
}

double synergyScore(double synergyLevel, double meanStd, double eta) {
  return std::log(synergyLevel) + eta * std::log(meanStd);
}

void scoreEpisodeWindows(SynergyScorer& scorer, const Eigen::Ref<const RowMatrix>& normalized,
                         int stride, std::vector<WindowScore>& out) {
  const int horizon = scorer.horizon();
  const long count = windowCount(normalized.rows(), horizon, stride);
  for (long w = 0; w < count; ++w) {
    const long start = w * stride;
    WindowScore score = scorer.scoreWindow(normalized.middleRows(start, horizon));
    score.windowStart = start;
    out.push_back(score);
  }
}

}  // namespace synil
