#pragma once
// Where the subject's eye and the projector lens are (SPEC §6 "Positions
// from the mount"), from what a clinician reads off the VisionStation mount
// (thesis appendix A.4: bar height, rail reading, eye level, eye-to-pole
// distance) or from a survey setup's refined lens pose. The mount constants
// live in the dome profile (projection/dome_profile.h); this file only adds
// the projector's pitch and the checks a subject's numbers must pass.

#include <Eigen/Core>

#include "projection/dome_profile.h"
#include "projection/lens_pose.h"
#include "projection/sweet_spot.h"

namespace dome {

// The lens pose from the mount's bar and rail readings (metres) and the
// protractor's pitch (degrees, positive raises the optical axis).
LensPose lens_pose_from_mount(const DomeProfile& profile, double bar_m, double rail_m, double pitch_deg);

// The subject's eye from the eye level above the floor and the distance
// behind the lens (metres). Throws InputError (field "eye_level_m" or
// "eye_distance_m") when the eye falls outside the dome (|E| >= bound x
// radius) or is not behind the lens (distance <= 0).
Eigen::Vector3d subject_eye(const DomeProfile& profile, double eye_level_m, const LensPose& lens,
                            double eye_distance_m, double bound = 0.95);

// Geometric settings: the true eye and lens in dome radii (SPEC §6).
inline SweetSpotSettings geometric_settings(const DomeProfile& profile, const Eigen::Vector3d& eye_m,
                                            const LensPose& lens) {
  return profile.settings_from_positions(eye_m, lens.position_m);
}

}  // namespace dome
