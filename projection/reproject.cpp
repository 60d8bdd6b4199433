#include "projection/reproject.h"

#include <opencv2/imgproc.hpp>

#include "projection/core/error.h"

namespace dome {

Reprojector::Reprojector(const FrameGeometry& frame, const SweetSpotSettings& settings, StitchOptions options)
    : frame_(frame), options_(options) {
  const SweetSpotMap map(frame, settings);  // validates both
  map_.create(frame.height, frame.width, CV_32FC2);
  auto rows = [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y) {
      auto* row = map_.ptr<cv::Vec2f>(y);
      for (int x = 0; x < frame.width; ++x) {
        const MappedPixel m = map.reference_from_frame({x + 0.5, y + 0.5});
        const bool in = m.visible && frame.in_frame(m.pixel);
        row[x] = in ? cv::Vec2f(static_cast<float>(m.pixel.x() - 0.5), static_cast<float>(m.pixel.y() - 0.5))
                    : cv::Vec2f(WarpTable::kBackground, WarpTable::kBackground);
      }
    }
  };
  if (options_.threads == 1) {
    rows(cv::Range(0, frame.height));
  } else {
    cv::parallel_for_(cv::Range(0, frame.height), rows);
  }
  cv::convertMaps(map_, cv::noArray(), fixed_xy_, fixed_frac_, CV_16SC2,
                  options_.interpolation == Interpolation::kNearest);
}

void Reprojector::reproject(const cv::Mat& reference, cv::Mat& out) const {
  if (reference.cols != frame_.width || reference.rows != frame_.height) {
    throw InputError("", 0, "reference",
                     "the reference frame is " + std::to_string(reference.cols) + " x " +
                         std::to_string(reference.rows) + " but the frame is " +
                         std::to_string(frame_.width) + " x " + std::to_string(frame_.height));
  }
  if ((reference.depth() != CV_8U && reference.depth() != CV_16U) || reference.channels() == 2 ||
      reference.channels() > 4) {
    throw InputError("", 0, "reference", "must be an 8- or 16-bit grey, RGB or RGBA image");
  }
  cv::Scalar bg = background_scalar(options_.background_rgba, reference.type());
  if (reference.channels() == 1) bg = cv::Scalar::all(0.299 * bg[2] + 0.587 * bg[1] + 0.114 * bg[0]);
  const bool nearest = options_.interpolation == Interpolation::kNearest;
  cv::remap(reference, out, fixed_xy_, nearest ? cv::Mat() : fixed_frac_,
            nearest ? cv::INTER_NEAREST : cv::INTER_LINEAR, cv::BORDER_CONSTANT, bg);
}

}  // namespace dome
