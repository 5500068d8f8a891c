#include "nao_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace gf::robots::nao {

extern const char* const kBuiltinNaoYaml;  // nao_v5_yaml.cpp, generated from robots/nao/nao_v5.yaml

Mat3 rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {1, 0, 0, 0, c, -s, 0, s, c};
}
Mat3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}
Mat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}
Mat3 rot_axis(const Vec3& u, double a) {
  const double c = std::cos(a), s = std::sin(a), t = 1 - c, x = u[0], y = u[1], z = u[2];
  return {t * x * x + c, t * x * y - s * z, t * x * z + s * y,  //
          t * x * y + s * z, t * y * y + c, t * y * z - s * x,  //
          t * x * z - s * y, t * y * z + s * x, t * z * z + c};
}

namespace {

[[noreturn]] void fail(const std::string& label, const YAML::Node& n, const std::string& field, const std::string& what) {
  const auto m = n.Mark();
  std::string where = label;
  if (m.line >= 0) where += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  throw ModelError(where + ": " + field + ": " + what);
}

double number(const std::string& label, const YAML::Node& n, const std::string& field) {
  if (!n || !n.IsScalar()) fail(label, n, field, "expected a number");
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) fail(label, n, field, "must be finite");
    return v;
  } catch (const YAML::Exception&) {
    fail(label, n, field, "expected a number, got '" + n.Scalar() + "'");
  }
}

Vec3 vec3(const std::string& label, const YAML::Node& n, const std::string& field) {
  if (!n || !n.IsSequence() || n.size() != 3) fail(label, n, field, "expected [x, y, z]");
  return {number(label, n[0], field), number(label, n[1], field), number(label, n[2], field)};
}

Vec3 solid_inertia(const Shape& s, double m) {
  switch (s.kind) {
    case Shape::Box: {
      const Vec3& d = s.box;
      return {m / 12 * (d[1] * d[1] + d[2] * d[2]), m / 12 * (d[0] * d[0] + d[2] * d[2]), m / 12 * (d[0] * d[0] + d[1] * d[1])};
    }
    case Shape::Capsule: {
      // A cylinder of the capsule's total length: close enough, and always positive definite.
      const double r = s.radius, h = s.length + 2 * r;
      const double along = m * r * r / 2, across = m * (3 * r * r + h * h) / 12;
      Vec3 I{across, across, across};
      I[s.axis] = along;
      return I;
    }
    case Shape::Sphere: {
      const double i = 0.4 * m * s.radius * s.radius;
      return {i, i, i};
    }
  }
  return {};
}

Shape parse_shape(const std::string& label, const YAML::Node& n, const std::string& field) {
  if (!n || !n.IsMap()) fail(label, n, field, "expected {box: [x, y, z]} or {capsule: [radius, length], axis: x|y|z} or {sphere: radius}");
  Shape s;
  if (n["box"]) {
    s.kind = Shape::Box;
    s.box = vec3(label, n["box"], field + ".box");
    if (s.box[0] <= 0 || s.box[1] <= 0 || s.box[2] <= 0) fail(label, n["box"], field + ".box", "extents must be > 0");
  } else if (n["capsule"]) {
    s.kind = Shape::Capsule;
    const YAML::Node c = n["capsule"];
    if (!c.IsSequence() || c.size() != 2) fail(label, c, field + ".capsule", "expected [radius, length]");
    s.radius = number(label, c[0], field + ".capsule");
    s.length = number(label, c[1], field + ".capsule");
    if (s.radius <= 0 || s.length < 0) fail(label, c, field + ".capsule", "radius must be > 0 and length >= 0");
    const std::string ax = n["axis"] ? n["axis"].Scalar() : "z";
    if (ax == "x") s.axis = 0;
    else if (ax == "y") s.axis = 1;
    else if (ax == "z") s.axis = 2;
    else fail(label, n["axis"], field + ".axis", "expected x, y or z, got '" + ax + "'");
  } else if (n["sphere"]) {
    s.kind = Shape::Sphere;
    s.radius = number(label, n["sphere"], field + ".sphere");
    if (s.radius <= 0) fail(label, n["sphere"], field + ".sphere", "radius must be > 0");
  } else {
    fail(label, n, field, "needs one of box, capsule, sphere");
  }
  if (n["at"]) s.at = vec3(label, n["at"], field + ".at");
  if (n["collide"]) s.collide = n["collide"].as<bool>();
  return s;
}

}  // namespace

double Model::total_mass() const {
  double m = 0;
  for (const auto& l : links) m += l.mass;
  return m;
}

int Model::joint_index(const std::string& joint) const {
  for (std::size_t i = 1; i < links.size(); ++i)
    if (links[i].joint == joint) return static_cast<int>(i);
  return -1;
}

int Model::link_index(const std::string& link) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link) return static_cast<int>(i);
  return -1;
}

std::vector<double> Model::posture(const std::string& name) const {
  auto it = postures.find(name);
  if (it == postures.end()) throw ModelError(source + ": no posture '" + name + "'");
  return it->second;
}

Model parse_model(const std::string& yaml, const std::string& label) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ModelError(label + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  Model m;
  m.source = label;
  if (!root.IsMap()) throw ModelError(label + ": expected a map with `links`");
  m.name = root["name"] ? root["name"].Scalar() : "robot";
  const YAML::Node links = root["links"];
  if (!links || !links.IsSequence() || links.size() == 0) fail(label, root, "links", "expected a list of links");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const YAML::Node n = links[i];
    const std::string f = "links[" + std::to_string(i) + "]";
    Link l;
    if (!n["name"]) fail(label, n, f + ".name", "missing");
    l.name = n["name"].Scalar();
    if (m.link_index(l.name) >= 0) fail(label, n["name"], f + ".name", "duplicate link '" + l.name + "'");
    l.mass = number(label, n["mass"], f + ".mass");
    if (l.mass <= 0) fail(label, n["mass"], f + ".mass", "must be > 0");
    l.shape = parse_shape(label, n["shape"], f + ".shape");
    l.inertia = solid_inertia(l.shape, l.mass);
    if (i == 0) {
      if (n["parent"] || n["joint"]) fail(label, n, f, "the first link is the base: no parent, no joint");
      m.links.push_back(l);
      continue;
    }
    if (!n["parent"]) fail(label, n, f + ".parent", "missing");
    l.parent = n["parent"].Scalar();
    l.parent_index = m.link_index(l.parent);
    if (l.parent_index < 0) fail(label, n["parent"], f + ".parent", "unknown link '" + l.parent + "' (parents come first)");
    const YAML::Node j = n["joint"];
    if (!j || !j.IsMap()) fail(label, n, f + ".joint", "missing");
    if (!j["name"]) fail(label, j, f + ".joint.name", "missing");
    l.joint = j["name"].Scalar();
    if (m.joint_index(l.joint) >= 0) fail(label, j["name"], f + ".joint.name", "duplicate joint '" + l.joint + "'");
    l.origin = vec3(label, j["at"], f + ".joint.at");
    l.axis = vec3(label, j["axis"], f + ".joint.axis");
    const double len = cv::norm(l.axis);
    if (len < 1e-9) fail(label, j["axis"], f + ".joint.axis", "must not be zero");
    l.axis /= len;
    const YAML::Node lim = j["limits"];
    if (!lim || !lim.IsSequence() || lim.size() != 2) fail(label, lim ? lim : j, f + ".joint.limits", "expected [lower, upper]");
    l.lo = number(label, lim[0], f + ".joint.limits");
    l.hi = number(label, lim[1], f + ".joint.limits");
    if (l.lo >= l.hi) fail(label, lim, f + ".joint.limits", "lower must be < upper");
    l.effort = number(label, j["effort"], f + ".joint.effort");
    l.velocity = number(label, j["velocity"], f + ".joint.velocity");
    if (l.effort <= 0 || l.velocity <= 0) fail(label, j, f + ".joint", "effort and velocity must be > 0");
    l.motor = j["motor"] ? j["motor"].Scalar() : l.joint;
    m.links.push_back(l);
  }
  // Postures: a joint name without its L/R prefix applies to both sides; the right side's rolls and yaws
  // (but not HipYawPitch) are mirrored.
  if (const YAML::Node ps = root["postures"]) {
    for (const auto& kv : ps) {
      const std::string pname = kv.first.Scalar();
      // Joints not named sit at 0, or at the limit nearest to 0.
      std::vector<double> q(m.links.size(), 0.0);
      for (std::size_t i = 1; i < m.links.size(); ++i) q[i] = std::clamp(0.0, m.links[i].lo, m.links[i].hi);
      for (const auto& jv : kv.second) {
        const std::string jn = jv.first.Scalar();
        const double v = number(label, jv.second, "postures." + pname + "." + jn);
        bool found = false;
        for (std::size_t i = 1; i < m.links.size(); ++i) {
          const std::string& name = m.links[i].joint;
          const bool exact = name == jn;
          const bool sided = name.size() == jn.size() + 1 && (name[0] == 'L' || name[0] == 'R') && name.substr(1) == jn;
          if (!exact && !sided) continue;
          const bool mirror = sided && name[0] == 'R' && jn != "HipYawPitch" &&
                              (jn.find("Roll") != std::string::npos || jn.find("Yaw") != std::string::npos);
          q[i] = mirror ? -v : v;
          found = true;
        }
        if (!found) fail(label, jv.first, "postures." + pname, "unknown joint '" + jn + "'");
      }
      for (std::size_t i = 1; i < m.links.size(); ++i)
        if (q[i] < m.links[i].lo - 1e-9 || q[i] > m.links[i].hi + 1e-9)
          fail(label, kv.second, "postures." + pname, m.links[i].joint + " " + std::to_string(q[i]) + " is outside its limits");
      m.postures[pname] = q;
    }
  }
  // Keyframe motions: name: [[posture, seconds], ...]; every posture must exist.
  if (const YAML::Node ks = root["keyframes"]) {
    for (const auto& kv : ks) {
      const std::string kname = kv.first.Scalar();
      const std::string f = "keyframes." + kname;
      if (!kv.second.IsSequence() || kv.second.size() == 0) fail(label, kv.second, f, "expected [[posture, seconds], ...]");
      auto& seq = m.keyframes[kname];
      for (const auto& item : kv.second) {
        if (!item.IsSequence() || item.size() != 2) fail(label, item, f, "expected [posture, seconds]");
        const std::string posture = item[0].Scalar();
        if (!m.postures.count(posture)) fail(label, item[0], f, "unknown posture '" + posture + "'");
        const double secs = number(label, item[1], f);
        if (secs <= 0 || secs > 60) fail(label, item[1], f, "seconds must be in (0, 60]");
        seq.emplace_back(posture, secs);
      }
    }
  }
  if (const YAML::Node seat = root["seat"]) {
    if (!seat.IsSequence()) fail(label, seat, "seat", "expected a list of link names");
    for (const auto& l : seat) {
      if (m.link_index(l.Scalar()) < 0) fail(label, l, "seat", "unknown link '" + l.Scalar() + "'");
      m.seat.push_back(l.Scalar());
    }
  }
  return m;
}

const std::string& builtin_model_yaml() {
  static const std::string s(kBuiltinNaoYaml);
  return s;
}

const Model& builtin_model() {
  static const Model m = parse_model(builtin_model_yaml(), "robots/nao/nao_v5.yaml (built in)");
  return m;
}

Model load_model(const std::string& path) {
  if (path.empty()) return builtin_model();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot read the robot model");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (ss.str().size() > (1u << 20)) throw ModelError(path + ": larger than 1 MiB, not a robot model");
  return parse_model(ss.str(), path);
}

std::vector<Pose3> forward_kinematics(const Model& m, const std::vector<double>& q, const Pose3& base) {
  std::vector<Pose3> out(m.links.size());
  out[0] = base;
  for (std::size_t i = 1; i < m.links.size(); ++i) {
    const Link& l = m.links[i];
    const Pose3& parent = out[static_cast<std::size_t>(l.parent_index)];
    out[i] = parent * Pose3{rot_axis(l.axis, q[i]), l.origin};
  }
  return out;
}

Vec3 centre_of_mass(const Model& m, const std::vector<double>& q, const Pose3& base) {
  const auto fk = forward_kinematics(m, q, base);
  Vec3 c{0, 0, 0};
  double total = 0;
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    c += m.links[i].mass * (fk[i] * m.links[i].shape.at);
    total += m.links[i].mass;
  }
  return c * (1.0 / total);
}

}  // namespace gf::robots::nao
