#pragma once
// A projector lens: which ray (in the lens frame, SPEC §2) leaves the lens
// for each frame pixel. The stitcher's ideal lens is one; a calibrated lens
// (calib/) is another.
//
// To add a lens model: derive from LensModel, implement ray_from_pixel (return
// nothing where the model has no answer, e.g. outside a calibrated area), and
// give it a JSON reader beside its own code.

#include <Eigen/Core>
#include <optional>

#include "projection/frame_geometry.h"
#include "projection/ideal_lens.h"

namespace dome {

class LensModel {
 public:
  virtual ~LensModel() = default;
  virtual const FrameGeometry& frame() const = 0;
  // Unit ray in the lens frame, or nothing outside the model's valid area.
  virtual std::optional<Eigen::Vector3d> ray_from_pixel(const Eigen::Vector2d& pixel) const = 0;
};

// A lens model described by a parameter struct (the parametric and the
// synthetic true lens of calib/): holds the frame and the parameters.
template <class Params>
class ParameterisedLens : public LensModel {
 public:
  ParameterisedLens(const FrameGeometry& frame, const Params& params) : frame_(frame), params_(params) {}
  const FrameGeometry& frame() const override { return frame_; }
  const Params& params() const { return params_; }

 protected:
  FrameGeometry frame_;
  Params params_;
};

// The equidistant lens the stitcher assumes; valid inside the image circle.
class IdealLensModel final : public LensModel {
 public:
  explicit IdealLensModel(const FrameGeometry& frame) : frame_(frame) {}
  const FrameGeometry& frame() const override { return frame_; }
  std::optional<Eigen::Vector3d> ray_from_pixel(const Eigen::Vector2d& pixel) const override {
    const Eigen::Vector2d uv = frame_.normalised_from_pixel(pixel);
    if (uv.squaredNorm() > 1.0) return std::nullopt;
    return ray_from_normalised(uv);
  }

 private:
  FrameGeometry frame_;
};

}  // namespace dome
