#pragma once
// Angle units. Everything inside the libraries is in radians; degrees and
// arc seconds appear only in files and flags (a theodolite reads to 10").

namespace dome {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = kPi / 2.0;
constexpr double kDeg = kPi / 180.0;       // one degree in radians
constexpr double kArcsec = kDeg / 3600.0;  // one arc second in radians

}  // namespace dome
