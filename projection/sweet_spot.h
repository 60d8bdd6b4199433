#pragma once
// The SPIClops sweet-spot model (SPEC §3, thesis section 4.2.1): where the
// stitcher draws a scene feature when the eye E = (0, EY, EZ) and the lens
// L = (0, LY, LZ) are moved off the dome's centre. Lengths are in dome radii,
// so the screen is the unit sphere.
//
// Forward, frame_from_reference: a feature seen at reference pixel p0 (all
// settings zero) lies along the ideal ray d0 of p0 as seen from E; it sits on
// the sphere at P = E + t d0, and the lens at L must light P, so it is drawn
// at the ideal pixel of P - L. Inverse, reference_from_frame: the ray of an
// output pixel leaves L, meets the sphere at P, and the stitcher samples the
// scene in the direction P - E. Both are the vector form of thesis
// eqs. 4.6-4.8 (tests compare them with the closed form).

#include <Eigen/Core>
#include <string>

#include "projection/frame_geometry.h"
#include "projection/ideal_lens.h"
#include "projection/sphere.h"

namespace dome {

struct SweetSpotSettings {
  double ey = 0.0;  // eye height above the sphere centre, dome radii
  double ez = 0.0;  // eye position along z (towards the viewer), dome radii
  double ly = 0.0;  // lens height above the sphere centre, dome radii
  double lz = 0.0;  // lens position along z, dome radii

  Eigen::Vector3d eye() const { return {0.0, ey, ez}; }
  Eigen::Vector3d lens() const { return {0.0, ly, lz}; }

  // Throws InputError unless all four are finite, |E| < 1 and |L| < 1 (both
  // inside the sphere). `file` and `field` name the source for the message.
  void validate(const std::string& file = "", const std::string& field = "settings") const;
  // "EY,EZ,LY,LZ" -> settings (validated).
  static SweetSpotSettings parse(const std::string& text, const std::string& field = "settings");
  std::string to_string() const;  // "EY,EZ,LY,LZ", shortest round-trip digits
};

struct MappedPixel {
  Eigen::Vector2d pixel;
  // Forward: the feature is drawn (its reference pixel is in the image circle,
  // the lens ray is within 90 degrees of the axis, and the pixel is in the
  // frame and the circle). Inverse: the output pixel is drawable and the
  // reference pixel lies in the image circle.
  bool visible = false;
};

class SweetSpotMap {
 public:
  // Validates the settings and the frame (throws InputError).
  SweetSpotMap(const FrameGeometry& frame, const SweetSpotSettings& settings);

  const FrameGeometry& frame() const { return frame_; }
  const SweetSpotSettings& settings() const { return settings_; }

  // p = F(p0; s).
  MappedPixel frame_from_reference(const Eigen::Vector2d& reference_pixel) const {
    const Eigen::Vector2d uv0 = frame_.normalised_from_pixel(reference_pixel);
    const Eigen::Vector3d d0 = ray_from_normalised(uv0);
    const Eigen::Vector3d on_sphere = eye_ + ray_sphere_exit_inside(eye_, d0, 1.0) * d0;
    const Eigen::Vector2d uv = normalised_from_ray(on_sphere - lens_);
    const Eigen::Vector2d p = frame_.pixel_from_normalised(uv);
    return {p, uv0.squaredNorm() <= 1.0 && uv.squaredNorm() <= 1.0 && frame_.in_frame(p)};
  }

  // p0 = F^-1(p; s).
  MappedPixel reference_from_frame(const Eigen::Vector2d& frame_pixel) const {
    const Eigen::Vector2d uv = frame_.normalised_from_pixel(frame_pixel);
    const Eigen::Vector3d view = view_from_normalised(uv);
    const Eigen::Vector2d uv0 = normalised_from_ray(view);
    return {frame_.pixel_from_normalised(uv0),
            uv.squaredNorm() <= 1.0 && frame_.in_frame(frame_pixel) && uv0.squaredNorm() <= 1.0};
  }

  // The direction from the eye (dome frame, not normalised) that the
  // stitcher shows at a frame pixel: what a cube-face lookup needs.
  Eigen::Vector3d view_from_frame(const Eigen::Vector2d& frame_pixel) const {
    return view_from_normalised(frame_.normalised_from_pixel(frame_pixel));
  }

 private:
  Eigen::Vector3d view_from_normalised(const Eigen::Vector2d& uv) const {
    const Eigen::Vector3d d = ray_from_normalised(uv);
    return lens_ + ray_sphere_exit_inside(lens_, d, 1.0) * d - eye_;
  }

  FrameGeometry frame_;
  SweetSpotSettings settings_;
  Eigen::Vector3d eye_;
  Eigen::Vector3d lens_;
};

}  // namespace dome
