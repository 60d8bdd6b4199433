#pragma once
// What every harness of tests/fuzz shares (docs/FUZZING.md):
// - parse(f): runs a parser on one input; an InputError is the contract's
//   answer to bad input and is swallowed, anything else (another exception
//   type, a crash, a sanitizer report) escapes to libFuzzer as a finding;
// - InputFiles: a private folder under /tmp, for readers that take a path,
//   created once per process and rewritten for every input.
//
// A harness is one LLVMFuzzerTestOneInput of a few lines:
//   extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
//     static const dome::fuzz::InputFiles files;  // one folder per process
//     dome::fuzz::parse([&] { dome::read_lens_file(files.write("lens.json", data, size)); });
//     return 0;
//   }

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "projection/core/error.h"

namespace dome::fuzz {

template <class F>
void parse(F&& f) {
  try {
    f();
  } catch (const InputError&) {
    // Bad input, reported as the libraries promise.
  }
}

inline std::string_view text_of(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The part of `text` before the first line "%%" (all of it when there is
// none); `text` keeps what follows. For harnesses whose input is several
// files (a survey and its CSVs).
inline std::string_view next_part(std::string_view* text) {
  const size_t at = text->find("\n%%\n");
  const std::string_view part = text->substr(0, at);
  *text = at == std::string_view::npos ? std::string_view() : text->substr(at + 4);
  return part;
}

class InputFiles {
 public:
  InputFiles() {
    // mkdtemp, not a fixed name: libFuzzer's -jobs runs harnesses side by side.
    std::string pattern = (std::filesystem::temp_directory_path() / "dome-fuzz-XXXXXX").string();
    if (!mkdtemp(pattern.data())) {
      std::perror("dome fuzz: mkdtemp");
      std::abort();
    }
    folder_ = pattern;
  }
  ~InputFiles() {
    std::error_code ec;
    std::filesystem::remove_all(folder_, ec);
  }
  InputFiles(const InputFiles&) = delete;
  InputFiles& operator=(const InputFiles&) = delete;

  const std::string& folder() const { return folder_; }

  // Writes `bytes` to <folder>/<name> (truncating) and returns the path.
  std::string write(const std::string& name, std::string_view bytes) const {
    const std::string path = folder_ + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0) {
      std::perror(("dome fuzz: " + path).c_str());
      std::abort();
    }
    return path;
  }
  std::string write(const std::string& name, const uint8_t* data, size_t size) const {
    return write(name, text_of(data, size));
  }

 private:
  std::string folder_;
};

}  // namespace dome::fuzz
