// read_dome_profile of a file holding the input.
#include "projection/dome_profile.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const dome::fuzz::InputFiles files;  // one folder per process
  dome::fuzz::parse([&] { dome::read_dome_profile(files.write("dome.json", data, size)); });
  return 0;
}
