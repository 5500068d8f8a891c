#pragma once
/// @file command.hpp
/// The Twist a wheeled backend drives for a Command (TurtlebotBullet, RosTwistPublisher): forward/backward =
/// +-linear_speed, turn_left/turn_right = +-angular_speed (a command's own non-zero linear/angular override them),
/// anything else (stop, sit_down, stand_up, turn_back) = zero; backends that know turn_back handle it themselves.
/// Header-only, so C++17 plugins (ROS 1) use it too.
#include <cmath>

#include "gf/types.hpp"

namespace gf {

struct Twist2 {
  double v = 0, w = 0;  ///< m/s, rad/s
};

inline Twist2 twist_of(const Command& c, double linear_speed, double angular_speed) {
  Twist2 t;
  if (c.action == "forward") t.v = c.linear != 0 ? std::abs(c.linear) : linear_speed;
  else if (c.action == "backward") t.v = -(c.linear != 0 ? std::abs(c.linear) : linear_speed);
  else if (c.action == "turn_left") t.w = c.angular != 0 ? std::abs(c.angular) : angular_speed;
  else if (c.action == "turn_right") t.w = -(c.angular != 0 ? std::abs(c.angular) : angular_speed);
  return t;
}

}  // namespace gf
