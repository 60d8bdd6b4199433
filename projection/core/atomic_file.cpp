#include "projection/core/atomic_file.h"

#include <signal.h>
#include <sys/types.h>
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

std::string folder_of(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// The pid in a temporary's name ".<stem>.tmp-<pid>-<random><ext>", or 0 when
// `name` is not one.
pid_t temporary_owner(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return 0;
  const size_t at = name.rfind(".tmp-");
  if (at == std::string::npos || at == 0) return 0;
  size_t i = at + 5, digits = 0;
  long pid = 0;
  while (i < name.size() && name[i] >= '0' && name[i] <= '9' && digits < 10) pid = pid * 10 + (name[i++] - '0'), ++digits;
  if (digits == 0 || i >= name.size() || name[i] != '-') return 0;
  if (i + 1 >= name.size() || name[i + 1] < '0' || name[i + 1] > '9') return 0;
  return static_cast<pid_t>(pid);
}

}  // namespace

int sweep_stale_temporaries(const std::string& folder) {
  int removed = 0;
  std::error_code ec;
  std::filesystem::directory_iterator it(folder, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const pid_t owner = temporary_owner(name);
    if (owner <= 0 || owner == ::getpid()) continue;
    // ESRCH: no such process. EPERM means it runs under another user: keep.
    if (::kill(owner, 0) == 0 || errno != ESRCH) continue;
    std::error_code remove_ec;
    if (it->is_regular_file(remove_ec) && std::filesystem::remove(it->path(), remove_ec)) ++removed;
  }
  return removed;
}

AtomicFile::AtomicFile(std::string path, bool sweep_stale)
    : path_(std::move(path)), temp_path_(make_temp_path(path_)) {
  if (sweep_stale) sweep_stale_temporaries(folder_of(path_));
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
  finish();
  put_in_place();
}

void AtomicFile::finish() {
  if (!out_.is_open()) return;
  out_.flush();
  out_.close();  // sets failbit when the last buffer cannot be written
  if (!out_) throw InputError(path_, 0, "", "cannot write the file (is the disk full?)");
}

void AtomicFile::put_in_place() {
  std::error_code ec;
  const auto status = std::filesystem::status(path_, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    // rename() would replace a device (/dev/null) or a FIFO itself.
    throw InputError(path_, 0, "", "is not a regular file (a device, FIFO or folder): give the name of a file");
  }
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

AtomicFile& OutputSet::add(const std::string& path) {
  const std::string folder = folder_of(path);
  bool sweep = true;
  for (const std::string& f : swept_folders_) sweep = sweep && f != folder;
  if (sweep) swept_folders_.push_back(folder);
  files_.push_back(std::make_unique<AtomicFile>(path, sweep));
  return *files_.back();
}

void OutputSet::write(const std::string& path, const std::string& contents) {
  AtomicFile& file = add(path);
  file.stream() << contents;
  file.finish();  // closes it: a set of thousands of frames must not hold thousands of descriptors
}

void OutputSet::commit() {
  for (auto& file : files_) file->finish();
  for (auto& file : files_) file->put_in_place();
  files_.clear();
}

}  // namespace dome
