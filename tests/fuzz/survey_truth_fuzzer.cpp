// read_survey_truth of a file holding the input.
#include "calib/survey_truth.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const dome::fuzz::InputFiles files;  // one folder per process
  dome::fuzz::parse([&] { dome::read_survey_truth(files.write("truth.json", data, size)); });
  return 0;
}
