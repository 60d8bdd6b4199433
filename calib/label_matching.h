#pragma once
// Label matching between two frames' mark lists (SPEC §5, thesis
// Algorithm 4.2, MatchLabels).
//
// Nearest-distance matching alone fails in the centre of the frame, where the
// far marks are packed closer than they move between frames (thesis 4.2.2:
// a mark k at p_k moves to p'_k with |p'_k - p_x| < |p'_k - p_k| for another
// mark x). It works on the sparse periphery, so: match an increasing set of
// peripheral marks by nearest distance, fit a projective transform
// (cv::findHomography, RANSAC) from them, register the whole list, and repeat
// until the nearest-distance matching is one-to-one or stops improving.
//
// This implementation then accepts only *mutual* nearest matches closer than
// a gate (a fraction of the local mark spacing) and refits the homography on
// all accepted matches a few times; a mark with no acceptable partner is
// reported as unmatched (-1) rather than given a doubtful label.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace dome {

struct LabelMatchOptions {
  double initial_unmatched_fraction = 0.7;  // Algorithm 4.2 line 3: n_U = ceil(0.7 n)
  int max_iterations = 30;                  // of the registration loop
  double ransac_px = 3.0;                   // cv::findHomography RANSAC reprojection threshold
  // A registered mark is accepted only within this fraction of the distance
  // from its template mark to that mark's nearest neighbour in the template.
  double gate_fraction = 0.45;
  double gate_max_px = 25.0;                // and never further than this
  int refine_rounds = 3;                    // homography refits on all accepted matches
  int local_rounds = 3;                     // then corrections by the residuals of nearby matches
  int local_neighbours = 4;                 // how many nearby matches

  void validate() const;  // throws InputError
};

struct LabelMatch {
  // For every mark j of the other frame: the index of its mark in the
  // template list, or -1 when it has no acceptable partner (unmatched).
  std::vector<int> template_of;
  int matched = 0;
  int unmatched = 0;           // marks of the other frame left without a label
  int iterations = 0;          // of the Algorithm 4.2 loop
  cv::Matx33d template_from_other = cv::Matx33d::eye();  // the final registration
  double rms_px = 0.0;         // residual of the accepted matches after registration
};

// Matches `other` against `templ` (both frame pixels). Fewer than 4 marks in
// either list: nothing can be registered and only an exact nearest-distance
// fallback within the gate is used.
LabelMatch match_labels(const std::vector<Eigen::Vector2d>& templ, const std::vector<Eigen::Vector2d>& other,
                        const LabelMatchOptions& options = {});

// Plain nearest-distance matching (the thesis's M_T, "DistMatch"): for every
// mark of `other` the index of the nearest template mark (nanoflann k-d tree).
std::vector<int> nearest_template(const std::vector<Eigen::Vector2d>& templ,
                                  const std::vector<Eigen::Vector2d>& other);

}  // namespace dome
