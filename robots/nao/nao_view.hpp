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
/// Top-down plot: the torso's path, every footprint (left blue, right red, numbered per walk), start and end.
bool write_footprint_plot(const std::string& path, const NaoRobot& robot, const std::string& title);

}  // namespace gf::robots::nao
