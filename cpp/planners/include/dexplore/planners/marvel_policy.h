#pragma once
/// @file marvel_policy.h
/// Inference of the MARVEL-style attention policy in Eigen (no deep-learning
/// library): per-node encoder, one masked self-attention layer over the
/// candidate graph, per-node logit. The weights are a .npz written by
/// `dexplore train marvel` (python/dexplore/rl/model.py is the same network in
/// PyTorch; a test checks both agree to 1e-5).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dexplore/planners/viewpoint_graph.h"

namespace dexplore {

class MarvelPolicy {
 public:
  using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Row = Eigen::Matrix<float, 1, Eigen::Dynamic>;

  /// Loads a policy file. @throws std::invalid_argument with a one-line
  /// message naming the file, the problem (missing, corrupt, a missing array,
  /// a wrong shape or feature count) and the fix.
  static MarvelPolicy Load(const std::string& path);

  /// Logits of every node (num_nodes of them; padded nodes are not scored).
  /// `features` is max_nodes x kViewpointFeatures row-major, `mask` max_nodes.
  std::vector<float> Logits(const float* features, const uint8_t* mask, int max_nodes) const;
  /// The highest-logit real node (ties: the lowest index); -1 if none.
  int Choose(const ViewpointGraph& graph) const;
  int hidden() const { return static_cast<int>(enc1_b_.size()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  Matrix enc1_w_, enc2_w_, att_q_, att_k_, att_v_, att_o_, head1_w_, head2_w_;
  Row enc1_b_, enc2_b_, att_o_b_, head1_b_;
  float head2_b_ = 0.0f;
};

}  // namespace dexplore
