// read_chair_file of a file holding the input.
#include "sim2d/chair_params.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const dome::fuzz::InputFiles files;  // one folder per process
  dome::fuzz::parse([&] { dome::sim::read_chair_file(files.write("chair.json", data, size)); });
  return 0;
}
