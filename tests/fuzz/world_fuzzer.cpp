// read_world_file of a file holding the input.
#include "sim2d/world.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const dome::fuzz::InputFiles files;  // one folder per process
  dome::fuzz::parse([&] { dome::sim::read_world_file(files.write("world.json", data, size)); });
  return 0;
}
