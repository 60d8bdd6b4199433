// read_lens_file of a file holding the input.
#include "calib/lens_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const dome::fuzz::InputFiles files;  // one folder per process
  dome::fuzz::parse([&] { dome::read_lens_file(files.write("lens.json", data, size)); });
  return 0;
}
