#pragma once
// Text in and out: whole files, numbers parsed strictly, numbers printed in
// their shortest round-trip form, comma-separated lists.

#include <string>
#include <string_view>
#include <vector>

namespace dome {

// `text` without leading spaces and tabs, and trailing spaces, tabs and '\r'.
std::string_view trim(std::string_view text);

// The whole file; throws InputError(path, 0, "", "cannot open the file ...").
std::string read_text_file(const std::string& path);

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

// "front,left" -> {"front", "left"}: items trimmed, empty items kept.
std::vector<std::string> split_list(std::string_view text, char separator = ',');

}  // namespace dome
