// The stitcher's kernel against cv::remap (an independent implementation of
// the same fixed-point bilinear remap) and its two paths against each other:
// random atlases and random tables, every bit; then whole stitched frames.
#include "projection/remap_kernel.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "projection/stitcher.h"
#include "projection/test_faces.h"

namespace dome {
namespace {

constexpr short kBg = static_cast<short>(WarpTable::kBackground);

// Random fixed-point maps over an atlas: taps anywhere inside (the last
// column and row included), fractions anywhere in [0, 31], about one pixel
// in six background, in runs and alone.
void random_maps(cv::Size out, cv::Size atlas, std::mt19937& rng, cv::Mat* xy, cv::Mat* frac) {
  xy->create(out, CV_16SC2);
  frac->create(out, CV_16UC1);
  std::uniform_int_distribution<int> ux(0, atlas.width - 2), uy(0, atlas.height - 2), uf(0, 1023), u6(0, 5);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const bool background = u6(rng) == 0 || (x + y) % 37 < 3;
      xy->at<cv::Vec2s>(y, x) = background
                                    ? cv::Vec2s(kBg, kBg)
                                    : cv::Vec2s(static_cast<short>(ux(rng)), static_cast<short>(uy(rng)));
      frac->at<uint16_t>(y, x) = background ? 0 : static_cast<uint16_t>(uf(rng));
    }
  }
  // The atlas's last texels (the 3-channel guard) on the first row.
  for (int x = 0; x < std::min(out.width, 24); ++x) {
    xy->at<cv::Vec2s>(0, x) = {static_cast<short>(std::max(0, atlas.width - 2 - x % 2)),
                               static_cast<short>(atlas.height - 2)};
    frac->at<uint16_t>(0, x) = static_cast<uint16_t>(uf(rng));
  }
}

cv::Mat random_atlas(cv::Size size, int type, std::mt19937& rng) {
  cv::Mat a(size, type);
  cv::randu(a, cv::Scalar::all(0), cv::Scalar::all(256));
  (void)rng;
  return a;
}

cv::Mat run(const PackedWarp& w, const cv::Mat& atlas, const uint8_t* bg, RemapPath path) {
  cv::Mat out(w.height, w.width, atlas.type(), cv::Scalar::all(77));
  remap_rows(w, atlas, bg, out, 0, w.height, path);
  return out;
}

int max_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a.reshape(1), b.reshape(1), d);
  double m = 0;
  cv::minMaxLoc(d, nullptr, &m);
  return static_cast<int>(m);
}

TEST(RemapKernel, BothPathsAndCvRemapAgreeBitForBit) {
  std::mt19937 rng(7);
  cv::setRNGSeed(11);
  const uint8_t bg[4] = {10, 200, 30, 40};
  for (int type : {CV_8UC3, CV_8UC4}) {
    for (const cv::Size atlas : {cv::Size(2, 2), cv::Size(3, 5), cv::Size(198, 132), cv::Size(1542, 1028)}) {
      // Odd widths: runs of every length modulo 8.
      const cv::Size out(157, 61);
      cv::Mat xy, frac;
      random_maps(out, atlas, rng, &xy, &frac);
      const cv::Mat a = random_atlas(atlas, type, rng);
      const PackedWarp w = pack_warp(xy, frac, atlas, kBg, 1);
      const cv::Mat scalar = run(w, a, bg, RemapPath::kScalar);
      const cv::Mat simd = run(w, a, bg, best_remap_path());
      cv::Mat reference;
      cv::remap(a, reference, xy, frac, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                cv::Scalar(bg[0], bg[1], bg[2], bg[3]));
      SCOPED_TRACE(std::to_string(atlas.width) + " x " + std::to_string(atlas.height) + " type " +
                   std::to_string(type) + " path " + remap_path_name(best_remap_path()));
      EXPECT_EQ(max_diff(scalar, simd), 0);
      EXPECT_EQ(max_diff(scalar, reference), 0);
      // The check can fail: one weight bit off shows.
      cv::Mat frac1 = frac.clone();
      frac1.setTo(cv::Scalar(0));
      const cv::Mat off = run(pack_warp(xy, frac1, atlas, kBg, 1), a, bg, RemapPath::kScalar);
      EXPECT_GT(max_diff(off, reference), 50);
    }
  }
}

TEST(RemapKernel, NearestTablesCopyTexels) {
  std::mt19937 rng(3);
  const cv::Size atlas(198, 132), out(101, 37);
  cv::Mat xy, frac;
  random_maps(out, atlas, rng, &xy, &frac);
  const cv::Mat a = random_atlas(atlas, CV_8UC3, rng);
  const uint8_t bg[4] = {1, 2, 3, 4};
  const PackedWarp w = pack_warp(xy, cv::Mat(), atlas, kBg, 1);
  cv::Mat reference;
  cv::remap(a, reference, xy, cv::noArray(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(1, 2, 3));
  EXPECT_EQ(max_diff(run(w, a, bg, best_remap_path()), reference), 0);
  EXPECT_EQ(max_diff(run(w, a, bg, RemapPath::kScalar), reference), 0);
}

TEST(RemapKernel, RunsCoverExactlyTheDrawnPixels) {
  cv::Mat xy(3, 10, CV_16SC2, cv::Scalar(kBg, kBg)), frac(3, 10, CV_16UC1, cv::Scalar(0));
  for (int x : {2, 3, 4, 7}) xy.at<cv::Vec2s>(1, x) = {1, 1};
  for (int x = 0; x < 10; ++x) xy.at<cv::Vec2s>(2, x) = {0, 0};
  const PackedWarp w = pack_warp(xy, frac, {4, 4}, kBg, 1);
  ASSERT_EQ(w.row_runs, (std::vector<int>{0, 0, 2, 3}));
  EXPECT_EQ(w.runs[0], (std::array<int, 2>{2, 5}));
  EXPECT_EQ(w.runs[1], (std::array<int, 2>{7, 8}));
  EXPECT_EQ(w.runs[2], (std::array<int, 2>{0, 10}));
  EXPECT_EQ(w.entries[10 + 2], PackedWarp::pack(1 * 4 + 1, 0, 0));
}

TEST(RemapKernel, RejectsWhatDoesNotFit) {
  cv::Mat xy(2, 2, CV_16SC2, cv::Scalar(3, 0)), frac(2, 2, CV_16UC1, cv::Scalar(0));
  EXPECT_THROW(pack_warp(xy, frac, {4, 4}, kBg, 1), std::runtime_error);        // tap pair runs off the atlas
  EXPECT_THROW(pack_warp(xy, frac, {4096, 1025}, kBg, 1), std::runtime_error);  // > 2^22 texels
  EXPECT_FALSE(packable(CubeFaces::atlas_size(835)));
  EXPECT_TRUE(packable(CubeFaces::atlas_size(834)));
}

// Whole frames: our kernel (stitch) against the cv::remap stitcher, at the
// sizes the benchmarks use, bilinear and nearest, 3 and 4 channels, 1 and 2
// threads.
TEST(RemapKernel, StitchedFramesEqualCvRemap) {
  const FrameGeometry frame = FrameGeometry::circle_spanning_width(640, 480);
  const SweetSpotViewMap view(frame, SweetSpotSettings{0.43, -0.28, 0, -0.6});
  const WarpTable table = WarpTable::build(view, 128);
  for (Interpolation interp : {Interpolation::kBilinear, Interpolation::kNearest}) {
    for (int threads : {1, 2}) {
      StitchOptions o;
      o.interpolation = interp;
      o.threads = threads;
      o.background_rgba = {9, 8, 7, 6};
      const Stitcher ours(table, o);
      EXPECT_STREQ(ours.kernel_name(CV_8UC3), remap_path_name(best_remap_path()));
      EXPECT_STREQ(ours.kernel_name(CV_16UC4), "cv::remap");
      for (int type : {CV_8UC3, CV_8UC4}) {
        CubeFaces faces(128, type);
        const CubeFaces smooth = smooth_faces(128);
        for (Face f : {Face::kFront, Face::kLeft, Face::kRight, Face::kTop}) faces.set(f, smooth.face(f));
        cv::Mat a, b;
        ours.stitch(faces, a);
        ours.remap_reference(faces, b);
        EXPECT_EQ(max_diff(a, b), 0) << interpolation_name(interp) << " threads " << threads << " type "
                                     << type;
      }
    }
  }
}

}  // namespace
}  // namespace dome
