#pragma once
// The checks of an options struct's validate() (as Ceres's
// Options::IsValid): each throws InputError("", 0, field, message) naming the
// field, never a file or a flag (apps/ names the flag, a file reader the
// file and line). NaN fails every check.

#include <string>

namespace dome {

[[noreturn]] void reject(const char* field, const std::string& message);

void require_positive(double value, const char* field);                  // finite, > 0
void require_non_negative(double value, const char* field);              // finite, >= 0
void require_in(double value, double lo, double hi, const char* field);  // in [lo, hi]
void require_at_least(long value, long lo, const char* field);           // integers: >= lo

}  // namespace dome
