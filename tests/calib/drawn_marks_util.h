#pragma once
// The corridor's marks drawn with F (SPEC §3) for given settings, with their
// ids: frames whose true labels are known, for the tests of label matching
// and label propagation.

#include <Eigen/Core>
#include <vector>

#include "calib/corridor.h"
#include "projection/sweet_spot.h"

namespace dome::test {

struct Marks {
  std::vector<Eigen::Vector2d> px;  // frame pixels
  std::vector<int> id;              // the corridor's mark id of each
};

// Every mark ahead of the camera whose centre F draws inside the frame and
// the circle, above the wheelchair's rows (as extraction would keep them).
Marks drawn(const SweetSpotSettings& s, const CorridorOptions& corridor = {});

}  // namespace dome::test
