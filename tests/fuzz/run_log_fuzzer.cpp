// read_run_log of a file holding the input.
#include "sim2d/run_log.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const dome::fuzz::InputFiles files;  // one folder per process
  dome::fuzz::parse([&] { dome::sim::read_run_log(files.write("run.csv", data, size)); });
  return 0;
}
