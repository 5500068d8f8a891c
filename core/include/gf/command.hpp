#pragma once
/// @file command.hpp
/// The Twist a wheeled backend drives for a Command (TurtlebotBullet, RosTwistPublisher): forward/backward =
/// +-linear_speed, turn_left/turn_right = +-angular_speed (a command's own non-zero linear/angular override them,
/// never past the robot's TwistLimits),
/// anything else (stop, sit_down, stand_up, turn_back) = zero; backends that know turn_back handle it themselves.
/// Header-only, so C++17 plugins (ROS 1) use it too.
#include <cmath>

#include "gf/types.hpp"

namespace gf {

struct Twist2 {
  double v = 0, w = 0;  ///< m/s, rad/s
};

/// The robot's own limits: no command gets past them (a command's own linear/angular is clamped; NaN = stop).
struct TwistLimits {
  double max_linear = 0.7, max_angular = 3.14159265358979;  ///< m/s, rad/s (the Kobuki datasheet)
};

inline Twist2 twist_of(const Command& c, double linear_speed, double angular_speed, const TwistLimits& lim = {}) {
  const auto speed = [](double own, double dflt, double cap) {
    const double s = own != 0 ? std::abs(own) : dflt;
    return std::isfinite(s) ? std::fmin(s, cap) : 0.0;
  };
  Twist2 t;
  if (c.action == "forward") t.v = speed(c.linear, linear_speed, lim.max_linear);
  else if (c.action == "backward") t.v = -speed(c.linear, linear_speed, lim.max_linear);
  else if (c.action == "turn_left") t.w = speed(c.angular, angular_speed, lim.max_angular);
  else if (c.action == "turn_right") t.w = -speed(c.angular, angular_speed, lim.max_angular);
  return t;
}

}  // namespace gf
