#include "dataset_bytes.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace synil {
namespace detail {
namespace {

class Writer {
 public:
  template <typename T>
  void pod(const T& value) {
    out.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void text(const std::string& s) {
    pod<uint64_t>(s.size());
    out.append(s);
  }
  void doubles(const double* data, int64_t count) {
    out.append(reinterpret_cast<const char*>(data), static_cast<size_t>(count) * sizeof(double));
  }
  void matrix(const RowMatrix& m) {
    pod<int64_t>(m.rows());
    pod<int64_t>(m.cols());
    doubles(m.data(), m.size());
  }
  template <typename V>
  void vector(const V& v) {
    pod<int64_t>(v.size());
    doubles(v.data(), v.size());
  }
  std::string out;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  T pod() {
    T value;
    take(&value, sizeof value);
    return value;
  }
  std::string text() {
    const uint64_t size = pod<uint64_t>();
    need(size);
    std::string s = bytes_.substr(at_, size);
    at_ += size;
    return s;
  }
  RowMatrix matrix() {
    const int64_t rows = pod<int64_t>(), cols = pod<int64_t>();
    if (rows < 0 || cols < 0) throw std::runtime_error("dataset bytes: a negative matrix size");
    RowMatrix m(rows, cols);
    take(m.data(), static_cast<size_t>(m.size()) * sizeof(double));
    return m;
  }
  template <typename V>
  V vector() {
    const int64_t size = pod<int64_t>();
    if (size < 0) throw std::runtime_error("dataset bytes: a negative vector size");
    V v(size);
    take(v.data(), static_cast<size_t>(size) * sizeof(double));
    return v;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  void need(uint64_t size) const {
    if (bytes_.size() - at_ < size) throw std::runtime_error("dataset bytes: truncated");
  }
  void take(void* dst, size_t size) {
    need(size);
    if (size > 0) std::memcpy(dst, bytes_.data() + at_, size);
    at_ += size;
  }
  const std::string& bytes_;
  size_t at_ = 0;
};

}  // namespace

std::string datasetToBytes(const Dataset& d) {
  Writer w;
  w.pod<int32_t>(d.stateDim);
  w.pod<int32_t>(d.actionDim);
  w.pod<uint64_t>(d.stateNames.size());
  for (const std::string& s : d.stateNames) w.text(s);
  w.pod<uint64_t>(d.actionNames.size());
  for (const std::string& s : d.actionNames) w.text(s);
  w.pod<uint64_t>(d.episodes.size());
  for (const Episode& e : d.episodes) {
    w.text(e.name);
    w.matrix(e.states);
    w.matrix(e.actions);
    w.pod<int64_t>(e.firstLine);
    w.text(e.info.operatorId);
    w.text(e.info.tier);
    w.text(e.info.task);
    w.pod<uint32_t>(e.info.seed);
    w.pod<uint8_t>(e.info.success ? 1 : 0);
    w.pod<int64_t>(e.info.dropped);
    w.vector(e.finalState);
    w.vector(e.rewards);
    w.vector(e.actionLogProbs);
    w.text(e.modelXml);
  }
  return w.out;
}

Dataset datasetFromBytes(const std::string& bytes) {
  Reader r(bytes);
  Dataset d;
  d.stateDim = r.pod<int32_t>();
  d.actionDim = r.pod<int32_t>();
  const uint64_t stateNames = r.pod<uint64_t>();
  for (uint64_t i = 0; i < stateNames; ++i) d.stateNames.push_back(r.text());
  const uint64_t actionNames = r.pod<uint64_t>();
  for (uint64_t i = 0; i < actionNames; ++i) d.actionNames.push_back(r.text());
  const uint64_t episodes = r.pod<uint64_t>();
  for (uint64_t i = 0; i < episodes; ++i) {
    Episode e;
    e.name = r.text();
    e.states = r.matrix();
    e.actions = r.matrix();
    e.firstLine = static_cast<long>(r.pod<int64_t>());
    e.info.operatorId = r.text();
    e.info.tier = r.text();
    e.info.task = r.text();
    e.info.seed = r.pod<uint32_t>();
    e.info.success = r.pod<uint8_t>() != 0;
    e.info.dropped = static_cast<long>(r.pod<int64_t>());
    e.finalState = r.vector<Eigen::RowVectorXd>();
    e.rewards = r.vector<Eigen::VectorXd>();
    e.actionLogProbs = r.vector<Eigen::VectorXd>();
    e.modelXml = r.text();
    d.episodes.push_back(std::move(e));
  }
  if (!r.done()) throw std::runtime_error("dataset bytes: trailing bytes");
  return d;
}

}  // namespace detail
}  // namespace synil
