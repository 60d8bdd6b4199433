// read_corner_csv of a file holding the input.
#include "optimise/size_distance.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const dome::fuzz::InputFiles files;  // one folder per process
  dome::fuzz::parse([&] { dome::read_corner_csv(files.write("corners.csv", data, size)); });
  return 0;
}
