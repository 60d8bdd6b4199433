// read_warp_mesh of a file holding the input.
#include "projection/warp_mesh.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const dome::fuzz::InputFiles files;  // one folder per process
  dome::fuzz::parse([&] { dome::read_warp_mesh(files.write("mesh.txt", data, size)); });
  return 0;
}
