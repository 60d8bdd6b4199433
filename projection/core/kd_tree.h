#pragma once
// Nearest neighbours among 2-D points: a nanoflann k-d tree over a vector of
// Eigen::Vector2d that the caller keeps alive. Used by the local weighted
// mean (N nearest control points), the survey's outlier test (a reading's
// neighbours) and label matching (nearest marks).

#include <Eigen/Core>
#include <nanoflann.hpp>
#include <utility>
#include <vector>

namespace dome {

class PointIndex2d {
 public:
  // `points` must outlive the index and not change. `leaf_size`: nanoflann's
  // leaf_max_size (10 balances build and query for a few thousand points).
  explicit PointIndex2d(const std::vector<Eigen::Vector2d>& points, int leaf_size = 10)
      : cloud_{&points}, tree_(2, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size)) {
    tree_.buildIndex();
  }
  PointIndex2d(const PointIndex2d&) = delete;
  PointIndex2d& operator=(const PointIndex2d&) = delete;

  size_t size() const { return cloud_.points->size(); }

  // The k nearest points to q, nearest first; returns how many were found
  // (fewer than k only when there are fewer points).
  size_t nearest(const Eigen::Vector2d& q, size_t k, size_t* indices, double* squared_distances) const {
    return tree_.knnSearch(q.data(), k, indices, squared_distances);
  }

  // Every point within sqrt(squared_radius) of q as (index, squared
  // distance), in the tree's order (unsorted: callers that sum over them
  // get the same order every time). `out` is cleared and reused.
  void within(const Eigen::Vector2d& q, double squared_radius,
              std::vector<std::pair<size_t, double>>* out) const {
    out->clear();
    tree_.radiusSearch(q.data(), squared_radius, *out, nanoflann::SearchParams(32, 0.0f, false));
  }

 private:
  struct Cloud {
    const std::vector<Eigen::Vector2d>* points;
    size_t kdtree_get_point_count() const { return points->size(); }
    double kdtree_get_pt(size_t i, size_t dim) const { return (*points)[i][static_cast<Eigen::Index>(dim)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Tree =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 2, size_t>;

  Cloud cloud_;
  Tree tree_;
};

}  // namespace dome
