#pragma once
/// @file rrt_tree.h
/// The RRT frontier detector of Umari & Mukhopadhyay (IROS 2017): a tree grows
/// through known-free space of a belief map; an extension whose new edge runs
/// into unknown space yields a frontier point instead of a vertex.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// What a straight segment meets on a belief map.
enum class SegmentResult : uint8_t {
  kFree,     ///< only known-free cells
  kBlocked,  ///< an occupied cell (or the map border) before any unknown cell
  kUnknown,  ///< an unknown cell before any occupied one
};

/// Walks every cell the segment a -> b (metres) crosses, in order
/// (GridTraversal::Segment; a segment through a cell corner also touches both
/// side cells, and either one occupied blocks it, even if the other is
/// unknown, so it never slips between two occupied cells). The reference
/// implementation samples every 0.2 x resolution, which at 0.5 m cells can
/// skip a corner into an obstacle's unobservable inside. The start cell is
/// not checked; an end outside the grid is kBlocked. On kUnknown,
/// `first_unknown` (if given) receives the point where the segment enters
/// the first unknown cell (nudged just inside it).
SegmentResult CheckSegment(const OccupancyGrid& belief, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           Eigen::Vector2d* first_unknown = nullptr);

/// Outcome of one tree extension.
enum class ExtendResult : uint8_t {
  kNone,      ///< the new edge hit an obstacle or the map border: nothing added
  kAdded,     ///< the new edge is known-free: a vertex was added
  kFrontier,  ///< the new edge reached unknown space: a frontier point was found
};

/// A rapidly-exploring random tree over one grid geometry. Nearest-vertex
/// queries use a bucket grid (no allocation per query once buckets are warm).
class RrtTree {
 public:
  /// @param bucket_m side of the nearest-neighbour buckets, metres (> 0).
  /// @throws std::invalid_argument if bucket_m <= 0.
  explicit RrtTree(const GridGeometry& geometry, double bucket_m = 2.0);

  /// Drops every vertex and restarts the tree at `root` (metres).
  void Reset(const Eigen::Vector2d& root);
  bool empty() const { return vertices_.empty(); }
  size_t size() const { return vertices_.size(); }
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }
  const GridGeometry& geometry() const { return geometry_; }

  /// Index of the vertex nearest to `p` (Euclidean), -1 if the tree is empty.
  /// Ties go to the lower index.
  int Nearest(const Eigen::Vector2d& p) const;

  /// One RRT iteration: samples a point uniformly over the map extent with
  /// `rng` and calls ExtendToward(). Precondition: !empty().
  ExtendResult Extend(const OccupancyGrid& belief, double eta_m, Rng& rng, Eigen::Vector2d* frontier_point);

  /// Steers from the nearest vertex towards `sample` by at most `eta_m`
  /// metres and checks the new edge with CheckSegment(): free -> the end
  /// becomes a vertex; unknown -> `frontier_point` receives the first unknown
  /// point on the edge; blocked -> nothing. Precondition: !empty(), and the
  /// belief has this tree's geometry.
  ExtendResult ExtendToward(const OccupancyGrid& belief, const Eigen::Vector2d& sample, double eta_m,
                            Eigen::Vector2d* frontier_point);

 private:
  int BucketOf(const Eigen::Vector2d& p) const;
  void Add(const Eigen::Vector2d& p);

  GridGeometry geometry_;
  double bucket_m_;
  int buckets_x_ = 1, buckets_y_ = 1;
  std::vector<Eigen::Vector2d> vertices_;
  std::vector<std::vector<int32_t>> buckets_;  ///< vertex indices per bucket
  std::vector<int32_t> used_buckets_;          ///< non-empty buckets, cleared on Reset
};

}  // namespace dexplore
