#include "projection/image_file.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "projection/core/atomic_file.h"
#include "projection/core/error.h"
#include "projection/core/text.h"

namespace dome {
namespace {

// libpng and OpenCV's codecs print their own warnings and errors on stderr
// ("libpng error: IHDR: CRC error", "[ WARN:0] imread_(...)"). While a codec
// runs, file descriptor 2 points at a temporary file instead; what the codec
// said becomes part of our one error line, or is dropped when it succeeded.
// Images are read and written on the main thread; another thread's stderr
// line written meanwhile would be captured too, which is harmless.
class CodecMessages {
 public:
  CodecMessages() {
    std::fflush(stderr);
    file_ = std::tmpfile();
    if (file_ != nullptr) saved_ = ::dup(STDERR_FILENO);
    if (saved_ >= 0) ::dup2(::fileno(file_), STDERR_FILENO);
  }
  ~CodecMessages() { restore(); }
  CodecMessages(const CodecMessages&) = delete;
  CodecMessages& operator=(const CodecMessages&) = delete;

  // Restores stderr and returns the first line the codec printed ("" if none).
  std::string first_line() {
    restore();
    return first_line_;
  }

 private:
  void restore() {
    if (saved_ >= 0) {
      std::fflush(stderr);
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
      saved_ = -1;
      std::rewind(file_);
      char line[256] = {0};
      if (std::fgets(line, sizeof line, file_) != nullptr) {
        first_line_ = line;
        while (!first_line_.empty() && (first_line_.back() == '\n' || first_line_.back() == '\r'))
          first_line_.pop_back();
      }
    }
    if (file_ != nullptr) std::fclose(file_), file_ = nullptr;
  }

  std::FILE* file_ = nullptr;
  int saved_ = -1;
  std::string first_line_;
};

// A PNG's width and height are big-endian 32-bit words at bytes 16..23 (the
// IHDR chunk follows the 8-byte signature); other formats are left to
// OpenCV's own limit.
void check_png_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[24] = {0};
  if (!in.read(reinterpret_cast<char*>(head), sizeof head)) return;
  if (std::memcmp(head, "\x89PNG\r\n\x1a\n", 8) != 0) return;
  const auto word = [&](int at) {
    return static_cast<double>((uint32_t{head[at]} << 24) | (uint32_t{head[at + 1]} << 16) |
                               (uint32_t{head[at + 2]} << 8) | uint32_t{head[at + 3]});
  };
  const double w = word(16), h = word(20);
  if (w * h > kMaxImagePixels) {
    throw InputError(path, 0, "image",
                     "the PNG declares " + number_text(w) + " x " + number_text(h) +
                         " pixels, more than the limit of " + number_text(kMaxImagePixels));
  }
}

}  // namespace

cv::Mat read_image(const std::string& path) {
  if (check_input_file(path, kMaxImageFileBytes, "image") == 0)
    throw InputError(path, 0, "image", "the file is empty");
  check_png_size(path);
  cv::Mat image;
  CodecMessages messages;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  const std::string said = messages.first_line();
  if (image.empty()) {
    throw InputError(path, 0, "image",
                     "not an image that OpenCV can read (PNG, BMP, TIFF, ...)" +
                         (said.empty() ? std::string() : " [" + said + "]"));
  }
  return image;
}

void ImageWriteOptions::validate() const {
  if (png_compression < -1 || png_compression > 9) {
    throw InputError("", 0, "png_compression", "must be -1 (OpenCV's default) or a zlib level 0..9");
  }
}

void write_image_atomic(const std::string& path, const cv::Mat& image, const ImageWriteOptions& options) {
  AtomicFile file(path);
  write_image(file, image, options);
  file.commit();
}

void write_image(AtomicFile& file, const cv::Mat& image, const ImageWriteOptions& options) {
  options.validate();
  const std::string& path = file.path();
  std::vector<int> params;
  if (options.png_compression >= 0) params = {cv::IMWRITE_PNG_COMPRESSION, options.png_compression};
  bool ok = false;
  CodecMessages messages;
  try {
    ok = cv::imwrite(file.temp_path(), image, params);
  } catch (const cv::Exception&) {
    ok = false;
  }
  const std::string said = messages.first_line();
  if (!ok) {
    throw InputError(path, 0, options.field,
                     "cannot write an image under this name (use a .png name)" +
                         (said.empty() ? std::string() : " [" + said + "]"));
  }
  file.finish();
}

}  // namespace dome
