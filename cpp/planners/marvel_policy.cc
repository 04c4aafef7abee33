#include "dexplore/planners/marvel_policy.h"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "dexplore/planners/npz.h"

namespace dexplore {

namespace {
constexpr int kFormat = 1;  // bump with the network's layout (python/dexplore/rl/model.py FORMAT)

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("policy file '" + path + "': " + what +
                              "; retrain with `dexplore train marvel` or pass the shipped policy (marvel.weights = \"\")");
}

const NpyArray& Get(const std::map<std::string, NpyArray>& arrays, const std::string& path, const std::string& name) {
  const auto it = arrays.find(name);
  if (it == arrays.end()) Fail(path, "has no array '" + name + "'");
  return it->second;
}

MarvelPolicy::Matrix ToMatrix(const std::map<std::string, NpyArray>& arrays, const std::string& path,
                              const std::string& name, int rows, int cols) {
  const NpyArray& a = Get(arrays, path, name);
  const bool column = cols == 1 && a.shape.size() == 1 && a.shape[0] == rows;
  if (!column && (a.shape.size() != 2 || a.shape[0] != rows || a.shape[1] != cols))
    Fail(path, "array '" + name + "' has the wrong shape (expected " + std::to_string(rows) + " x " +
                   std::to_string(cols) + ")");
  MarvelPolicy::Matrix m(rows, cols);
  for (int i = 0; i < rows * cols; ++i) m.data()[i] = a.data[static_cast<size_t>(i)];
  return m;
}

MarvelPolicy::Row ToRow(const std::map<std::string, NpyArray>& arrays, const std::string& path,
                        const std::string& name, int cols) {
  const NpyArray& a = Get(arrays, path, name);
  if (a.size() != cols) Fail(path, "array '" + name + "' has " + std::to_string(a.size()) + " values, expected " +
                                       std::to_string(cols));
  MarvelPolicy::Row r(cols);
  for (int i = 0; i < cols; ++i) r[i] = a.data[static_cast<size_t>(i)];
  return r;
}

int Scalar(const std::map<std::string, NpyArray>& arrays, const std::string& path, const std::string& name) {
  const NpyArray& a = Get(arrays, path, name);
  if (a.size() != 1) Fail(path, "array '" + name + "' must hold one value");
  return static_cast<int>(std::lround(a.data[0]));
}

void ReluInPlace(MarvelPolicy::Matrix* m) { *m = m->cwiseMax(0.0f); }
}  // namespace

MarvelPolicy MarvelPolicy::Load(const std::string& path) {
  const std::map<std::string, NpyArray> arrays = ReadNpz(path);
  const int format = Scalar(arrays, path, "format");
  if (format != kFormat)
    Fail(path, "has layout version " + std::to_string(format) + ", this build reads version " + std::to_string(kFormat));
  const int features = Scalar(arrays, path, "features");
  if (features != kViewpointFeatures)
    Fail(path, "was trained on " + std::to_string(features) + " node features, this build computes " +
                   std::to_string(kViewpointFeatures));
  const NpyArray& b1 = Get(arrays, path, "enc1_b");
  const int d = static_cast<int>(b1.size());
  if (d < 1 || d > 4096) Fail(path, "array 'enc1_b' has an implausible hidden size " + std::to_string(d));
  MarvelPolicy p;
  p.path_ = path;
  p.enc1_w_ = ToMatrix(arrays, path, "enc1_w", features, d);
  p.enc1_b_ = ToRow(arrays, path, "enc1_b", d);
  p.enc2_w_ = ToMatrix(arrays, path, "enc2_w", d, d);
  p.enc2_b_ = ToRow(arrays, path, "enc2_b", d);
  p.att_q_ = ToMatrix(arrays, path, "att_q", d, d);
  p.att_k_ = ToMatrix(arrays, path, "att_k", d, d);
  p.att_v_ = ToMatrix(arrays, path, "att_v", d, d);
  p.att_o_ = ToMatrix(arrays, path, "att_o", d, d);
  p.att_o_b_ = ToRow(arrays, path, "att_o_b", d);
  p.head1_w_ = ToMatrix(arrays, path, "head1_w", d, d);
  p.head1_b_ = ToRow(arrays, path, "head1_b", d);
  p.head2_w_ = ToMatrix(arrays, path, "head2_w", d, 1);
  p.head2_b_ = ToRow(arrays, path, "head2_b", 1)[0];
  for (const auto& [name, a] : arrays)
    for (float v : a.data)
      if (!std::isfinite(v)) Fail(path, "array '" + name + "' holds a non-finite value");
  return p;
}

std::vector<float> MarvelPolicy::Logits(const float* features, const uint8_t* mask, int max_nodes) const {
  std::vector<int> rows;
  for (int k = 0; k < max_nodes; ++k)
    if (mask[k]) rows.push_back(k);
  const int n = static_cast<int>(rows.size());
  std::vector<float> logits(static_cast<size_t>(max_nodes), -std::numeric_limits<float>::infinity());
  if (n == 0) return logits;
  Matrix x(n, kViewpointFeatures);
  for (int i = 0; i < n; ++i)
    for (int f = 0; f < kViewpointFeatures; ++f) x(i, f) = features[rows[static_cast<size_t>(i)] * kViewpointFeatures + f];
  Matrix h = (x * enc1_w_).rowwise() + enc1_b_;
  ReluInPlace(&h);
  h = (h * enc2_w_).rowwise() + enc2_b_;
  ReluInPlace(&h);
  // One masked self-attention layer: padded nodes are absent, so they are
  // neither keys nor queries (the PyTorch model masks them the same way).
  const Matrix q = h * att_q_, k = h * att_k_, v = h * att_v_;
  Matrix scores = (q * k.transpose()) / std::sqrt(static_cast<float>(hidden()));
  for (int i = 0; i < n; ++i) {
    const float top = scores.row(i).maxCoeff();
    scores.row(i) = (scores.row(i).array() - top).exp().matrix();
    scores.row(i) /= scores.row(i).sum();
  }
  const Matrix h2 = (h + (scores * v) * att_o_).rowwise() + att_o_b_;
  Matrix z = (h2 * head1_w_).rowwise() + head1_b_;
  ReluInPlace(&z);
  const Matrix out = z * head2_w_;
  for (int i = 0; i < n; ++i) logits[static_cast<size_t>(rows[static_cast<size_t>(i)])] = out(i, 0) + head2_b_;
  return logits;
}

int MarvelPolicy::Choose(const ViewpointGraph& graph) const {
  const std::vector<float> logits = Logits(graph.features.data(), graph.mask.data(), graph.max_nodes);
  int best = -1;
  for (int k = 0; k < graph.max_nodes; ++k)
    if (graph.mask[static_cast<size_t>(k)] && (best < 0 || logits[static_cast<size_t>(k)] > logits[static_cast<size_t>(best)]))
      best = k;
  return best;
}

}  // namespace dexplore
