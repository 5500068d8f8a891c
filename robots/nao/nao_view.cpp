#include "nao_view.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "gf/media.hpp"

namespace gf::robots::nao {

std::vector<Primitive> primitives_of(const NaoSim& sim) {
  std::vector<Primitive> out;
  for (const DrawShape& d : sim.shapes()) {
    const Shape& s = d.shape;
    if (!s.collide) continue;
    const std::string& name = sim.model().links[static_cast<std::size_t>(d.link)].name;
    Primitive p;
    p.R = d.pose.R;
    p.p = d.pose.p;
    // White shell, grey joints and feet, an orange-grey head like the real robot's.
    p.color = name.find("Foot") != std::string::npos ? cv::Scalar(95, 95, 100)
              : name == "Head"                       ? cv::Scalar(215, 225, 235)
              : name.find("Hip") != std::string::npos || name.find("Hand") != std::string::npos ? cv::Scalar(140, 140, 145)
                                                                                                  : cv::Scalar(232, 232, 232);
    if (s.kind == Shape::Box) {
      p.kind = Primitive::Box;
      p.size = s.box;
    } else if (s.kind == Shape::Capsule) {
      p.kind = Primitive::Capsule;
      p.size = {s.radius, s.length, static_cast<double>(s.axis)};
    } else {
      p.kind = Primitive::Sphere;
      p.size = {s.radius, 0, 2};
    }
    out.push_back(p);
  }
  return out;
}

Camera follow_camera(const NaoStatus& s) {
  Camera c;
  c.target = {s.x, s.y, 0.2};
  c.distance = 1.25;
  c.azimuth = 0.9;  // a fixed direction (front left at the start): turns are seen as turns
  c.elevation = 0.32;
  return c;
}

cv::Mat render_frame(const NaoRobot& robot, const cv::Size& size, const Camera& cam) {
  cv::Mat img(size, CV_8UC3);
  render_scene(img, primitives_of(robot.sim()), cam);
  const NaoStatus s = robot.status();
  std::vector<std::string> lines = {cv::format("NaoBullet  t %.2f s", robot.time()),
                                    "motion: " + s.motion + " (" + s.phase + ")",
                                    cv::format("steps %d   x %.2f  y %.2f m   heading %.0f deg", s.steps, s.x, s.y, s.heading * 180 / M_PI)};
  if (s.fallen) lines.push_back("FALLEN: " + s.fall_reason);
  draw_caption(img, lines);
  return img;
}

std::vector<CommandedPose> commanded_poses(const NaoRobot& robot) {
  std::vector<CommandedPose> out;
  const auto& recs = robot.records();
  if (recs.empty()) return out;
  const MotionParams& mp = robot.params();
  CommandedPose p{recs.front().x0, recs.front().y0, recs.front().heading0, -1};
  out.push_back(p);
  int k = 0;
  for (const auto& r : recs) {
    if (r.motion == "stand" && r.t_end <= r.t_start) continue;
    ++k;
    const int n = std::min(r.steps_requested > 0 ? r.steps_requested : mp.max_steps, mp.max_steps);
    if (r.motion == "walk_forward" || r.motion == "walk_backward") {
      // As the engine plans it (plan_walk): steps 1..n-1 advance, step n closes the stance; backward at 0.6 x.
      const double d = (r.motion == "walk_forward" ? 1.0 : -0.6) * std::max(0, n - 1) * mp.gait.step_length;
      p.x += d * std::cos(p.heading), p.y += d * std::sin(p.heading);
    } else if (r.motion == "turn_left") {
      p.heading += M_PI / 2;
    } else if (r.motion == "turn_right") {
      p.heading -= M_PI / 2;
    } else if (r.motion == "turn_back") {
      p.heading += M_PI;
    } else {
      continue;  // stand, sit_down, stand_up: the robot stays where it is
    }
    p.command = k;
    out.push_back(p);
  }
  return out;
}

bool write_footprint_plot(const std::string& path, const NaoRobot& robot, const std::string& title) {
  const int W = 900, H = 900, M = 70;
  const auto& path_pts = robot.path();
  const auto& tds = robot.touchdowns();
  const auto ideal = commanded_poses(robot);
  double x0 = -0.3, x1 = 0.3, y0 = -0.3, y1 = 0.3;
  for (const auto& p : path_pts) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  for (const auto& t : tds) x0 = std::min(x0, t.x), x1 = std::max(x1, t.x), y0 = std::min(y0, t.y), y1 = std::max(y1, t.y);
  for (const auto& p : ideal) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double span = std::max(x1 - x0, y1 - y0) + 0.3, cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const double k = (W - 2 * M) / span;
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(W / 2 + (x - cx) * k)), static_cast<int>(std::lround(H / 2 - (y - cy) * k)));
  };
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const double step = span > 3 ? 0.5 : span > 1.2 ? 0.2 : 0.1;
  const cv::Rect plot(M, M, W - 2 * M, H - 2 * M);
  cv::rectangle(img, plot, cv::Scalar(200, 200, 200), 1);
  for (double g = std::ceil((cx - span / 2) / step) * step; g <= cx + span / 2 + 1e-9; g += step) {
    const cv::Point a = px(g, cy - span / 2);
    cv::line(img, {a.x, plot.y}, {a.x, plot.br().y}, cv::Scalar(232, 232, 232), 1);
    cv::putText(img, cv::format("%.1f", g), {a.x - 12, plot.br().y + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(110, 110, 110), 1, cv::LINE_AA);
  }
  for (double g = std::ceil((cy - span / 2) / step) * step; g <= cy + span / 2 + 1e-9; g += step) {
    const cv::Point a = px(cx - span / 2, g);
    cv::line(img, {plot.x, a.y}, {plot.br().x, a.y}, cv::Scalar(232, 232, 232), 1);
    cv::putText(img, cv::format("%.1f", g), {8, a.y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(110, 110, 110), 1, cv::LINE_AA);
  }
  cv::putText(img, "x (m)", {W / 2 - 20, H - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  cv::putText(img, "y (m)", {8, M - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  // Footprints: the sole (0.16 x 0.06 m about its centre ahead of the ankle), numbered within each motion.
  const Model& m = robot.sim().model();
  const LegChain leg = LegChain::of(m, true);
  const Shape& foot = m.links[static_cast<std::size_t>(leg.links[5])].shape;
  const double fl = foot.kind == Shape::Box ? foot.box[0] : 0.16, fw = foot.kind == Shape::Box ? foot.box[1] : 0.06;
  int last_motion = -2, n = 0;
  for (const auto& t : tds) {
    if (t.motion != last_motion) n = 0, last_motion = t.motion;
    ++n;
    const double c = std::cos(t.yaw), s = std::sin(t.yaw);
    const double fx = t.x + c * leg.sole_x, fy = t.y + s * leg.sole_x;
    cv::Point pts[4];
    const double hx[4] = {fl / 2, fl / 2, -fl / 2, -fl / 2}, hy[4] = {fw / 2, -fw / 2, -fw / 2, fw / 2};
    for (int i = 0; i < 4; ++i) pts[i] = px(fx + c * hx[i] - s * hy[i], fy + s * hx[i] + c * hy[i]);
    const cv::Scalar col = t.left ? cv::Scalar(200, 120, 40) : cv::Scalar(50, 60, 210);
    cv::polylines(img, std::vector<std::vector<cv::Point>>{{pts, pts + 4}}, true, col, 1, cv::LINE_AA);
    cv::putText(img, std::to_string(n), px(fx, fy) + cv::Point(-4, 4), cv::FONT_HERSHEY_SIMPLEX, 0.32, col, 1, cv::LINE_AA);
  }
  // The commanded path, dashed: where an ideal robot would be after each command (n x step_length, 90/180 degree
  // turns), a small arrow for its heading after each.
  const cv::Scalar cmd_col(150, 150, 150);
  auto dashed = [&](cv::Point a, cv::Point b, const cv::Scalar& col, int thick) {
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    for (double s0 = 0; s0 < len; s0 += 12) {
      const double s1 = std::min(len, s0 + 7);
      cv::line(img, a + (b - a) * (s0 / len), a + (b - a) * (s1 / len), col, thick, cv::LINE_AA);
    }
  };
  for (std::size_t i = 1; i < ideal.size(); ++i) dashed(px(ideal[i - 1].x, ideal[i - 1].y), px(ideal[i].x, ideal[i].y), cmd_col, 2);
  for (std::size_t i = 1; i < ideal.size(); ++i) {
    const auto& q = ideal[i];
    cv::arrowedLine(img, px(q.x, q.y), px(q.x + 0.05 * std::cos(q.heading), q.y + 0.05 * std::sin(q.heading)), cmd_col, 2,
                    cv::LINE_AA, 0, 0.4);
  }
  for (std::size_t i = 1; i < path_pts.size(); ++i)
    cv::line(img, px(path_pts[i - 1].x, path_pts[i - 1].y), px(path_pts[i].x, path_pts[i].y), cv::Scalar(40, 40, 40), 2, cv::LINE_AA);
  // Each motion: a numbered dot where it began, and a line in the list at the bottom left.
  std::vector<std::string> lines;
  for (const auto& r : robot.records()) {
    if (r.motion == "stand" && r.t_end <= r.t_start) continue;
    const int k = static_cast<int>(lines.size()) + 1;
    cv::circle(img, px(r.x0, r.y0), 4, cv::Scalar(0, 140, 0), cv::FILLED, cv::LINE_AA);
    cv::putText(img, std::to_string(k), px(r.x0, r.y0) + cv::Point(5, -5 - 10 * ((k - 1) % 3)), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 110, 0), 1, cv::LINE_AA);
    std::string label = cv::format("%d  %.1f-%.1f s  %s", k, r.t_start, r.t_end, r.motion.c_str());
    if (r.steps_requested > 0 && r.motion.rfind("walk", 0) == 0) label += cv::format("(%d)", r.steps_requested);
    label += cv::format(": %d steps, %.2f m, %+.0f deg", r.steps_taken, std::hypot(r.x1 - r.x0, r.y1 - r.y0),
                        std::remainder(r.heading1 - r.heading0, 2 * M_PI) * 180 / M_PI);
    if (r.preempted) label += ", cut short";
    if (r.fell) label += ", FELL";
    lines.push_back(label);
  }
  for (std::size_t i = 0; i < lines.size(); ++i)
    cv::putText(img, lines[i], {plot.x + 8, plot.br().y - 10 - 16 * static_cast<int>(lines.size() - 1 - i)}, cv::FONT_HERSHEY_SIMPLEX,
                0.42, cv::Scalar(0, 90, 0), 1, cv::LINE_AA);
  if (!path_pts.empty()) {
    const auto& e = path_pts.back();
    cv::arrowedLine(img, px(e.x, e.y), px(e.x + 0.08 * std::cos(e.heading), e.y + 0.08 * std::sin(e.heading)), cv::Scalar(0, 0, 0), 2,
                    cv::LINE_AA, 0, 0.35);
  }
  cv::putText(img, title, {M, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, cv::format("top view, grid %.1f m", step), {M, 52}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(90, 90, 90), 1,
              cv::LINE_AA);
  // The legend, in a box at the top right of the plot.
  {
    const int lw = 300, lh = 118, lx = plot.br().x - lw - 8, ly = plot.y + 8;
    cv::rectangle(img, {lx, ly, lw, lh}, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, {lx, ly, lw, lh}, cv::Scalar(180, 180, 180), 1);
    auto text = [&](int row, const std::string& s) {
      cv::putText(img, s, {lx + 44, ly + 20 + 18 * row}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(50, 50, 50), 1, cv::LINE_AA);
    };
    const int sx = lx + 10;
    auto yrow = [&](int row) { return ly + 16 + 18 * row; };
    cv::rectangle(img, {sx, yrow(0) - 4, 26, 9}, cv::Scalar(200, 120, 40), 1, cv::LINE_AA);
    text(0, "left foot (numbered per motion)");
    cv::rectangle(img, {sx, yrow(1) - 4, 26, 9}, cv::Scalar(50, 60, 210), 1, cv::LINE_AA);
    text(1, "right foot");
    cv::line(img, {sx, yrow(2)}, {sx + 26, yrow(2)}, cv::Scalar(40, 40, 40), 2, cv::LINE_AA);
    text(2, "torso path (simulated)");
    dashed({sx, yrow(3)}, {sx + 26, yrow(3)}, cmd_col, 2);
    text(3, "commanded path and headings");
    cv::circle(img, {sx + 13, yrow(4)}, 4, cv::Scalar(0, 140, 0), cv::FILLED, cv::LINE_AA);
    text(4, "where command k began (list below)");
    cv::arrowedLine(img, {sx, yrow(5)}, {sx + 26, yrow(5)}, cv::Scalar(0, 0, 0), 2, cv::LINE_AA, 0, 0.35);
    text(5, "the robot at the end");
  }
  try {
    return media::write(path, img);  // cv::imwrite, imgcodecs loaded on first use
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace gf::robots::nao
