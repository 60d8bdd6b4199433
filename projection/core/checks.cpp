#include "projection/core/checks.h"

#include <cmath>

#include "projection/core/error.h"
#include "projection/core/text.h"

namespace dome {

void reject(const char* field, const std::string& message) { throw InputError("", 0, field, message); }

void require_positive(double value, const char* field) {
  if (!(value > 0) || !std::isfinite(value)) reject(field, "must be positive, got " + number_text(value));
}

void require_non_negative(double value, const char* field) {
  if (!(value >= 0) || !std::isfinite(value))
    reject(field, "must not be negative, got " + number_text(value));
}

void require_in(double value, double lo, double hi, const char* field) {
  if (!(value >= lo && value <= hi)) {
    reject(field,
           "must lie in [" + number_text(lo) + ", " + number_text(hi) + "], got " + number_text(value));
  }
}

void require_at_least(long value, long lo, const char* field) {
  if (value < lo) reject(field, "must be at least " + std::to_string(lo) + ", got " + std::to_string(value));
}

}  // namespace dome
