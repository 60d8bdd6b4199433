#pragma once
// Planar geometry shared by the simulation's units. World frame: x east,
// y north, metres; heading 0 = +x, counter-clockwise positive, radians.

#include <cmath>

namespace dome::sim {

struct Vec2 {
  double x = 0, y = 0;
};

struct Pose2 {
  double x = 0, y = 0, heading = 0;  // metres, metres, radians
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }

// Angle wrapped into (-pi, pi].
inline double wrap_angle(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

}  // namespace dome::sim
