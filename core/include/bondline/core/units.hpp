#pragma once
// SI units throughout: metres, kilograms, seconds, radians, newtons, joules.
// Degrees appear only at the edges (configuration keys ending in _deg, CLI flags).

namespace bondline {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kStandardGravity = 9.80665;  // m/s^2

constexpr double degreesToRadians(double degrees) { return degrees * kPi / 180.0; }
constexpr double radiansToDegrees(double radians) { return radians * 180.0 / kPi; }

}  // namespace bondline
