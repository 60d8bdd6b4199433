#pragma once
// Label matching between two frames' mark lists (SPEC §5, thesis
// Algorithm 4.2, MatchLabels).
//
// Nearest-distance matching alone fails in the centre of the frame, where the
// far marks are packed closer than they move between frames (thesis 4.2.2:
// a mark k at p_k moves to p'_k with |p'_k - p_x| < |p'_k - p_k| for another
// mark x). It works on the sparse periphery, so:
//
//  1. Registration (Algorithm 4.2 as the thesis wrote it): match the n_C marks
//     furthest from the centroid by nearest distance, fit a projective
//     transform to them (cv::findHomography), register the whole list, and
//     repeat with a growing n_C until the nearest-distance matching is
//     one-to-one or stops improving. Seven starts, because each fails on some
//     neighbour pair of SPEC §5 (docs/MARKS.md): Algorithm 4.2 with a
//     least-squares and with an LMEDS fit; no registration; the dominant
//     shift (voted by all pairs); Algorithm 4.2 after that shift (both fits);
//     and Algorithm 4.2 run the other way round (template onto other,
//     inverted), for marks entering at the periphery.
//  2. Gated growth (ours): accept only *mutual* nearest matches closer than a
//     gate (a fraction of the template's local mark spacing, so that no other
//     mark can be closer), refit a homography on everything accepted, correct
//     each mark by the residuals of its nearest accepted neighbours (the
//     deformation between frames is smooth but not projective), and repeat
//     until the accepted set stops changing. The start that accepts most
//     marks wins (ties: the smaller residual).
//  3. Leftovers (ours): marks unmatched on both sides are matched through a
//     cubic polynomial warp fitted to all accepted matches, mutually nearest
//     among the free template marks and inside the same gates. An EZ or LZ
//     step is a radial zoom that no homography follows at the periphery,
//     where an isolated near mark has no close neighbour to be corrected by.
//
// A mark with no acceptable partner (it entered or left at the circle border,
// is hidden by the chair, or is ambiguous) is reported as unmatched (-1),
// never given a doubtful label.
//
// A `prediction` of where the other frame's marks were in the template (for
// instance from a model, to bridge two frames that differ a lot) replaces
// step 1, and step 2 corrects the prediction itself rather than a homography
// fitted to it (an accurate model is refined, never replaced by a projective
// fit that cannot follow the step).

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace dome {

struct LabelMatchOptions {
  double initial_unmatched_fraction = 0.7;  // Algorithm 4.2 line 3: n_U = ceil(0.7 n)
  int max_iterations = 30;                  // of the registration loop (step 1)
  double registration_fraction = 0.5;       // Algorithm 4.2 line 6: n_C = ceil(0.5 (n - n_U)) furthest marks
  int min_registration_marks = 4;           // and n_C at least this many (a homography needs 4)
  // Step 1's dominant-shift start: a proposed shift's vote counts the marks
  // it puts within this of a template mark, px.
  double shift_radius_px = 1.5;
  double ransac_px = 3.0;  // cv::findHomography RANSAC threshold in step 2
  // A registered mark is accepted only within this fraction of the distance
  // from its template mark to that mark's nearest neighbour in the template.
  double gate_fraction = 0.4;
  double gate_max_px = 60.0;  // and never further than this
  int max_rounds = 12;        // of step 2 (it stops earlier once stable)
  int local_neighbours = 5;   // accepted neighbours whose residuals correct a mark
  // Step 3: match marks left over on both sides through a cubic polynomial
  // warp fitted to the accepted matches.
  bool match_leftovers = true;
  // Accepted matches step 3 needs to fit its warp: 3 equations for each of
  // the cubic's 10 coefficients, or the fit extrapolates noise (at least 10).
  int leftover_min_matches = 30;
  int leftover_rounds = 3;  // of step 3 (it stops earlier when nothing is added)

  void validate() const;  // throws InputError
};

struct LabelMatch {
  // For every mark j of the other frame: the index of its mark in the
  // template list, or -1 when it has no acceptable partner (unmatched).
  std::vector<int> template_of;
  int matched = 0;
  int unmatched = 0;                                     // marks of the other frame left without a label
  int iterations = 0;                                    // of the Algorithm 4.2 loop
  int rounds = 0;                                        // of the gated growth
  cv::Matx33d template_from_other = cv::Matx33d::eye();  // the final global registration
  double rms_px = 0.0;  // residual of the accepted matches after registration and correction
};

// Matches `other` against `templ` (both frame pixels).
LabelMatch match_labels(const std::vector<Eigen::Vector2d>& templ, const std::vector<Eigen::Vector2d>& other,
                        const LabelMatchOptions& options = {});

// The same with step 1 replaced by `prediction` (one template-frame position
// per mark of `other`).
LabelMatch match_labels_predicted(const std::vector<Eigen::Vector2d>& templ,
                                  const std::vector<Eigen::Vector2d>& other,
                                  const std::vector<Eigen::Vector2d>& prediction,
                                  const LabelMatchOptions& options = {});

// Plain nearest-distance matching (the thesis's M_T, "DistMatch"): for every
// mark of `other` the index of the nearest template mark (PointIndex2d, a k-d tree).
std::vector<int> nearest_template(const std::vector<Eigen::Vector2d>& templ,
                                  const std::vector<Eigen::Vector2d>& other);

}  // namespace dome
