#pragma once
// Text in and out: whole files, numbers parsed strictly, numbers printed in
// their shortest round-trip form, comma-separated lists.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace dome {

// `text` without leading spaces and tabs, and trailing spaces, tabs and '\r'.
std::string_view trim(std::string_view text);

// Text inputs are small (the largest, a run log of a long drive, is tens of
// megabytes); a bigger file is refused before it is read rather than after
// it has filled the memory.
constexpr size_t kMaxTextFileBytes = size_t{1} << 30;

// The size of `path` after checking that it is a regular file no larger than
// `max_bytes`: throws InputError(path, 0, field, ...) for a missing file, a
// folder, a FIFO or device (reading one would block forever) or a file too
// large.
size_t check_input_file(const std::string& path, size_t max_bytes, const std::string& field = "");

// The whole file, checked by check_input_file first; throws
// InputError(path, 0, "", "cannot open the file ...").
std::string read_text_file(const std::string& path, size_t max_bytes = kMaxTextFileBytes);

// Parses a finite number from the whole of `text` (surrounding spaces and a
// leading '+' allowed). Returns false for anything else, NaN and infinity
// included.
bool parse_finite_double(std::string_view text, double* value);

// Appends `value` in the shortest form that reads back exactly (std::to_chars):
// fast enough for the millions of values a table holds.
void append_number(std::string* out, double value);
std::string number_text(double value);

// "0,0.1,0.2" -> {0, 0.1, 0.2}. Throws InputError("", 0, field, "expected
// <what>, got '<text>'") for an empty list, an empty item or an item that is
// not a finite number; when `count` >= 0 the list must have exactly that
// many items. `what` defaults to "<count> numbers separated by ','".
std::vector<double> parse_number_list(const std::string& text, const std::string& field, int count = -1,
                                      const std::string& what = "", char separator = ',');

// `text` as one printable line: control characters (a newline in a value)
// become "\n", "\t" or "\xHH", and bytes that are not part of valid UTF-8 (a
// file name in another encoding) become "\xHH"; valid UTF-8 passes unchanged.
std::string printable_line(std::string_view text);

// "front,left" -> {"front", "left"}: items trimmed, empty items kept.
std::vector<std::string> split_list(std::string_view text, char separator = ',');

}  // namespace dome
