#pragma once
// The stitcher's own per-frame kernel (issue 3, docs/STITCHER.md "Kernel"):
// a bilinear remap of an 8-bit BGR or BGRA atlas through a compact table,
// bit-identical to cv::remap's fixed-point INTER_LINEAR on the same maps
// (INTER_BITS = 5) but with a third less table to read, no per-pixel border
// test, and background pixels written by a plain fill instead of sampled.
//
// Table: one uint32 per output pixel, (texel << 10) | (fy << 5) | fx, where
// texel = y0 * atlas_cols + x0 is the top-left tap and fx, fy in [0, 31] the
// 1/32-texel fractions (cv::remap's "frac" index fy * 32 + fx). Only pixels
// inside a row's runs are read; everything else in the row is background.
// The 22 texel bits hold atlases up to 4194304 texels (faces up to 834 px);
// larger atlases are not packable (packable() false) and the stitcher falls
// back to cv::remap.
//
// Arithmetic (both paths, so they agree bit for bit):
//   h_top = tl (32 - fx) + tr fx,  h_bot = bl (32 - fx) + br fx
//   out   = (h_top (32 - fy) + h_bot fy + 512) >> 10
// which is cv::remap's CV_DESCALE(sum of v * w, 15) with its weights
// w = (32 - fx)(32 - fy) * 32 etc., exact in 15 bits.
//
// Paths: scalar (any x86-64 or other CPU) and AVX2, compiled with a target
// attribute and chosen at run time (best_remap_path); see remap_kernel.cpp.
//
// To add a path (e.g. AVX-512): write it beside remap_run_avx2 with its own
// target attribute, add an enum value, dispatch in remap_rows, and add it to
// tests/projection/remap_kernel_test.cpp's bit-identity test.

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace dome {

struct PackedWarp {
  static constexpr int kTexelBits = 22;
  static constexpr uint32_t kMaxTexels = 1u << kTexelBits;

  int width = 0, height = 0;             // output frame
  int atlas_cols = 0, atlas_rows = 0;    // atlas the table samples
  std::vector<uint32_t> entries;         // width * height, row-major
  std::vector<int> row_runs;             // height + 1 offsets into runs
  std::vector<std::array<int, 2>> runs;  // [x0, x1) of drawn pixels, per row in order

  bool empty() const { return entries.empty(); }
  static uint32_t pack(int texel, int fx, int fy) {
    return (static_cast<uint32_t>(texel) << 10) | (static_cast<uint32_t>(fy) << 5) |
           static_cast<uint32_t>(fx);
  }
};

// Whether an atlas of this size fits the 22 texel bits (and has room for the
// bottom-right tap).
bool packable(cv::Size atlas);

// Packs cv::remap's fixed-point maps: xy CV_16SC2 (integer part of the
// top-left tap), frac CV_16UC1 (fy * 32 + fx), or an empty frac for nearest
// maps (xy is then the texel itself; fractions 0, and the texel is clamped
// to [0, cols - 2] x [0, rows - 2], which moves only ties on the atlas's last
// ring). Pixels with xy == (background, background) are background. Every
// drawn pixel's taps must lie inside the atlas (throws std::runtime_error
// otherwise, as for an atlas that is not packable). Rows in parallel on
// OpenCV's pool unless threads == 1.
PackedWarp pack_warp(const cv::Mat& xy, const cv::Mat& frac, cv::Size atlas, short background,
                     int threads = 0);

// Asks the kernel (Linux: madvise MADV_HUGEPAGE) to back the 2 MiB-aligned
// part of [data, data + bytes) with huge pages when first touched. Tables of
// hundreds of MB are otherwise built at the speed of 4 KiB page faults
// (several times the arithmetic on a virtual machine). A hint: no effect
// elsewhere or when refused. Call before the memory is first written.
void advise_huge_pages(void* data, size_t bytes);

enum class RemapPath { kScalar, kAvx2 };

// AVX2 if this CPU has it (__builtin_cpu_supports), else scalar.
RemapPath best_remap_path();
const char* remap_path_name(RemapPath path);

// Writes rows [row0, row1) of `out` (already allocated: warp.height x
// warp.width, the atlas's type, CV_8UC3 or CV_8UC4): drawn pixels sampled
// from `atlas` (continuous, warp.atlas_cols x warp.atlas_rows), the rest
// set to `background` (cn bytes in the atlas's channel order). Allocates
// nothing. Throws std::invalid_argument on mismatched sizes or types.
void remap_rows(const PackedWarp& warp, const cv::Mat& atlas, const uint8_t* background, cv::Mat& out,
                int row0, int row1, RemapPath path);

}  // namespace dome
