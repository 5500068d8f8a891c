#pragma once
// An offscreen renderer for the simulated robots: no GPU, no display. Boxes, capsules, spheres and cylinders are
// turned into triangles, shaded (Lambert, one light), depth-sorted and filled with OpenCV; the ground is a metre
// grid with the primitives' shadows. A perspective camera looks at a target from a distance, an azimuth and an
// elevation. Used by NaoBullet and TurtlebotBullet for their robot videos.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace gf::robots {

struct Primitive {
  enum Kind { Box, Capsule, Sphere, Cylinder } kind = Box;
  cv::Matx33d R = cv::Matx33d::eye();  ///< orientation in the world
  cv::Vec3d p{0, 0, 0};                ///< centre in the world
  cv::Vec3d size{0.1, 0.1, 0.1};       ///< box: full extents; capsule/cylinder: (radius, length, axis 0|1|2); sphere: (radius)
  cv::Scalar color{180, 180, 180};     ///< BGR
};

struct Camera {
  cv::Vec3d target{0, 0, 0.2};
  double distance = 1.2, azimuth = -2.3, elevation = 0.35;  ///< m, rad (azimuth from +x, counter-clockwise)
  double fov = 0.9;                                         ///< vertical field of view (rad)
};

struct SceneStyle {
  cv::Scalar sky{236, 226, 214}, ground{214, 218, 208}, grid{170, 176, 166};
  double grid_step = 0.25;  ///< m
  double grid_extent = 4;   ///< m from the camera's target
  bool shadows = true;
};

/// Renders the primitives into `img` (its size is kept; CV_8UC3).
void render_scene(cv::Mat& img, const std::vector<Primitive>& prims, const Camera& cam, const SceneStyle& style = {});

/// Lines of text in a box at the top left (for the motion, phase and counters).
void draw_caption(cv::Mat& img, const std::vector<std::string>& lines);

}  // namespace gf::robots
