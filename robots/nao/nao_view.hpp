#pragma once
// Seeing the simulated NAO: its colliders as primitives for the offscreen renderer (scene_render.hpp), a camera
// that follows it, one captioned frame, and a top-down footprint plot of its walks.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "nao_motion.hpp"
#include "scene_render.hpp"

namespace gf::robots::nao {

std::vector<Primitive> primitives_of(const NaoSim& sim);
/// A camera at the robot's front-left, looking at its torso.
Camera follow_camera(const NaoStatus& s);
/// One frame: the robot, the grid, and a caption (motion, phase, steps, time).
cv::Mat render_frame(const NaoRobot& robot, const cv::Size& size, const Camera& cam);
/// Where an ideal robot would be after each command of `robot.records()` (walks as the engine plans them: n steps
/// (capped at max_steps) advance (n - 1) x step_length, backward 0.6 x that; turns: 90 or 180 degrees; sit/stand:
/// in place), starting where the first began. `command` is the
/// 1-based number of the command in the plot's list (-1 for the start).
struct CommandedPose {
  double x = 0, y = 0, heading = 0;
  int command = -1;
};
std::vector<CommandedPose> commanded_poses(const NaoRobot& robot);

/// Top-down plot with axes in metres and a legend: the torso's path, every footprint (left blue, right red,
/// numbered per motion), the commanded path, a numbered marker where each command began with the list of
/// commands, the end pose. False when the file cannot be written; throws media::MediaUnavailable when the image
/// module cannot be loaded (gf/media.hpp).
bool write_footprint_plot(const std::string& path, const NaoRobot& robot, const std::string& title);

}  // namespace gf::robots::nao
