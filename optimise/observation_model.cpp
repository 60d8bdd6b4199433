#include "optimise/observation_model.h"

#include "projection/core/error.h"

namespace dome {

ObservationModel::ObservationModel(const DomeProfile& profile, const LensModel& lens, const LensPose& pose,
                                   const Eigen::Vector3d& eye_m)
    : profile_(profile), lens_(&lens), pose_(pose), eye_m_(eye_m), dome_from_lens_(pose.dome_from_lens()) {
  if (!(eye_m.norm() < profile.radius_m)) {
    throw InputError("", 0, "eye",
                     "the eye must be inside the dome's sphere (|E| = " + std::to_string(eye_m.norm()) +
                         " m >= radius " + std::to_string(profile.radius_m) + " m)");
  }
  if (!(pose.position_m.norm() < profile.radius_m)) {
    throw InputError(
        "", 0, "lens",
        "the lens must be inside the dome's sphere (|L| = " + std::to_string(pose.position_m.norm()) + " m)");
  }
}

}  // namespace dome
