#include "projection/sweet_spot.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "projection/core/error.h"
#include "projection/core/text.h"

namespace dome {

void SweetSpotSettings::validate(const std::string& file, const std::string& field) const {
  const double v[4] = {ey, ez, ly, lz};
  const char* names[4] = {"EY", "EZ", "LY", "LZ"};
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(v[i]))
      throw InputError(file, 0, field, std::string(names[i]) + " must be a finite number");
  }
  // On or outside the sphere the construction of SPEC §3 has no meaning
  // (the eye's ray would not meet the screen in front of it).
  if (eye().norm() >= 1.0) {
    throw InputError(file, 0, field,
                     "the eye (0, EY, EZ) must lie inside the dome: |E| = " + std::to_string(eye().norm()) +
                         " >= 1 (settings are in dome radii)");
  }
  if (lens().norm() >= 1.0) {
    throw InputError(file, 0, field,
                     "the lens (0, LY, LZ) must lie inside the dome: |L| = " + std::to_string(lens().norm()) +
                         " >= 1 (settings are in dome radii)");
  }
}

SweetSpotSettings SweetSpotSettings::parse(const std::string& text, const std::string& field) {
  const std::vector<double> v = parse_number_list(text, field, 4, "four finite numbers EY,EZ,LY,LZ");
  const SweetSpotSettings s{v[0], v[1], v[2], v[3]};
  s.validate("", field);
  return s;
}

namespace {

// The fewest significant digits that read back as exactly `v` (0.4, not
// 0.40000000000000002): settings are names of frames and files.
std::string shortest(double v) {
  char buf[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace

std::string SweetSpotSettings::to_string() const {
  return shortest(ey) + "," + shortest(ez) + "," + shortest(ly) + "," + shortest(lz);
}

SweetSpotMap::SweetSpotMap(const FrameGeometry& frame, const SweetSpotSettings& settings)
    : frame_(frame), settings_(settings), eye_(settings.eye()), lens_(settings.lens()) {
  frame_.validate();
  settings_.validate();
}

}  // namespace dome
