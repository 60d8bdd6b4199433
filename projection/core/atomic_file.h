#pragma once
// Output files appear whole or not at all: write to a temporary file in the
// same folder, then rename over the target (atomic on POSIX file systems).

#include <fstream>
#include <string>

namespace dome {

class AtomicFile {
 public:
  // Opens a temporary file beside `path`. The temporary keeps the target's
  // extension so that writers that choose a format by extension (cv::imwrite)
  // can write to temp_path() directly.
  explicit AtomicFile(std::string path);
  ~AtomicFile();  // removes the temporary unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& temp_path() const { return temp_path_; }
  const std::string& path() const { return path_; }

  // Flushes, closes and renames; throws InputError naming the path when the
  // data cannot be written (a full disk) or put in place (a folder there).
  void commit();

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes `contents` to `path` atomically.
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace dome
