#include "tests/apps/image_hash_util.h"

namespace dome::test {

std::uint64_t image_hash(const cv::Mat& image) {
  std::uint64_t h = 1469598103934665603ull;
  const size_t row_bytes = static_cast<size_t>(image.cols) * image.elemSize();
  for (int r = 0; r < image.rows; ++r) {
    const auto* p = image.ptr<std::uint8_t>(r);
    for (size_t i = 0; i < row_bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  return h;
}

}  // namespace dome::test
