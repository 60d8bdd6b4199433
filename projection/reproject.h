#pragma once
// Reprojection of a reference frame (built with all settings zero) to other
// settings, as the thesis did to study SPIClops without re-rendering
// (section 4.2): output pixel p shows the reference frame at
// p0 = F^-1(p; s) (SPEC §3, SweetSpotMap::reference_from_frame). Pixels whose
// p0 is not visible (outside the frame or either image circle) get the
// background. The map is built once; each frame is one fixed-point
// cv::remap, as in the stitcher.

#include <opencv2/core.hpp>

#include "projection/stitcher.h"
#include "projection/sweet_spot.h"

namespace dome {

class Reprojector {
 public:
  // Uses options.interpolation, background_rgba and threads. Throws
  // InputError for invalid settings or frame.
  Reprojector(const FrameGeometry& frame, const SweetSpotSettings& settings, StitchOptions options = {});

  const FrameGeometry& frame() const { return frame_; }
  // Reference-frame sample position per output pixel in cv::remap's
  // convention (pixel centre = integer), CV_32FC2; background far outside.
  const cv::Mat& map() const { return map_; }

  // `reference` must be frame-sized, 8- or 16-bit, 1, 3 or 4 channels
  // (throws InputError otherwise); `out` gets the same type.
  void reproject(const cv::Mat& reference, cv::Mat& out) const;

 private:
  FrameGeometry frame_;
  StitchOptions options_;
  cv::Mat map_, fixed_xy_, fixed_frac_;
};

}  // namespace dome
