#pragma once
// Image files in and out, with the project's rules: a bad file is an
// InputError naming it, and an output file appears whole or not at all
// (core/atomic_file.h). Formats follow the extension, as cv::imwrite does.

#include <opencv2/core.hpp>
#include <string>

namespace dome {

// Any format OpenCV reads, unchanged (depth and channels kept). Throws
// InputError(path, 0, "image", ...) when the file is missing, empty or not an
// image.
cv::Mat read_image(const std::string& path);

struct ImageWriteOptions {
  int png_compression = -1;  // zlib level 0..9 for .png; -1 = OpenCV's default (1 is fastest)
  std::string field;         // what an unwritable name is blamed on in the error ("--out")

  void validate() const;  // throws InputError naming the field: png_compression in -1..9
};

// Writes `image` to `path` atomically. Throws InputError(path, 0, field, ...)
// when OpenCV cannot write an image under that name (no or an unknown
// extension), std::runtime_error when the disk fails.
void write_image_atomic(const std::string& path, const cv::Mat& image, const ImageWriteOptions& options = {});

}  // namespace dome
