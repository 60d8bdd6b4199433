#include "projection/remap_kernel.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <stdexcept>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define DOME_REMAP_X86 1
#else
#define DOME_REMAP_X86 0
#endif

namespace dome {
namespace {

constexpr int kBits = 5;  // cv::INTER_BITS
constexpr int kOne = 1 << kBits;

// The reference arithmetic of remap_kernel.h for one pixel.
template <int CN>
inline void bilinear_pixel(const uint8_t* atlas, size_t step, uint32_t e, uint8_t* d) {
  const uint8_t* t = atlas + static_cast<size_t>(e >> 10) * CN;
  const uint8_t* b = t + step;
  const int fx = static_cast<int>(e & 31), fy = static_cast<int>((e >> 5) & 31);
  for (int c = 0; c < CN; ++c) {
    const int top = t[c] * (kOne - fx) + t[c + CN] * fx;
    const int bot = b[c] * (kOne - fx) + b[c + CN] * fx;
    d[c] = static_cast<uint8_t>((top * (kOne - fy) + bot * fy + 512) >> 10);
  }
}

template <int CN>
void run_scalar(const uint32_t* e, int n, const uint8_t* atlas, size_t step, uint32_t /*limit*/, uint8_t* d) {
  for (int i = 0; i < n; ++i) bilinear_pixel<CN>(atlas, step, e[i], d + i * CN);
}

#if DOME_REMAP_X86
// 8 bytes at atlas + off[0..3] + row, one per 64-bit lane.
__attribute__((target("avx2"))) inline __m256i load4(const uint8_t* atlas, const uint32_t* off, size_t row) {
  const __m128i a = _mm_castpd_si128(
      _mm_loadh_pd(_mm_castsi128_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(atlas + off[0] + row))),
                   reinterpret_cast<const double*>(atlas + off[1] + row)));
  const __m128i b = _mm_castpd_si128(
      _mm_loadh_pd(_mm_castsi128_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(atlas + off[2] + row))),
                   reinterpret_cast<const double*>(atlas + off[3] + row)));
  return _mm256_set_m128i(b, a);
}

// Rows blended: (top (32 - fy) + bottom fy + 512) >> 10 for the pixels in
// the low (or high) 64 bits of each 128-bit lane, as 32-bit channels.
__attribute__((target("avx2"))) inline __m256i vert(__m256i top, __m256i bot, bool high, __m256i wy,
                                                    __m256i idx) {
  const __m256i pairs = high ? _mm256_unpackhi_epi16(top, bot) : _mm256_unpacklo_epi16(top, bot);
  const __m256i s = _mm256_madd_epi16(pairs, _mm256_permutevar8x32_epi32(wy, idx));
  return _mm256_srai_epi32(_mm256_add_epi32(s, _mm256_set1_epi32(512)), 10);
}

// Eight pixels per step. Each pixel's top and bottom tap pairs are one
// 8-byte load each (tl|tr and bl|br are adjacent in the atlas; plain loads:
// vpgatherdq measured 35% slower here, docs/STITCHER.md); pmaddubsw
// blends them horizontally with byte weights (32 - fx, fx), pmaddwd blends
// the two rows with (32 - fy, fy): exactly the scalar sums. Pixels are
// assigned to lanes in the order (0 1 4 5 2 3 6 7) so that the packs at the
// end leave them in order 0..7. `limit`: the largest texel whose 8-byte
// bottom load stays inside the atlas; a step holding a larger one (the
// atlas's last texels, 3 channels) goes through the scalar pixel instead.
template <int CN>
__attribute__((target("avx2"))) void run_avx2(const uint32_t* e, int n, const uint8_t* atlas, size_t step,
                                              uint32_t limit, uint8_t* d) {
  const __m256i lane_order = _mm256_setr_epi32(0, 1, 4, 5, 2, 3, 6, 7);
  const __m256i m31 = _mm256_set1_epi32(31), one = _mm256_set1_epi32(kOne);
  const __m256i limit_v = _mm256_set1_epi32(static_cast<int>(limit));
  // Bytes of the two taps of a row, per channel side by side: (tl_c, tr_c).
  const __m256i pair_bytes = CN == 3
                                 ? _mm256_setr_epi8(0, 3, 1, 4, 2, 5, -1, -1, 8, 11, 9, 12, 10, 13, -1, -1, 0,
                                                    3, 1, 4, 2, 5, -1, -1, 8, 11, 9, 12, 10, 13, -1, -1)
                                 : _mm256_setr_epi8(0, 4, 1, 5, 2, 6, 3, 7, 8, 12, 9, 13, 10, 14, 11, 15, 0,
                                                    4, 1, 5, 2, 6, 3, 7, 8, 12, 9, 13, 10, 14, 11, 15);
  const __m256i wx_a = _mm256_setr_epi32(0, 0, 1, 1, 2, 2, 3, 3),
                wx_b = _mm256_setr_epi32(4, 4, 5, 5, 6, 6, 7, 7);
  const __m256i wy_alo = _mm256_setr_epi32(0, 0, 0, 0, 2, 2, 2, 2),
                wy_ahi = _mm256_setr_epi32(1, 1, 1, 1, 3, 3, 3, 3);
  const __m256i wy_blo = _mm256_setr_epi32(4, 4, 4, 4, 6, 6, 6, 6),
                wy_bhi = _mm256_setr_epi32(5, 5, 5, 5, 7, 7, 7, 7);
  // BGRx -> BGR: 12 bytes at the bottom of each 128-bit lane, then the two
  // lanes' 12 bytes side by side.
  const __m256i drop_x = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1, 0, 1, 2, 4,
                                          5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  const __m256i join = _mm256_setr_epi32(0, 1, 2, 4, 5, 6, 3, 7);
  alignas(32) uint32_t off[8];

  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256i raw = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(e + i));
    const __m256i texel = _mm256_srli_epi32(raw, 10);
    if (_mm256_movemask_epi8(_mm256_cmpgt_epi32(texel, limit_v)) != 0) {
      for (int k = 0; k < 8; ++k) bilinear_pixel<CN>(atlas, step, e[i + k], d + (i + k) * CN);
      continue;
    }
    const __m256i v = _mm256_permutevar8x32_epi32(raw, lane_order);
    const __m256i t = _mm256_srli_epi32(v, 10);
    const __m256i bytes = CN == 3 ? _mm256_add_epi32(t, _mm256_slli_epi32(t, 1)) : _mm256_slli_epi32(t, 2);
    _mm256_store_si256(reinterpret_cast<__m256i*>(off), bytes);
    const __m256i fx = _mm256_and_si256(v, m31), fy = _mm256_and_si256(_mm256_srli_epi32(v, 5), m31);
    // (32 - fx, fx) as bytes, twice per 32-bit lane; (32 - fy, fy) as words.
    const __m256i wx1 = _mm256_or_si256(_mm256_slli_epi32(fx, 8), _mm256_sub_epi32(one, fx));
    const __m256i wx = _mm256_or_si256(wx1, _mm256_slli_epi32(wx1, 16));
    const __m256i wy = _mm256_or_si256(_mm256_slli_epi32(fy, 16), _mm256_sub_epi32(one, fy));

    const __m256i wxa = _mm256_permutevar8x32_epi32(wx, wx_a), wxb = _mm256_permutevar8x32_epi32(wx, wx_b);
    const __m256i ta = _mm256_maddubs_epi16(_mm256_shuffle_epi8(load4(atlas, off, 0), pair_bytes), wxa);
    const __m256i ba = _mm256_maddubs_epi16(_mm256_shuffle_epi8(load4(atlas, off, step), pair_bytes), wxa);
    const __m256i tb = _mm256_maddubs_epi16(_mm256_shuffle_epi8(load4(atlas, off + 4, 0), pair_bytes), wxb);
    const __m256i bb =
        _mm256_maddubs_epi16(_mm256_shuffle_epi8(load4(atlas, off + 4, step), pair_bytes), wxb);
    const __m256i pa = _mm256_packs_epi32(vert(ta, ba, false, wy, wy_alo), vert(ta, ba, true, wy, wy_ahi));
    const __m256i pb = _mm256_packs_epi32(vert(tb, bb, false, wy, wy_blo), vert(tb, bb, true, wy, wy_bhi));
    const __m256i px = _mm256_packus_epi16(pa, pb);  // pixels 0..3 | 4..7, 4 bytes each
    uint8_t* out = d + i * CN;
    if (CN == 4) {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), px);
    } else {
      const __m256i bgr = _mm256_permutevar8x32_epi32(_mm256_shuffle_epi8(px, drop_x), join);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm256_castsi256_si128(bgr));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(out + 16), _mm256_extracti128_si256(bgr, 1));
    }
  }
  for (; i < n; ++i) bilinear_pixel<CN>(atlas, step, e[i], d + i * CN);
}
#endif

template <int CN>
void fill(uint8_t* d, int n, const uint8_t* pattern /* 64 pixels */) {
  while (n >= 64) {
    std::memcpy(d, pattern, 64 * CN);
    d += 64 * CN;
    n -= 64;
  }
  if (n > 0) std::memcpy(d, pattern, static_cast<size_t>(n) * CN);
}

template <int CN>
void rows_cn(const PackedWarp& w, const cv::Mat& atlas, const uint8_t* background, cv::Mat& out, int row0,
             int row1, RemapPath path) {
  using Run = void (*)(const uint32_t*, int, const uint8_t*, size_t, uint32_t, uint8_t*);
  Run run = run_scalar<CN>;
#if DOME_REMAP_X86
  if (path == RemapPath::kAvx2) run = run_avx2<CN>;
#else
  (void)path;
#endif
  uint8_t pattern[64 * CN];
  for (int k = 0; k < 64; ++k) std::memcpy(pattern + k * CN, background, CN);
  const size_t step = atlas.step[0];
  // The bottom tap pair of texel t is read as 8 bytes at (t + cols) * CN.
  const int64_t last = static_cast<int64_t>(atlas.total()) * CN - 8;
  const int64_t limit64 = last / CN - atlas.cols;
  // Negative (a tiny atlas): every step goes through the scalar pixel.
  const uint32_t limit = static_cast<uint32_t>(static_cast<int32_t>(std::max<int64_t>(limit64, -1)));
  const uint8_t* a = atlas.ptr<uint8_t>();
  for (int y = row0; y < row1; ++y) {
    uint8_t* d = out.ptr<uint8_t>(y);
    const uint32_t* e = w.entries.data() + static_cast<size_t>(y) * w.width;
    int x = 0;
    for (int r = w.row_runs[y]; r < w.row_runs[y + 1]; ++r) {
      const auto [x0, x1] = w.runs[r];
      fill<CN>(d + x * CN, x0 - x, pattern);
      run(e + x0, x1 - x0, a, step, limit, d + x0 * CN);
      x = x1;
    }
    fill<CN>(d + x * CN, w.width - x, pattern);
  }
}

}  // namespace

void advise_huge_pages(void* data, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr uintptr_t kHuge = uintptr_t{1} << 21;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

bool packable(cv::Size atlas) {
  return atlas.width >= 2 && atlas.height >= 2 &&
         static_cast<uint64_t>(atlas.width) * atlas.height <= PackedWarp::kMaxTexels;
}

PackedWarp pack_warp(const cv::Mat& xy, const cv::Mat& frac, cv::Size atlas, short background, int threads) {
  if (!packable(atlas)) {
    throw std::runtime_error("pack_warp: an atlas of " + std::to_string(atlas.width) + " x " +
                             std::to_string(atlas.height) + " texels does not fit the 22-bit table");
  }
  if (xy.type() != CV_16SC2 || (!frac.empty() && (frac.type() != CV_16UC1 || frac.size() != xy.size()))) {
    throw std::runtime_error("pack_warp: expected CV_16SC2 and CV_16UC1 maps of one size");
  }
  const bool nearest = frac.empty();
  PackedWarp w;
  w.width = xy.cols;
  w.height = xy.rows;
  w.atlas_cols = atlas.width;
  w.atlas_rows = atlas.height;
  const size_t pixels = static_cast<size_t>(w.width) * w.height;
  w.entries.reserve(pixels);
  advise_huge_pages(w.entries.data(), pixels * sizeof(uint32_t));
  w.entries.resize(pixels);
  std::vector<std::vector<std::array<int, 2>>> row_runs(w.height);
  std::atomic<int> outside{0};
  auto rows = [&](const cv::Range& r) {
    int bad = 0;
    for (int y = r.start; y < r.end; ++y) {
      const auto* p = xy.ptr<cv::Vec2s>(y);
      const uint16_t* f = nearest ? nullptr : frac.ptr<uint16_t>(y);
      uint32_t* e = w.entries.data() + static_cast<size_t>(y) * w.width;
      auto& runs = row_runs[y];
      int start = -1;
      for (int x = 0; x < w.width; ++x) {
        const bool drawn = !(p[x][0] == background && p[x][1] == background);
        if (drawn) {
          int x0 = p[x][0], y0 = p[x][1];
          if (nearest) {
            x0 = std::clamp(x0, 0, atlas.width - 2);
            y0 = std::clamp(y0, 0, atlas.height - 2);
          }
          if (x0 < 0 || y0 < 0 || x0 > atlas.width - 2 || y0 > atlas.height - 2) {
            ++bad;
            x0 = std::clamp(x0, 0, atlas.width - 2);
            y0 = std::clamp(y0, 0, atlas.height - 2);
          }
          const int q = nearest ? 0 : f[x];
          e[x] = PackedWarp::pack(y0 * atlas.width + x0, q & 31, (q >> 5) & 31);
          if (start < 0) start = x;
        } else if (start >= 0) {
          runs.push_back({start, x});
          start = -1;
        }
      }
      if (start >= 0) runs.push_back({start, w.width});
    }
    outside += bad;
  };
  if (threads == 1) {
    rows(cv::Range(0, w.height));
  } else {
    cv::parallel_for_(cv::Range(0, w.height), rows);
  }
  if (outside.load() > 0) {
    throw std::runtime_error("pack_warp: " + std::to_string(outside.load()) +
                             " pixels sample outside the atlas");
  }
  w.row_runs.resize(w.height + 1);
  w.row_runs[0] = 0;
  for (int y = 0; y < w.height; ++y) {
    w.row_runs[y + 1] = w.row_runs[y] + static_cast<int>(row_runs[y].size());
    w.runs.insert(w.runs.end(), row_runs[y].begin(), row_runs[y].end());
  }
  return w;
}

RemapPath best_remap_path() {
#if DOME_REMAP_X86
  if (__builtin_cpu_supports("avx2")) return RemapPath::kAvx2;
#endif
  return RemapPath::kScalar;
}

const char* remap_path_name(RemapPath path) { return path == RemapPath::kAvx2 ? "avx2" : "scalar"; }

void remap_rows(const PackedWarp& w, const cv::Mat& atlas, const uint8_t* background, cv::Mat& out, int row0,
                int row1, RemapPath path) {
  if (atlas.cols != w.atlas_cols || atlas.rows != w.atlas_rows || !atlas.isContinuous() ||
      (atlas.type() != CV_8UC3 && atlas.type() != CV_8UC4)) {
    throw std::invalid_argument(
        "remap_rows: the atlas must be a continuous CV_8UC3 or CV_8UC4 of the table's size");
  }
  if (out.cols != w.width || out.rows != w.height || out.type() != atlas.type()) {
    throw std::invalid_argument("remap_rows: the output must be the table's size and the atlas's type");
  }
  if (row0 < 0 || row1 > w.height || row0 > row1)
    throw std::invalid_argument("remap_rows: rows out of range");
  if (path == RemapPath::kAvx2 && best_remap_path() != RemapPath::kAvx2) path = RemapPath::kScalar;
  if (atlas.channels() == 3) {
    rows_cn<3>(w, atlas, background, out, row0, row1, path);
  } else {
    rows_cn<4>(w, atlas, background, out, row0, row1, path);
  }
}

}  // namespace dome
