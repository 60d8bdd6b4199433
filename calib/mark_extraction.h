#pragma once
// Extraction of the white marks from a stitched dome frame (SPEC §5, thesis
// section 4.2.2 and Algorithm 4.1):
//   1. grey -> binary at `threshold` (1/255: the faintest far mark survives);
//   2. 8-connected labels (cv::connectedComponentsWithStats);
//   3. drop labels touching the bottom border (the wheelchair's parts) and
//      labels touching the image-circle edge (the thesis's small artefacts
//      there); with `drop_cut_marks`, also labels touching the other frame
//      borders: a mark cut by the frame has a centroid that is not the mark's;
//   4. merge pieces of one mark: labels within `merge_distance_px` of each
//      other, found with the distance transform (Algorithm 4.1);
//   5. centroid of each mark (optionally intensity-weighted).

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "projection/frame_geometry.h"

namespace dome {

struct MarkExtractionOptions {
  double threshold = 1.0 / 255.0;  // grey level (0..1) at or above which a pixel is a mark's (thesis: 1/255)
  double circle_margin_px = 1.5;   // a label with a pixel centre this close to the circle edge touches it
  bool drop_cut_marks = true;      // also drop labels touching the top, left or right frame border
  double merge_distance_px = 2.0;  // Algorithm 4.1: pieces whose pixels are this close are one mark
  // Algorithm 4.1 merges only labels smaller than 7 px; 0 merges pieces of any
  // size (needed for near marks broken by a bar: their halves are large).
  int merge_max_area_px = 0;
  int min_area_px = 1;             // marks with fewer pixels are dropped (raise it for noisy frames)
  bool intensity_weighted = false; // centroid weighted by grey level instead of by pixel count
  FrameGeometry frame;             // where the image circle is

  void validate() const;  // throws InputError naming the option
};

struct ExtractedMark {
  Eigen::Vector2d centroid_px;  // frame pixels (SPEC §2: pixel (i, j) has centre (i + 0.5, j + 0.5))
  int area_px = 0;              // pixels at or above the threshold
  int pieces = 1;               // 8-connected labels merged into this mark
};

struct MarkExtraction {
  std::vector<ExtractedMark> marks;  // in raster order of each mark's first pixel
  int labels = 0;                    // 8-connected labels before any removal
  int dropped_bottom = 0;            // touching the bottom border (wheelchair)
  int dropped_circle = 0;            // touching the image-circle edge
  int dropped_border = 0;            // touching the top, left or right border
  int dropped_small = 0;             // below min_area_px after merging
  int merged = 0;                    // labels absorbed into another by Algorithm 4.1
};

// `image`: 8-bit or 16-bit grey or colour (BGR), or float grey in 0..1. The
// frame geometry in the options must have the image's size. Throws
// InputError for an empty image, an unsupported type or a size mismatch.
MarkExtraction extract_marks(const cv::Mat& image, const MarkExtractionOptions& options = {});

// The image as float grey in 0..1 (what extract_marks thresholds).
cv::Mat grey_unit(const cv::Mat& image);

}  // namespace dome
