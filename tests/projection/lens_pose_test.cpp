// The two forms of a lens pose's rotation (projection/lens_pose.h).
#include "projection/lens_pose.h"

#include <gtest/gtest.h>

#include <random>

namespace dome {
namespace {

TEST(LensPose, RotationTemplateIsTheMatrix) {
  // rotate_dome_from_lens (what Ceres differentiates) against
  // dome_from_lens() (Eigen's AngleAxis product) over poses well beyond the
  // surveyed ones.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), c(-1.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    LensPose pose;
    pose.pitch_rad = angle(rng);
    pose.roll_rad = angle(rng);
    pose.yaw_rad = angle(rng);
    const Eigen::Vector3d v = Eigen::Vector3d(c(rng), c(rng), c(rng)).normalized();  // a ray
    const Eigen::Vector3d d = rotate_dome_from_lens(pose.pitch_rad, pose.roll_rad, pose.yaw_rad, v);
    worst = std::max(worst, (d - pose.dome_from_lens() * v).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-15) << worst;
  // One angle at a time, so that a swapped pair of angles cannot agree by symmetry.
  const Eigen::Vector3d v(0.3, -0.5, 0.8);
  for (int k = 0; k < 3; ++k) {
    LensPose pose;
    double* a[3] = {&pose.pitch_rad, &pose.roll_rad, &pose.yaw_rad};
    *a[k] = 0.4;
    EXPECT_LT(
        (rotate_dome_from_lens(pose.pitch_rad, pose.roll_rad, pose.yaw_rad, v) - pose.dome_from_lens() * v)
            .norm(),
        1e-15)
        << k;
  }
}

}  // namespace
}  // namespace dome
