#include "scene_render.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace gf::robots {

namespace {

using V3 = cv::Vec3d;
struct Tri {
  std::array<V3, 3> v;
  cv::Scalar color;
};

void add_quad(std::vector<Tri>& out, const V3& a, const V3& b, const V3& c, const V3& d, const cv::Scalar& col) {
  out.push_back({{a, b, c}, col});
  out.push_back({{a, c, d}, col});
}

// Triangles of one primitive in the world, wound counter-clockwise seen from outside.
void tessellate(const Primitive& p, std::vector<Tri>& out) {
  auto W = [&](const V3& v) { return p.R * v + p.p; };
  if (p.kind == Primitive::Box) {
    const V3 h = p.size * 0.5;
    V3 c[8];
    for (int i = 0; i < 8; ++i) c[i] = W(V3((i & 1) ? h[0] : -h[0], (i & 2) ? h[1] : -h[1], (i & 4) ? h[2] : -h[2]));
    add_quad(out, c[0], c[2], c[3], c[1], p.color);  // -z
    add_quad(out, c[4], c[5], c[7], c[6], p.color);  // +z
    add_quad(out, c[0], c[1], c[5], c[4], p.color);  // -y
    add_quad(out, c[2], c[6], c[7], c[3], p.color);  // +y
    add_quad(out, c[0], c[4], c[6], c[2], p.color);  // -x
    add_quad(out, c[1], c[3], c[7], c[5], p.color);  // +x
    return;
  }
  // Round shapes: rings along a local axis (z after the permutation below).
  const int seg = 12;
  const double r = p.size[0];
  const double len = p.kind == Primitive::Sphere ? 0 : p.size[1];
  const int axis = p.kind == Primitive::Sphere ? 2 : static_cast<int>(p.size[2]);
  auto local = [&](double x, double y, double z) {  // z along the shape's axis
    V3 v;
    v[axis] = z;
    v[(axis + 1) % 3] = x;
    v[(axis + 2) % 3] = y;
    return W(v);
  };
  std::vector<std::pair<double, double>> rings;  // (radius, z)
  if (p.kind == Primitive::Cylinder) {
    rings = {{0, -len / 2}, {r, -len / 2}, {r, len / 2}, {0, len / 2}};
  } else {
    const int cap = 4;
    for (int i = 0; i <= cap; ++i) {
      const double a = -M_PI / 2 + M_PI / 2 * i / cap;
      rings.push_back({r * std::cos(a), -len / 2 + r * std::sin(a)});
    }
    for (int i = 0; i <= cap; ++i) {
      const double a = M_PI / 2 * i / cap;
      rings.push_back({r * std::cos(a), len / 2 + r * std::sin(a)});
    }
  }
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
    const auto [r0, z0] = rings[k];
    const auto [r1, z1] = rings[k + 1];
    if (r0 < 1e-12 && r1 < 1e-12) continue;
    for (int i = 0; i < seg; ++i) {
      const double a0 = 2 * M_PI * i / seg, a1 = 2 * M_PI * (i + 1) / seg;
      const V3 p00 = local(r0 * std::cos(a0), r0 * std::sin(a0), z0), p01 = local(r0 * std::cos(a1), r0 * std::sin(a1), z0);
      const V3 p10 = local(r1 * std::cos(a0), r1 * std::sin(a0), z1), p11 = local(r1 * std::cos(a1), r1 * std::sin(a1), z1);
      if (r0 > 1e-12) out.push_back({{p00, p01, p11}, p.color});
      if (r1 > 1e-12) out.push_back({{p00, p11, p10}, p.color});
    }
  }
}

struct View {
  V3 eye, fwd, right, up;
  double f, cx, cy;
  bool project(const V3& w, cv::Point2d& px, double& depth) const {
    const V3 d = w - eye;
    depth = d.dot(fwd);
    if (depth < 0.02) return false;
    px = {cx + f * d.dot(right) / depth, cy - f * d.dot(up) / depth};
    return true;
  }
};

View make_view(const Camera& cam, const cv::Size& size) {
  View v;
  const V3 dir(std::cos(cam.elevation) * std::cos(cam.azimuth), std::cos(cam.elevation) * std::sin(cam.azimuth), std::sin(cam.elevation));
  v.eye = cam.target + dir * cam.distance;
  v.fwd = -dir;
  v.right = v.fwd.cross(V3(0, 0, 1));
  v.right *= 1.0 / std::max(1e-9, cv::norm(v.right));
  v.up = v.right.cross(v.fwd);
  v.f = size.height / 2.0 / std::tan(cam.fov / 2);
  v.cx = size.width / 2.0;
  v.cy = size.height / 2.0;
  return v;
}

// A ground segment, clipped to the part in front of the camera.
void ground_line(cv::Mat& img, const View& v, V3 a, V3 b, const cv::Scalar& col) {
  const double da = (a - v.eye).dot(v.fwd), db = (b - v.eye).dot(v.fwd), near = 0.05;
  if (da < near && db < near) return;
  if (da < near) a = a + (b - a) * ((near - da) / (db - da));
  if (db < near) b = b + (a - b) * ((near - db) / (da - db));
  cv::Point2d pa, pb;
  double z;
  if (!v.project(a, pa, z) || !v.project(b, pb, z)) return;
  cv::line(img, cv::Point(cvRound(pa.x * 16), cvRound(pa.y * 16)), cv::Point(cvRound(pb.x * 16), cvRound(pb.y * 16)), col, 1,
           cv::LINE_AA, 4);
}

}  // namespace

void render_scene(cv::Mat& img, const std::vector<Primitive>& prims, const Camera& cam, const SceneStyle& style) {
  if (img.empty()) img.create(480, 640, CV_8UC3);
  const View v = make_view(cam, img.size());
  // Sky above the horizon, ground below it.
  img.setTo(style.sky);
  {
    const double horizon_y = v.cy - v.f * std::tan(cam.elevation);
    const int hy = std::clamp(static_cast<int>(std::lround(horizon_y)), 0, img.rows);
    img.rowRange(hy, img.rows).setTo(style.ground);
  }
  const double gx = std::round(cam.target[0] / style.grid_step) * style.grid_step;
  const double gy = std::round(cam.target[1] / style.grid_step) * style.grid_step;
  const double e = style.grid_extent;
  for (double d = -e; d <= e + 1e-9; d += style.grid_step) {
    const bool metre = std::abs(std::remainder(gx + d, 1.0)) < 1e-6;
    const cv::Scalar col = metre ? style.grid * 0.8 : style.grid;
    ground_line(img, v, V3(gx + d, gy - e, 0), V3(gx + d, gy + e, 0), col);
    const bool metre_y = std::abs(std::remainder(gy + d, 1.0)) < 1e-6;
    ground_line(img, v, V3(gx - e, gy + d, 0), V3(gx + e, gy + d, 0), metre_y ? style.grid * 0.8 : style.grid);
  }
  // Each primitive's triangles, once: for its shadow and for itself.
  std::vector<std::vector<Tri>> tris(prims.size());
  for (std::size_t k = 0; k < prims.size(); ++k) tessellate(prims[k], tris[k]);
  const V3 light = V3(0.4, 0.3, 1.0) * (1.0 / cv::norm(V3(0.4, 0.3, 1.0)));
  // Shadows: every triangle flattened onto the ground along the light.
  if (style.shadows) {
    const cv::Scalar shade = style.ground * 0.78;
    for (const auto& own : tris) {
      for (const auto& t : own) {
        cv::Point pts[3];
        bool ok = true;
        for (int i = 0; i < 3 && ok; ++i) {
          const V3 w = t.v[i];
          const V3 g = w - light * (std::max(0.0, w[2]) / light[2]);
          cv::Point2d px;
          double z;
          ok = v.project(V3(g[0], g[1], 0.0005), px, z);
          pts[i] = cv::Point(cvRound(px.x * 16), cvRound(px.y * 16));
        }
        if (ok) cv::fillConvexPoly(img, pts, 3, shade, cv::LINE_8, 4);
      }
    }
  }
  // Painter's algorithm per primitive: the shapes are convex, so drawing each one's front faces, farthest
  // primitive first, is exact for shapes that do not interpenetrate (sorting single triangles is not: a large
  // cap triangle of a body can sort in front of a plate lying on it).
  struct Drawn {
    double depth;
    std::vector<std::pair<std::array<cv::Point, 3>, cv::Scalar>> faces;
  };
  std::vector<Drawn> drawn;
  drawn.reserve(prims.size());
  for (std::size_t k = 0; k < prims.size(); ++k) {
    const Primitive& p = prims[k];
    const std::vector<Tri>& own = tris[k];
    Drawn d;
    cv::Point2d c;
    if (!v.project(p.p, c, d.depth)) continue;
    for (const auto& t : own) {
      V3 n = (t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]);
      const double nn = cv::norm(n);
      if (nn < 1e-14) continue;
      n *= 1.0 / nn;
      const V3 centre = (t.v[0] + t.v[1] + t.v[2]) * (1.0 / 3);
      if (n.dot(v.eye - centre) <= 0) continue;  // facing away
      std::array<cv::Point, 3> pts;
      bool ok = true;
      for (int i = 0; i < 3 && ok; ++i) {
        cv::Point2d px;
        double z;
        ok = v.project(t.v[i], px, z);
        pts[static_cast<std::size_t>(i)] = cv::Point(cvRound(px.x * 16), cvRound(px.y * 16));
      }
      if (!ok) continue;
      const double lambert = 0.45 + 0.55 * std::max(0.0, n.dot(light));
      d.faces.push_back({pts, t.color * lambert});
    }
    drawn.push_back(std::move(d));
  }
  std::sort(drawn.begin(), drawn.end(), [](const Drawn& a, const Drawn& b) { return a.depth > b.depth; });
  for (const auto& d : drawn)
    for (const auto& [pts, col] : d.faces) cv::fillConvexPoly(img, pts.data(), 3, col, cv::LINE_AA, 4);
}

void draw_caption(cv::Mat& img, const std::vector<std::string>& lines) {
  const double scale = std::max(0.45, img.rows / 900.0);
  const int lh = static_cast<int>(24 * scale / 0.6);
  int w = 0;
  for (const auto& l : lines) {
    int base = 0;
    w = std::max(w, cv::getTextSize(l, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base).width);
  }
  const cv::Rect box(6, 6, w + 14, lh * static_cast<int>(lines.size()) + 10);
  cv::Mat roi = img(box & cv::Rect(0, 0, img.cols, img.rows));
  roi.setTo(cv::Scalar(40, 40, 40));
  for (std::size_t i = 0; i < lines.size(); ++i)
    cv::putText(img, lines[i], {13, 6 + lh * static_cast<int>(i + 1)}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
}

}  // namespace gf::robots
