#pragma once
// A frame's bytes as one number, so that determinism tests can compare frames
// (and state what changed) without keeping reference images.

#include <cstdint>
#include <opencv2/core.hpp>

namespace dome::test {

// FNV-1a over the pixel bytes, row by row (padding between rows excluded).
std::uint64_t image_hash(const cv::Mat& image);

}  // namespace dome::test
