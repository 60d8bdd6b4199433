#include "projection/core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "projection/core/error.h"

namespace dome {
namespace {

std::string make_temp_path(const std::string& path) {
  // pid + a random word: unique across processes and across threads.
  std::random_device entropy;
  const std::filesystem::path p(path);
  const std::string name = "." + p.stem().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                           std::to_string(entropy()) + p.extension().string();
  return (p.parent_path() / name).string();
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), temp_path_(make_temp_path(path_)) {
  out_.open(temp_path_, std::ios::binary | std::ios::trunc);
  if (!out_)
    throw InputError(path_, 0, "", "cannot create the file (does the folder exist and is it writable?)");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_path_.c_str());
  }
}

// Failures here are the disk's or the path's, reported like bad input (exit
// 2, one line naming the file); the temporary is removed by the destructor.
void AtomicFile::commit() {
  out_.flush();
  out_.close();  // sets failbit when the last buffer cannot be written
  if (!out_) throw InputError(path_, 0, "", "cannot write the file (is the disk full?)");
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    throw InputError(path_, 0, "",
                     std::string("cannot put the finished file in place: ") + std::strerror(errno));
  }
  committed_ = true;
}

void write_file_atomic(const std::string& path, const std::string& contents) {
  AtomicFile file(path);
  file.stream() << contents;
  file.commit();
}

}  // namespace dome
