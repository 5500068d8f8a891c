#pragma once
// The words every simulated robot backend uses when its physics produced a non-finite state (TurtlebotBullet,
// NaoBullet): the robot is then marked failed. One place, so the backends, their logs and the tests agree.
#include <cstdio>
#include <string>

namespace gf::robots {

inline constexpr const char* kDivergedReason = "the simulation diverged (a non-finite pose or velocity)";

/// "the simulation diverged (...) by t T s: the robot is marked failed" (the run's error).
inline std::string diverged_error(double t) {
  char b[160];
  std::snprintf(b, sizeof b, "%s by t %.2f s: the robot is marked failed", kDivergedReason, t);
  return b;
}

}  // namespace gf::robots
