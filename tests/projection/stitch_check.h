#pragma once
// Pixel-by-pixel check of a stitched direction-coded frame against the
// ViewMap it was built from (shared by the stitcher's tests).

#include <algorithm>
#include <opencv2/core.hpp>

#include "projection/angles.h"
#include "projection/direction_code.h"
#include "projection/view_map.h"
#include "projection/warp_table.h"

namespace dome::test {

struct DirectionCheck {
  size_t drawn = 0;              // pixels the ViewMap gives a direction for
  size_t decoded = 0;            // pixels that decode to a direction
  size_t wrong_background = 0;   // decoded where the map says background, or the reverse
  double max_error_rad = 0.0;    // over pixels both decode and map
  double mean_error_rad = 0.0;
  int worst_x = -1, worst_y = -1;  // where max_error_rad is
  // Pixels sampled within one texel of a cube corner (two face edges),
  // where the corner texel of a face's ring looks past the corner onto a
  // third face and is accurate to about half a texel only: kept apart.
  size_t corner = 0;
  double max_corner_error_rad = 0.0;
};

// `table` (optional) tells corner pixels apart.
inline DirectionCheck check_directions(const cv::Mat& frame, const ViewMap& map, const WarpTable* table = nullptr) {
  DirectionCheck c;
  double sum = 0;
  for (int y = 0; y < frame.rows; ++y) {
    const auto* row = frame.ptr<cv::Vec<uint16_t, 4>>(y);
    for (int x = 0; x < frame.cols; ++x) {
      const auto want = map.view_from_pixel({x + 0.5, y + 0.5});
      const auto got = decode_direction(row[x]);
      c.drawn += want.has_value();
      c.decoded += got.has_value();
      if (want.has_value() != got.has_value()) {
        ++c.wrong_background;
        continue;
      }
      if (!want) continue;
      const double e = angle_between(*want, *got);
      if (table) {
        const auto w = table->lookup(x, y);
        const double n = table->face_px();
        if (w && (w->x < 1 || w->x > n - 1) && (w->y < 1 || w->y > n - 1)) {
          ++c.corner;
          c.max_corner_error_rad = std::max(c.max_corner_error_rad, e);
          continue;
        }
      }
      if (e > c.max_error_rad) c.max_error_rad = e, c.worst_x = x, c.worst_y = y;
      sum += e;
    }
  }
  c.mean_error_rad = c.decoded ? sum / static_cast<double>(c.decoded) : 0.0;
  return c;
}

}  // namespace dome::test
