#pragma once
// The NAO's description (robots/nao/nao_v5.yaml, built in; another file can be given): links, joints, limits,
// colliders, masses and postures; forward kinematics and the centre of mass, in plain doubles (no Bullet), for the
// walking engine and the tests.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace gf::robots::nao {

using Vec3 = cv::Vec3d;
using Mat3 = cv::Matx33d;

Mat3 rot_x(double a);
Mat3 rot_y(double a);
Mat3 rot_z(double a);
/// Rotation by angle a about the unit axis u.
Mat3 rot_axis(const Vec3& u, double a);

struct Pose3 {
  Mat3 R = Mat3::eye();
  Vec3 p{0, 0, 0};
  Pose3 operator*(const Pose3& o) const { return {R * o.R, R * o.p + p}; }
  Vec3 operator*(const Vec3& v) const { return R * v + p; }
  Pose3 inverse() const { return {R.t(), -(R.t() * p)}; }
};

struct Shape {
  enum Kind { Box, Capsule, Sphere } kind = Sphere;
  Vec3 box{0, 0, 0};       ///< full extents
  double radius = 0.005;   ///< capsule and sphere
  double length = 0;       ///< capsule: distance between its end spheres' centres
  int axis = 2;            ///< capsule axis: 0 x, 1 y, 2 z
  Vec3 at{0, 0, 0};        ///< centre in the link's joint frame (= centre of mass)
  bool collide = true;
};

struct Link {
  std::string name, parent, joint, motor;
  int parent_index = -1;
  Vec3 origin{0, 0, 0}, axis{0, 0, 1};
  double lo = 0, hi = 0, effort = 0, velocity = 0, mass = 0;
  Shape shape;
  Vec3 inertia{0, 0, 0};  ///< diagonal, about the centre of mass
};

/// A malformed model: the message names the file, line and field.
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Model {
  std::string name, source;
  std::vector<Link> links;  ///< links[0] is the base (torso); parents come before children
  std::map<std::string, std::vector<double>> postures;  ///< name -> one angle per link (index 0 unused)
  /// Keyframe motions: name -> (posture, seconds to reach it) in order (`keyframes:` in the file).
  std::map<std::string, std::vector<std::pair<std::string, double>>> keyframes;
  /// Links that may touch the ground while sitting down, sitting and standing up (`seat:`); none by default.
  std::vector<std::string> seat;
  double total_mass() const;
  /// Link index of a joint name, -1 when unknown.
  int joint_index(const std::string& joint) const;
  int link_index(const std::string& link) const;
  /// Joint angles of a posture (throws ModelError when unknown).
  std::vector<double> posture(const std::string& name) const;
};

/// Parses a model; `label` names the file in errors.
Model parse_model(const std::string& yaml, const std::string& label);
/// The built-in NAO V5 model (robots/nao/nao_v5.yaml, compiled in).
const Model& builtin_model();
const std::string& builtin_model_yaml();
/// The built-in model, or the file at `path` when it is not empty.
Model load_model(const std::string& path);

/// Link joint frames in the base frame for joint angles q (one per link; q[0] unused).
std::vector<Pose3> forward_kinematics(const Model& m, const std::vector<double>& q, const Pose3& base = {});
/// Centre of mass for joint angles q, with the base (torso joint frame) at `base`.
Vec3 centre_of_mass(const Model& m, const std::vector<double>& q, const Pose3& base = {});

}  // namespace gf::robots::nao
