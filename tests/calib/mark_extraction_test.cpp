// Tests of mark extraction (SPEC §5, thesis Algorithm 4.1) on frames of the
// corridor rendered straight from the reference rays, against the renderer's
// truth (coverage-weighted centroid of each mark, from independent samples).
#include "calib/mark_extraction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "calib/corridor.h"
#include "calib/corridor_render.h"
#include "projection/core/error.h"
#include "projection/view_map.h"

namespace dome {
namespace {

struct Rendered {
  CorridorScene scene;
  CorridorImage fine;  // truth at 6 x 6 samples per pixel
  cv::Mat aa;          // the frame at 4 x 4 samples per pixel, 8-bit
};

// The reference frame's truth, rendered once for the whole file.
const Rendered& reference(bool broken_wide = false) {
  static const Rendered* plain = nullptr;
  static const Rendered* wide = nullptr;
  const Rendered*& r = broken_wide ? wide : plain;
  if (!r) {
    CorridorOptions o;
    if (broken_wide) {
      o.broken_every = 2;  // many broken marks, bars wide enough to split near ones
      o.broken_first = 0;
      o.broken_bar_m = 0.02;
      // In this layout a 2 cm bar splits a mark into pieces at most 2 px
      // apart, which Algorithm 4.1 must join. In the default one (1.4 m) the
      // nearest marks are 0.9 m ahead and the bar leaves a wider gap: two
      // marks by the algorithm's own distance (52 of 55 found once there).
      o.first_mark_m = 0.782;
    }
    const CorridorScene scene = make_corridor_scene(o);
    CorridorRenderOptions ro;
    ro.supersampling = 6;
    const SweetSpotViewMap vm(FrameGeometry{}, {});
    r = new Rendered{scene, render_corridor_frame(scene, vm, ro), {}};
    CorridorRenderOptions ro4;
    const_cast<Rendered*>(r)->aa = to_grey8(render_corridor_frame(scene, vm, ro4).image);
  }
  return *r;
}

// A mark that extraction must find: entirely inside the frame, away from the
// image-circle edge and not touching the wheelchair.
bool expected(const MarkTruth& t, const CorridorImage& img, const FrameGeometry& f) {
  const double margin = 3.0;
  if (t.min_px.x() < margin || t.min_px.y() < margin || t.max_px.x() > f.width - margin ||
      t.max_px.y() > f.height - margin) {
    return false;
  }
  for (double x : {t.min_px.x(), t.max_px.x()}) {
    for (double y : {t.min_px.y(), t.max_px.y()}) {
      if (f.normalised_from_pixel({x, y}).norm() * f.radius_px > f.radius_px - margin) return false;
    }
  }
  const cv::Rect box(static_cast<int>(t.min_px.x()) - 3, static_cast<int>(t.min_px.y()) - 3,
                     static_cast<int>(t.max_px.x() - t.min_px.x()) + 7,
                     static_cast<int>(t.max_px.y() - t.min_px.y()) + 7);
  return cv::countNonZero(img.chair(box & cv::Rect(0, 0, f.width, f.height))) == 0;
}

struct Comparison {
  int expected = 0;
  int found_once = 0;
  int false_marks = 0;        // extracted marks with no truth mark near them
  double max_error_px = 0.0;  // over expected marks of area >= min_area_for_error
};

// Centroid errors are taken over expected, unbroken marks of at least
// min_area_for_error px^2; marks under min_expected_area may be missed.
Comparison compare(const MarkExtraction& ex, const Rendered& r, double min_area_for_error,
                   double min_expected_area = 0.0) {
  const FrameGeometry f;
  Comparison c;
  std::vector<int> hits(r.scene.marks.size(), 0);
  for (const ExtractedMark& m : ex.marks) {
    const MarkTruth* best = nullptr;
    for (const MarkTruth& t : r.fine.truth) {
      if (m.centroid_px.x() >= t.min_px.x() - 1 && m.centroid_px.x() <= t.max_px.x() + 1 &&
          m.centroid_px.y() >= t.min_px.y() - 1 && m.centroid_px.y() <= t.max_px.y() + 1) {
        best = &t;
      }
    }
    if (!best) {
      ++c.false_marks;
      continue;
    }
    ++hits[static_cast<size_t>(best->id)];
    if (expected(*best, r.fine, f) && best->coverage_px >= min_area_for_error &&
        !r.scene.marks[static_cast<size_t>(best->id)].broken) {
      c.max_error_px = std::max(c.max_error_px, (m.centroid_px - best->centroid_px).norm());
    }
  }
  for (const MarkTruth& t : r.fine.truth) {
    if (!expected(t, r.fine, f) || t.coverage_px < min_expected_area) continue;
    ++c.expected;
    c.found_once += hits[static_cast<size_t>(t.id)] == 1;
  }
  return c;
}

// Centroids within 0.3 px of the truth on sharp marks (issue 4). The truth is
// the area centroid of each mark's true footprint (the renderer's coverage
// centroid at 6 x 6 samples per pixel; at 12 x 12 it moves by < 0.03 px), not
// the image of the mark's 3-D centre. Measured (docs/MARKS.md):
//  - anti-aliased frame, intensity-weighted centroid: 0.05 px on every mark of
//    12 px^2 or more: the weighted centroid *is* a coverage centroid;
//  - anti-aliased frame, plain (thesis) centroid: 0.34 px on marks of 30 px^2
//    or more: thresholding at 1/255 counts every pixel a mark touches in
//    full, a half-pixel rim that shifts a trapezoid's centroid towards its
//    wide end. So 0.3 px needs the weighted centroid (`--weighted`);
//  - aliased frame (one ray per pixel): the centroid is exactly that of the
//    pixels whose centre ray hits the mark (extraction adds nothing), which is
//    0.31 px from the footprint's on 60 px^2 marks: the image's own aliasing,
//    which no extraction can undo. Such a frame has no sharp marks to speak of.
TEST(MarkExtraction, SharpMarksFoundOnceWithCentroidsWithinAThirdOfAPixel) {
  const Rendered& r = reference();
  MarkExtractionOptions weighted;
  weighted.intensity_weighted = true;
  const Comparison w = compare(extract_marks(r.aa, weighted), r, 12.0);
  EXPECT_GE(w.expected, 40);
  EXPECT_EQ(w.found_once, w.expected);
  EXPECT_EQ(w.false_marks, 0);
  EXPECT_LT(w.max_error_px, 0.1);
  const Comparison plain = compare(extract_marks(r.aa), r, 30.0);
  EXPECT_EQ(plain.found_once, plain.expected);
  EXPECT_LT(plain.max_error_px, 0.35);  // the rim above, measured 0.34
  EXPECT_GT(plain.max_error_px, w.max_error_px);

  // Aliased: extraction reproduces the sampled footprint's centroid exactly.
  const CorridorRenderOptions one_ray{1};
  const CorridorImage sharp = render_corridor_frame(r.scene, SweetSpotViewMap(FrameGeometry{}, {}), one_ray);
  const MarkExtraction ex = extract_marks(to_grey8(sharp.image));
  int compared = 0;
  for (const ExtractedMark& m : ex.marks) {
    for (const MarkTruth& t : sharp.truth) {
      if (t.coverage_px < 12.0 || r.scene.marks[static_cast<size_t>(t.id)].broken ||
          (m.centroid_px - t.centroid_px).norm() > 2.0 || !expected(t, sharp, FrameGeometry{})) {
        continue;
      }
      EXPECT_LT((m.centroid_px - t.centroid_px).norm(), 1e-6) << t.id;
      ++compared;
    }
  }
  EXPECT_GE(compared, 15);
  const Comparison c = compare(ex, r, 60.0, 3.0);  // one ray per pixel can miss a mark under 3 px^2
  EXPECT_EQ(c.found_once, c.expected);
  EXPECT_EQ(c.false_marks, 0);
  EXPECT_LT(c.max_error_px, 0.32);  // the aliasing above, measured 0.305
}

TEST(MarkExtraction, AntiAliasedFaintMarksSurviveTheThresholdOf1Over255) {
  const Rendered& r = reference();
  const cv::Mat aa = r.aa.clone();
  MarkExtractionOptions o;
  o.intensity_weighted = true;
  const MarkExtraction ex = extract_marks(aa, o);
  const Comparison c = compare(ex, r, 4.0);
  EXPECT_EQ(c.found_once, c.expected);
  EXPECT_EQ(c.false_marks, 0);
  // Weighted by grey level, the centroid is the coverage centroid.
  EXPECT_LT(c.max_error_px, 0.2);
  // The faint ones: far marks whose brightest pixel is well below white.
  int faint = 0;
  for (const MarkTruth& t : r.fine.truth) {
    if (!expected(t, r.fine, FrameGeometry{})) continue;
    const cv::Rect box(static_cast<int>(t.min_px.x()), static_cast<int>(t.min_px.y()),
                       static_cast<int>(t.max_px.x() - t.min_px.x()) + 2,
                       static_cast<int>(t.max_px.y() - t.min_px.y()) + 2);
    double peak = 0;
    cv::minMaxLoc(aa(box), nullptr, &peak);
    faint += peak < 200;
  }
  EXPECT_GE(faint, 3);
  // A higher threshold would lose them: the thesis's reason for 1/255.
  o.threshold = 0.9;
  EXPECT_LT(compare(extract_marks(aa, o), r, 0.0).found_once, c.expected);
}

TEST(MarkExtraction, BrokenMarksAreMergedIntoOne) {
  const Rendered& r = reference(true);
  const cv::Mat aa = r.aa.clone();
  MarkExtractionOptions o;
  const MarkExtraction ex = extract_marks(aa, o);
  const Comparison c = compare(ex, r, 0.0);
  EXPECT_EQ(c.found_once, c.expected);
  EXPECT_EQ(c.false_marks, 0);
  EXPECT_GE(ex.merged, 3);
  // Without the merge of Algorithm 4.1 the broken marks count twice.
  o.merge_distance_px = 0.0;
  const MarkExtraction unmerged = extract_marks(aa, o);
  EXPECT_EQ(unmerged.marks.size(), ex.marks.size() + static_cast<size_t>(ex.merged));
}

TEST(MarkExtraction, WheelchairAtTheBottomIsDropped) {
  const Rendered& r = reference();
  const cv::Mat aa = r.aa.clone();
  ASSERT_GT(cv::countNonZero(r.fine.chair.row(767)), 50);  // the chair reaches the bottom border
  const MarkExtraction ex = extract_marks(aa);
  EXPECT_GE(ex.dropped_bottom, 1);
  EXPECT_EQ(compare(ex, r, 0.0).false_marks, 0);
  // Keep it, and it is there as a false mark: the test can fail.
  MarkExtractionOptions keep;
  keep.frame.height = 769;  // a taller frame whose bottom row the chair does not reach
  cv::Mat taller;
  cv::copyMakeBorder(aa, taller, 0, 1, 0, 0, cv::BORDER_CONSTANT, 0);
  EXPECT_GT(compare(extract_marks(taller, keep), r, 0.0).false_marks, 0);
}

TEST(MarkExtraction, CircleBorderArtefactsAreDropped) {
  const Rendered& r = reference();
  cv::Mat aa = r.aa.clone();
  // Specks of a few faint pixels on the image-circle edge, as a stitcher's
  // edge interpolation leaves them.
  const FrameGeometry f;
  int specks = 0;
  for (double a = 0.1; a < 3.0; a += 0.25) {
    const int x = static_cast<int>(f.centre_x_px + (f.radius_px - 1.0) * std::cos(a));
    const int y = static_cast<int>(f.centre_y_px - (f.radius_px - 1.0) * std::sin(a));
    cv::rectangle(aa, cv::Rect(x - 1, y - 1, 2, 2), cv::Scalar(3), cv::FILLED);
    ++specks;
  }
  const MarkExtraction ex = extract_marks(aa);
  EXPECT_GE(ex.dropped_circle, specks);
  const Comparison c = compare(ex, r, 0.0);
  EXPECT_EQ(c.false_marks, 0);
  EXPECT_EQ(c.found_once, c.expected);
}

TEST(MarkExtraction, NoisyFrameWithAThresholdAboveTheNoise) {
  const Rendered& r = reference();
  const cv::Mat aa = r.aa.clone();
  cv::Mat noise(aa.size(), CV_16S);
  cv::RNG rng(42);
  rng.fill(noise, cv::RNG::NORMAL, 0, 4.0);  // sigma 4/255
  cv::Mat noisy16;
  aa.convertTo(noisy16, CV_16S);
  noisy16 += noise;
  cv::Mat noisy;
  noisy16.convertTo(noisy, CV_8U);  // saturates at 0 and 255
  MarkExtractionOptions o;
  o.threshold = 30.0 / 255.0;  // 7.5 sigma
  o.min_area_px = 2;
  const MarkExtraction ex = extract_marks(noisy, o);
  // Every expected mark bright enough to clear the threshold, found once.
  const Comparison c = compare(ex, r, 0.0);
  EXPECT_EQ(c.false_marks, 0);
  EXPECT_GE(c.found_once, c.expected - 6);  // far faint marks may drown in the noise
  int bright = 0, bright_found = 0;
  std::vector<int> hits(r.scene.marks.size(), 0);
  for (const ExtractedMark& m : ex.marks) {
    for (const MarkTruth& t : r.fine.truth) {
      if ((m.centroid_px - t.centroid_px).norm() < 2.0) ++hits[static_cast<size_t>(t.id)];
    }
  }
  for (const MarkTruth& t : r.fine.truth) {
    if (!expected(t, r.fine, FrameGeometry{}) || t.coverage_px < 6.0) continue;
    ++bright;
    bright_found += hits[static_cast<size_t>(t.id)] == 1;
  }
  EXPECT_GT(bright, 30);
  EXPECT_EQ(bright_found, bright);
  // At 1/255 the noise is all marks.
  EXPECT_GT(extract_marks(noisy).marks.size(), 200u);
}

TEST(MarkExtraction, RejectsEmptyAndMismatchedImages) {
  EXPECT_THROW(extract_marks(cv::Mat()), InputError);
  EXPECT_THROW(extract_marks(cv::Mat(100, 100, CV_8U, cv::Scalar(0))), InputError);
}

}  // namespace
}  // namespace dome
