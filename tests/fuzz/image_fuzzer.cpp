// read_image of any bytes, then load_cube_faces of a folder holding them as
// its front face (the size and depth checks behind the decoder).
#include "projection/cube_faces.h"
#include "projection/image_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const dome::fuzz::InputFiles files;  // one folder per process
  const std::string path = files.write("front.png", data, size);
  dome::fuzz::parse([&] {
    dome::read_image(path);
    dome::load_cube_faces(files.folder());
  });
  return 0;
}
