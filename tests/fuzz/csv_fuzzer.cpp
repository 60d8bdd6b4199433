// CsvFile::parse and its cell accessors; the first byte's low bit chooses
// drop_cut_last_line (how run logs are read).
#include "projection/core/csv.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool drop_cut = data[0] & 1;
  dome::fuzz::parse([&] {
    const dome::CsvFile csv =
        dome::CsvFile::parse(std::string(dome::fuzz::text_of(data + 1, size - 1)), "f.csv", drop_cut);
    for (const dome::CsvRecord& r : csv.records())
      for (size_t c = 0; c < r.cells.size(); ++c) {
        csv.text(r, c);
        dome::fuzz::parse([&] { csv.number(r, c); });
      }
    dome::fuzz::parse([&] { csv.column("t"); });
  });
  return 0;
}
