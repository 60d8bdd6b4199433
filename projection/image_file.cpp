#include "projection/image_file.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "projection/core/atomic_file.h"
#include "projection/core/error.h"

namespace dome {

cv::Mat read_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "image", "no such file");
  if (std::filesystem::file_size(path, ec) == 0) throw InputError(path, 0, "image", "the file is empty");
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty())
    throw InputError(path, 0, "image", "not an image that OpenCV can read (PNG, BMP, TIFF, ...)");
  return image;
}

void ImageWriteOptions::validate() const {
  if (png_compression < -1 || png_compression > 9) {
    throw InputError("", 0, "png_compression", "must be -1 (OpenCV's default) or a zlib level 0..9");
  }
}

void write_image_atomic(const std::string& path, const cv::Mat& image, const ImageWriteOptions& options) {
  options.validate();
  AtomicFile file(path);
  std::vector<int> params;
  if (options.png_compression >= 0) params = {cv::IMWRITE_PNG_COMPRESSION, options.png_compression};
  bool ok = false;
  try {
    ok = cv::imwrite(file.temp_path(), image, params);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok)
    throw InputError(path, 0, options.field, "cannot write an image under this name (use a .png name)");
  file.commit();
}

}  // namespace dome
