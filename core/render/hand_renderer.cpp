#include "hand_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

namespace gf::synth {

namespace {

// cv::RNG's first draws from a small seed are correlated with it (seed 3 and 5 both start near 0.9):
// scramble the seed first (splitmix64).
std::uint64_t scramble(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

constexpr double kPi = 3.14159265358979323846;
double rad(double d) { return d * kPi / 180.0; }

// Hand geometry in palm widths. Finger order: thumb, index, middle, ring, pinky.
constexpr double kBaseX[5] = {-0.42, -0.33, -0.11, 0.11, 0.32};
constexpr double kBaseY[5] = {-0.12, 0.47, 0.49, 0.48, 0.44};
constexpr double kWidth[5] = {0.24, 0.20, 0.21, 0.20, 0.17};
constexpr double kLength[5] = {0.60, 0.78, 0.86, 0.80, 0.62};
constexpr double kAngle[5] = {-48, -8, -1, 6, 14};  // degrees from "up", toward the pinky side positive

// Skin tones (BGR) from very light to very dark; a person's tone is drawn between two neighbours.
const cv::Vec3d kSkin[] = {{196, 214, 241}, {170, 195, 232}, {138, 170, 222}, {105, 140, 198},
                           {80, 112, 165},  {60, 86, 128},   {42, 60, 92},    {32, 44, 66}};
constexpr int kSkinN = sizeof(kSkin) / sizeof(kSkin[0]);

const std::vector<std::vector<std::array<bool, 5>>> kPoses = {
    {{false, false, false, false, false}},
    {{false, true, false, false, false}, {true, false, false, false, false}, {false, false, false, false, true}},
    {{false, true, true, false, false}, {true, true, false, false, false}, {false, true, false, false, true}},
    {{true, true, true, false, false}, {false, true, true, true, false}, {false, false, true, true, true}},
    {{false, true, true, true, true}, {true, true, true, true, false}},
    {{true, true, true, true, true}},
};

struct Frame2 {
  double cx, cy, w, c, s;
  bool mirror;
  cv::Point map(double x, double y) const {
    if (mirror) x = -x;
    const double dx = x, dy = -y;  // local y is up, image y is down
    return {static_cast<int>(std::lround(cx + w * (dx * c - dy * s))),
            static_cast<int>(std::lround(cy + w * (dx * s + dy * c)))};
  }
  cv::Point2d mapd(double x, double y) const {
    if (mirror) x = -x;
    const double dx = x, dy = -y;
    return {cx + w * (dx * c - dy * s), cy + w * (dx * s + dy * c)};
  }
};

Frame2 frame_of(const Scene& s) {
  return {s.cx, s.cy, s.palm_px, std::cos(rad(s.rotation_deg)), std::sin(rad(s.rotation_deg)), s.person.left_hand};
}

// A raised finger: two segments from its base; returns joint and tip in local units.
void finger_points(const Scene& s, int f, double& jx, double& jy, double& tx, double& ty) {
  const double a = (f == 0 && s.thumb_angle_deg != 0) ? rad(s.thumb_angle_deg) : rad(kAngle[f] * s.spread);
  const double len = kLength[f] * s.person.length[f] * (f == 0 ? s.thumb_reach : 1.0);
  const double l1 = 0.55 * len, l2 = 0.45 * len;
  jx = kBaseX[f] + l1 * std::sin(a);
  jy = kBaseY[f] + l1 * std::cos(a);
  const double b = a + rad(s.bend_deg[f]);
  tx = jx + l2 * std::sin(b);
  ty = jy + l2 * std::cos(b);
}

cv::Scalar scaled(const cv::Vec3b& c, double k) {
  return {std::min(255.0, c[0] * k), std::min(255.0, c[1] * k), std::min(255.0, c[2] * k)};
}

cv::Vec3b random_wall(cv::RNG& rng, Difficulty d) {
  // Walls: greys, blues, greens, and (beyond easy) warm beiges that sit close to skin.
  const double u = rng.uniform(0.0, 1.0);
  cv::Mat hsv(1, 1, CV_8UC3), bgr;
  if (u < 0.35) {
    const int v = rng.uniform(70, 245);
    return cv::Vec3b(static_cast<uchar>(v), static_cast<uchar>(v), static_cast<uchar>(std::min(255, v + rng.uniform(-8, 9))));
  }
  int hue = (d != Difficulty::Easy && u > 0.8) ? rng.uniform(10, 25) : rng.uniform(35, 140);  // OpenCV hue 0..180
  int sat = (d == Difficulty::Easy) ? rng.uniform(30, 160) : rng.uniform(20, 200);
  hsv.at<cv::Vec3b>(0, 0) = cv::Vec3b(static_cast<uchar>(hue), static_cast<uchar>(sat), static_cast<uchar>(rng.uniform(80, 240)));
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

cv::Vec3b skin_tone(cv::RNG& rng) {
  const double t = rng.uniform(0.0, static_cast<double>(kSkinN - 1));
  const int i = std::min(kSkinN - 2, static_cast<int>(t));
  const double f = t - i;
  cv::Vec3d c = kSkin[i] * (1 - f) + kSkin[i + 1] * f;
  for (int k = 0; k < 3; ++k) c[k] = std::clamp(c[k] + rng.uniform(-8.0, 8.0), 0.0, 255.0);
  return cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2]));
}

void draw_background(const Scene& s, cv::Mat& img, cv::RNG& rng) {
  if (s.background == "plain") {
    img.setTo(cv::Scalar(s.wall[0], s.wall[1], s.wall[2]));
  } else {
    // Vertical-ish gradient between two wall colours, one row at a time.
    for (int y = 0; y < img.rows; ++y) {
      const double t = static_cast<double>(y) / std::max(1, img.rows - 1);
      const cv::Scalar c(s.wall[0] * (1 - t) + s.wall2[0] * t, s.wall[1] * (1 - t) + s.wall2[1] * t,
                         s.wall[2] * (1 - t) + s.wall2[2] * t);
      img.row(y).setTo(c);
    }
  }
  const int W = img.cols, H = img.rows;
  for (int i = 0; i < s.clutter; ++i) {
    // Draws in an explicit order: a function's arguments are evaluated in an order the compiler picks (GCC right
    // to left, clang left to right), which made the images depend on the compiler. This is GCC's order, so the
    // stored expectations hold.
    const int c2 = rng.uniform(0, 256), c1 = rng.uniform(0, 256), c0 = rng.uniform(0, 256);
    cv::Scalar col(c0, c1, c2);
    const int kind = rng.uniform(0, 3);
    const int ay = rng.uniform(0, H), ax = rng.uniform(0, W);
    cv::Point a(ax, ay);
    if (kind == 0) {
      const int dy = rng.uniform(-H / 4, H / 4), dx = rng.uniform(-W / 4, W / 4);
      cv::Point b(a.x + dx, a.y + dy);
      cv::rectangle(img, a, b, col, cv::FILLED, cv::LINE_8);
    } else if (kind == 1) {
      cv::circle(img, a, rng.uniform(4, std::max(5, H / 10)), col, cv::FILLED, cv::LINE_8);
    } else {
      const int by = rng.uniform(0, H), bx = rng.uniform(0, W);
      cv::Point b(bx, by);
      cv::line(img, a, b, col, rng.uniform(1, 6), cv::LINE_8);
    }
  }
  if (s.face) {
    // A face-like skin blob in an upper corner, partly off the image: a distractor for skin segmentation.
    const cv::Vec3b tone = skin_tone(rng);
    const int fw = static_cast<int>(H * rng.uniform(0.13, 0.2));
    const int cy = rng.uniform(fw / 2, H / 3);
    const int cx = rng.uniform(0, 2) ? rng.uniform(W - fw, W) : rng.uniform(0, fw);
    cv::Point c(cx, cy);
    cv::ellipse(img, c, cv::Size(fw, static_cast<int>(fw * 1.3)), 0, 0, 360, cv::Scalar(tone[0], tone[1], tone[2]),
                cv::FILLED, cv::LINE_8);
    const cv::Scalar dark = scaled(tone, 0.35);
    cv::ellipse(img, c + cv::Point(-fw / 3, -fw / 4), cv::Size(fw / 7, fw / 12), 0, 0, 360, dark, cv::FILLED);
    cv::ellipse(img, c + cv::Point(fw / 3, -fw / 4), cv::Size(fw / 7, fw / 12), 0, 0, 360, dark, cv::FILLED);
    cv::ellipse(img, c + cv::Point(0, fw / 2), cv::Size(fw / 3, fw / 10), 0, 0, 360, scaled(tone, 0.6), cv::FILLED);
  }
  for (int i = 0; i < s.distractors; ++i) {
    const cv::Vec3b tone = skin_tone(rng);
    const int r = static_cast<int>(std::sqrt(W * H * rng.uniform(0.002, 0.012) / kPi));
    const int cy = rng.uniform(r, H - r), cx = rng.uniform(r, W - r);
    cv::Point c(cx, cy);
    if (rng.uniform(0, 2))
      cv::circle(img, c, r, cv::Scalar(tone[0], tone[1], tone[2]), cv::FILLED, cv::LINE_8);
    else
      cv::rectangle(img, c - cv::Point(r, r / 2), c + cv::Point(r, r / 2), cv::Scalar(tone[0], tone[1], tone[2]),
                    cv::FILLED, cv::LINE_8);
  }
}

// The extras drawn behind the hand: a desk, the person's own face with neck and shirt, a bright window.
void draw_extras_behind(const Scene& s, cv::Mat& img) {
  const int W = img.cols, H = img.rows;
  if (s.backlight) {
    // A window: the upper two thirds blown out towards white.
    for (int y = 0; y < H * 2 / 3; ++y) {
      uchar* p = img.ptr<uchar>(y);
      for (int x = 0; x < W * 3; ++x) p[x] = static_cast<uchar>(p[x] + (250 - p[x]) * 3 / 4);
    }
  }
  if (s.desk) {
    const int top = static_cast<int>(s.desk_top);
    cv::rectangle(img, cv::Point(0, top), cv::Point(W, H), cv::Scalar(s.desk_color[0], s.desk_color[1], s.desk_color[2]), cv::FILLED);
    // Wood grain: darker streaks along the desk.
    for (int y = top + 3; y < H; y += 7)
      cv::line(img, {0, y}, {W, y + (y % 3) - 1}, scaled(s.desk_color, 0.88), 1, cv::LINE_8);
  }
  if (s.own_face) {
    const cv::Vec3b tone = s.person.skin;
    const cv::Scalar sk(tone[0], tone[1], tone[2]);
    const int fw = static_cast<int>(s.face_w);
    const cv::Point c(static_cast<int>(s.face_x), static_cast<int>(s.face_y));
    // Shirt (shoulders to the bottom), neck, face; then eyes, brows and mouth.
    cv::ellipse(img, c + cv::Point(0, fw * 3), cv::Size(fw * 2, fw * 2), 0, 180, 360,
                cv::Scalar(s.shirt_color[0], s.shirt_color[1], s.shirt_color[2]), cv::FILLED, cv::LINE_8);
    cv::rectangle(img, c + cv::Point(0, fw * 3), cv::Point(c.x + fw * 2, H), cv::Scalar(s.shirt_color[0], s.shirt_color[1], s.shirt_color[2]), cv::FILLED);
    cv::rectangle(img, c + cv::Point(-fw * 2, fw * 3), cv::Point(c.x, H), cv::Scalar(s.shirt_color[0], s.shirt_color[1], s.shirt_color[2]), cv::FILLED);
    cv::rectangle(img, c + cv::Point(-fw * 2 / 5, 0), c + cv::Point(fw * 2 / 5, fw * 2), scaled(tone, 0.9), cv::FILLED);
    cv::ellipse(img, c, cv::Size(fw * 3 / 4, fw), 0, 0, 360, sk, cv::FILLED, cv::LINE_8);
    // Shaded like a photo: hair, eye sockets, brows, eyes, the nose's shadow, nostrils, lips, cheeks; then softened.
    auto at = [&](double x, double y) { return c + cv::Point(static_cast<int>(x * fw), static_cast<int>(y * fw)); };
    auto sz = [&](double w, double h) { return cv::Size(std::max(1, static_cast<int>(w * fw)), std::max(1, static_cast<int>(h * fw))); };
    cv::ellipse(img, at(0, -0.8), sz(0.78, 0.38), 0, 180, 360, cv::Scalar(30, 40, 55), cv::FILLED);  // hair
    for (int side : {-1, 1}) {
      cv::ellipse(img, at(0.33 * side, 0.25), sz(0.17, 0.12), 0, 0, 360, scaled(tone, 1.08), cv::FILLED);   // cheek
      cv::ellipse(img, at(0.32 * side, -0.17), sz(0.2, 0.11), 0, 0, 360, scaled(tone, 0.7), cv::FILLED);    // socket
      cv::line(img, at(0.15 * side, -0.34), at(0.5 * side, -0.33), scaled(tone, 0.32), std::max(1, fw / 12));  // brow
      cv::ellipse(img, at(0.32 * side, -0.17), sz(0.11, 0.05), 0, 0, 360, cv::Scalar(200, 205, 215), cv::FILLED);  // eye
      cv::circle(img, at(0.32 * side, -0.17), std::max(1, fw / 22), cv::Scalar(35, 30, 30), cv::FILLED);
      cv::ellipse(img, at(0.07 * side, 0.3), sz(0.045, 0.025), 0, 0, 360, scaled(tone, 0.35), cv::FILLED);   // nostril
    }
    cv::line(img, at(0.03, -0.12), at(0.08, 0.25), scaled(tone, 0.78), std::max(1, fw / 14));        // nose shadow
    cv::line(img, at(-0.03, -0.12), at(-0.03, 0.22), scaled(tone, 1.1), std::max(1, fw / 20));       // nose ridge
    cv::ellipse(img, at(0, 0.55), sz(0.25, 0.075), 0, 0, 360, scaled(tone, 0.62), cv::FILLED);        // lips
    cv::line(img, at(-0.22, 0.55), at(0.22, 0.55), scaled(tone, 0.35), std::max(1, fw / 30));
    const cv::Rect head = cv::Rect(at(-0.85, -1.2), at(0.85, 1.1)) & cv::Rect(0, 0, W, H);
    if (head.area() > 0) {
      cv::Mat roi = img(head);
      cv::GaussianBlur(roi, roi, cv::Size(0, 0), std::max(0.8, fw / 28.0));
    }
  }
}

// Draws the skin parts of the hand into the image (colour) and the mask (255), identically.
void draw_hand(const Scene& s, cv::Mat& img, cv::Mat& mask) {
  const Frame2 F = frame_of(s);
  const cv::Vec3b skin = s.person.skin;
  const cv::Scalar sk(skin[0], skin[1], skin[2]);
  const cv::Scalar crease = scaled(skin, 0.82);
  const cv::Scalar shade = scaled(skin, 0.9);
  const int W = static_cast<int>(std::lround(s.palm_px));
  auto both_poly = [&](const std::vector<cv::Point>& pts, const cv::Scalar& c) {
    cv::fillConvexPoly(img, pts, c, cv::LINE_8);
    cv::fillConvexPoly(mask, pts, cv::Scalar(255), cv::LINE_8);
  };
  auto both_line = [&](cv::Point a, cv::Point b, double width, const cv::Scalar& c) {
    const int t = std::max(1, static_cast<int>(std::lround(width * W)));
    cv::line(img, a, b, c, t, cv::LINE_8);
    cv::line(mask, a, b, cv::Scalar(255), t, cv::LINE_8);
  };
  // Forearm: skin from the wrist, then a sleeve (not skin) if the person wears one.
  const double sleeve_at = s.person.sleeve ? s.sleeve_from : -6.0;
  both_poly({F.map(-0.37, -0.40), F.map(0.37, -0.40), F.map(0.43, sleeve_at), F.map(-0.43, sleeve_at)}, sk);
  if (s.person.sleeve) {
    const cv::Scalar sc(s.person.sleeve_color[0], s.person.sleeve_color[1], s.person.sleeve_color[2]);
    std::vector<cv::Point> sl{F.map(-0.5, sleeve_at), F.map(0.5, sleeve_at), F.map(0.55, -6.0), F.map(-0.55, -6.0)};
    cv::fillConvexPoly(img, sl, sc, cv::LINE_8);
  }
  // Palm: a rounded rectangle.
  std::vector<cv::Point> palm;
  const double hx = 0.5, hy = 0.55, r = 0.17;
  const double cxs[4] = {hx - r, -hx + r, -hx + r, hx - r}, cys[4] = {hy - r, hy - r, -hy + r, -hy + r};
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j <= 4; ++j) {
      const double a = rad(90.0 * k + 22.5 * j);
      palm.push_back(F.map(cxs[k] + r * std::cos(a), cys[k] + r * std::sin(a)));
    }
  both_poly(palm, sk);
  // Thumb.
  if (s.raised[0]) {
    double jx, jy, tx, ty;
    finger_points(s, 0, jx, jy, tx, ty);
    both_line(F.map(kBaseX[0], kBaseY[0]), F.map(jx, jy), kWidth[0], crease);
    both_line(F.map(jx, jy), F.map(tx, ty), kWidth[0], crease);
    both_line(F.map(kBaseX[0], kBaseY[0]), F.map(jx, jy), kWidth[0] * 0.8, sk);
    both_line(F.map(jx, jy), F.map(tx, ty), kWidth[0] * 0.8, sk);
  } else {
    // Folded across the palm: inside the silhouette, visible as a crease and a shade.
    cv::line(img, F.map(kBaseX[0] + 0.05, kBaseY[0]), F.map(0.02, 0.06), crease,
             std::max(1, static_cast<int>(kWidth[0] * W)), cv::LINE_8);
    cv::line(img, F.map(kBaseX[0] + 0.05, kBaseY[0]), F.map(0.02, 0.06), shade,
             std::max(1, static_cast<int>(kWidth[0] * 0.75 * W)), cv::LINE_8);
  }
  // Fingers.
  for (int f = 1; f < 5; ++f) {
    const cv::Point base = F.map(kBaseX[f], kBaseY[f]);
    if (s.raised[f]) {
      double jx, jy, tx, ty;
      finger_points(s, f, jx, jy, tx, ty);
      both_line(base, F.map(jx, jy), kWidth[f], crease);
      both_line(F.map(jx, jy), F.map(tx, ty), kWidth[f], crease);
      both_line(base, F.map(jx, jy), kWidth[f] * 0.8, sk);
      both_line(F.map(jx, jy), F.map(tx, ty), kWidth[f] * 0.8, sk);
    } else {
      // A curled finger: a knuckle bump on the palm's top edge and a fold down the palm. Curled fingers touch
      // their neighbours (radius 0.62 of the width overlaps the next bump), as on a real fist.
      const int rr = std::max(1, static_cast<int>(std::lround(kWidth[f] * 0.62 * W)));
      cv::circle(img, base, rr, crease, cv::FILLED, cv::LINE_8);
      cv::circle(mask, base, rr, cv::Scalar(255), cv::FILLED, cv::LINE_8);
      cv::circle(img, base, std::max(1, rr - 2), sk, cv::FILLED, cv::LINE_8);
      cv::line(img, base, F.map(kBaseX[f], kBaseY[f] - 0.3), shade, std::max(1, static_cast<int>(kWidth[f] * 0.8 * W)),
               cv::LINE_8);
    }
  }
}

}  // namespace

// The extras come from their own generator (seeded by the scene), so scenes without extras are unchanged.
void add_extras(Scene& s, const Options& o) {
  cv::RNG x(scramble(s.detail_seed ^ 0xE7A5E7A5ull));
  const int W = s.width, H = s.height;
  if ((o.extras & kThumb) && s.raised[0]) s.thumb_angle_deg = -x.uniform(80.0, 100.0);
  if ((o.extras & kDesk) && x.uniform(0, 2) == 1) {
    s.desk = true;
    const int v = x.uniform(110, 220), sat = x.uniform(70, 170), hue = x.uniform(8, 20);  // GCC's order, as above
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, sat, v)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    s.desk_color = bgr.at<cv::Vec3b>(0, 0);
    s.desk_top = H * x.uniform(0.55, 0.8);
  }
  if ((o.extras & kFace) && x.uniform(0, 2) == 1) {
    s.own_face = true;
    s.face_w = s.palm_px * x.uniform(0.75, 0.95);
    // Beside the hand, on the side with more room, head up in the frame.
    const bool left = s.cx > W / 2.0;
    s.face_x = left ? x.uniform(0.1, 0.25) * W : x.uniform(0.75, 0.9) * W;
    s.face_y = x.uniform(0.18, 0.32) * H;
    const int r = x.uniform(20, 120), g = x.uniform(20, 200), b = x.uniform(20, 200);
    s.shirt_color = cv::Vec3b(static_cast<uchar>(b), static_cast<uchar>(g), static_cast<uchar>(r));
  }
  if ((o.extras & kBacklight) && x.uniform(0, 3) == 2) {
    s.backlight = true;
    s.backlight_dim = x.uniform(0.45, 0.7);
  }
  if ((o.extras & kWarm) && x.uniform(0, 2) == 1) {
    const double r = x.uniform(1.1, 1.22), g = x.uniform(0.95, 1.03), b = x.uniform(0.72, 0.85);
    s.cast = cv::Vec3d(b, g, r);
  }
}

Difficulty parse_difficulty(const std::string& s) {
  if (s == "easy") return Difficulty::Easy;
  if (s == "medium") return Difficulty::Medium;
  if (s == "hard") return Difficulty::Hard;
  throw std::invalid_argument("difficulty '" + s + "' is not one of easy, medium, hard");
}
const char* difficulty_name(Difficulty d) {
  return d == Difficulty::Easy ? "easy" : d == Difficulty::Medium ? "medium" : "hard";
}

std::vector<std::string> extra_names() { return {"desk", "face", "backlight", "warm", "thumb"}; }

unsigned parse_extras(const std::vector<std::string>& names) {
  unsigned bits = 0;
  const auto all = extra_names();
  for (auto& n : names) {
    if (n.empty()) continue;
    if (n == "all") {
      bits |= kDesk | kFace | kBacklight | kWarm | kThumb;
      continue;
    }
    bool found = false;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (n == all[i]) bits |= 1u << i, found = true;
    if (!found) throw std::invalid_argument("extra '" + n + "' is not one of desk, face, backlight, warm, thumb, all");
  }
  return bits;
}

int pose_count(int count) { return static_cast<int>(kPoses.at(count).size()); }
std::array<bool, 5> paper_fingers(int count) {
  if (count < 0 || count > 5) throw std::invalid_argument("finger count must be 0..5");
  std::array<bool, 5> r{};
  for (int f = 1; f <= std::min(count, 4); ++f) r[static_cast<std::size_t>(f)] = true;
  r[0] = count == 5;
  return r;
}
std::array<bool, 5> pose_fingers(int count, int pose) { return kPoses.at(count).at(pose % pose_count(count)); }

Renderer::Renderer(std::uint64_t seed) : rng_(scramble(seed)) {
  noise_tile_.create(512, 512, CV_8SC3);
  cv::RNG nr(seed ^ 0x5eed5eedull);
  cv::Mat f(512, 512, CV_32FC3);
  nr.fill(f, cv::RNG::NORMAL, 0.0, 16.0);
  f.convertTo(noise_tile_, CV_8SC3);
}

Person Renderer::sample_person(const Options& o) {
  Person p;
  p.id = next_person_++;
  p.skin = skin_tone(rng_);
  for (int f = 0; f < 5; ++f) p.length[f] = rng_.uniform(0.9, 1.12);
  p.palm_px = rng_.uniform(95.0, 135.0) * o.height / 480.0;
  p.left_hand = rng_.uniform(0, 4) == 0;
  p.sleeve = rng_.uniform(0, 3) == 0;
  p.sleeve_color = random_wall(rng_, Difficulty::Hard);
  return p;
}

Scene Renderer::sample_scene(const Person& person, int fingers, const Options& o) {
  if (fingers < 0 || fingers > 5) throw std::invalid_argument("finger count must be 0..5");
  Scene s;
  s.width = o.width;
  s.height = o.height;
  s.fingers = fingers;
  s.person = person;
  s.raised = pose_fingers(fingers, rng_.uniform(0, pose_count(fingers)));
  const Difficulty d = o.difficulty;
  const double max_rot = d == Difficulty::Easy ? 10 : d == Difficulty::Medium ? 25 : 40;
  s.rotation_deg = rng_.uniform(-max_rot, max_rot);
  s.palm_px = person.palm_px * rng_.uniform(0.85, 1.15);
  s.spread = rng_.uniform(1.1, 1.9);
  for (int f = 0; f < 5; ++f) s.bend_deg[f] = rng_.uniform(-8.0, 8.0);
  s.wall = random_wall(rng_, d);
  s.wall2 = random_wall(rng_, d);
  const double u = rng_.uniform(0.0, 1.0);
  if (d == Difficulty::Easy)
    s.background = u < 0.6 ? "plain" : "gradient";
  else if (d == Difficulty::Medium)
    s.background = u < 0.3 ? "plain" : u < 0.6 ? "gradient" : "clutter";
  else
    s.background = u < 0.15 ? "gradient" : "clutter";
  s.clutter = s.background == "clutter" ? rng_.uniform(8, d == Difficulty::Hard ? 40 : 20) : 0;
  s.face = d == Difficulty::Hard ? rng_.uniform(0, 2) == 1 : (d == Difficulty::Medium && rng_.uniform(0, 5) == 0);
  s.distractors = d == Difficulty::Hard ? rng_.uniform(0, 4) : 0;
  s.light_angle_deg = rng_.uniform(0.0, 360.0);
  s.light_strength = d == Difficulty::Easy ? rng_.uniform(0.0, 0.15) : rng_.uniform(0.0, d == Difficulty::Hard ? 0.5 : 0.3);
  const double castk = d == Difficulty::Easy ? 0.04 : d == Difficulty::Medium ? 0.1 : 0.18;
  for (int k = 0; k < 3; ++k) s.cast[k] = 1.0 + rng_.uniform(-castk, castk);
  s.blur_sigma = rng_.uniform(0, 3) == 0 ? rng_.uniform(0.5, d == Difficulty::Hard ? 2.0 : 1.2) : 0.0;
  s.noise_sigma = rng_.uniform(0.0, d == Difficulty::Easy ? 3.0 : d == Difficulty::Medium ? 6.0 : 10.0);
  s.detail_seed = rng_.next();
  s.noise_seed = rng_.next();
  if (o.paper) {
    // The papers' stated conditions (the random numbers above were still drawn, so the rest of a seeded
    // recording is unchanged): the canonical pose, a plain wall, a sleeve, upright, even light, no blur.
    s.raised = paper_fingers(fingers);
    s.background = "plain";
    s.clutter = 0;
    s.face = false;
    s.distractors = 0;
    s.person.sleeve = true;
    s.sleeve_from = -1.0;   // a long sleeve, about 5 cm of wrist showing
    s.palm_px *= 1.3;       // the hand near the camera, as both papers film it
    s.rotation_deg = std::clamp(s.rotation_deg, -5.0, 5.0);
    s.light_strength = std::min(s.light_strength, 0.05);
    s.blur_sigma = 0;
    // The open hand as both papers show it: the thumb spread up and out, its tip above the folded knuckles' line.
    s.thumb_angle_deg = s.raised[0] ? -25 : 0;
    s.thumb_reach = s.raised[0] ? 1.6 : 1;
  }
  // Place the palm so that every raised fingertip is inside the image, with a margin.
  for (int attempt = 0; attempt < 50; ++attempt) {
    s.cx = rng_.uniform(0.28, 0.72) * o.width;
    s.cy = rng_.uniform(0.45, 0.68) * o.height;
    bool inside = true;
    const double m = 0.12 * s.palm_px;
    for (auto& t : fingertips(s))
      inside = inside && t.x > m && t.y > m && t.x < o.width - m && t.y < o.height - m;
    const Frame2 F = frame_of(s);
    for (auto& c : {F.mapd(-0.55, 0.6), F.mapd(0.55, 0.6)})  // palm top corners
      inside = inside && c.x > 0 && c.y > 0 && c.x < o.width && c.y < o.height;
    if (inside) break;
    if (attempt > 20) s.palm_px *= 0.95;
  }
  if (o.extras) add_extras(s, o);
  return s;
}

std::vector<Segment> parse_sequence(const std::string& spec) {
  std::vector<Segment> out;
  std::size_t start = 0;
  while (start < spec.size()) {
    std::size_t end = spec.find(',', start);
    if (end == std::string::npos) end = spec.size();
    const std::string item = spec.substr(start, end - start);
    start = end + 1;
    if (item.empty()) continue;
    const auto colon = item.find(':');
    Segment seg;
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no ':'");
      std::size_t u1 = 0, u2 = 0;
      seg.fingers = std::stoi(item.substr(0, colon), &u1);
      seg.seconds = std::stod(item.substr(colon + 1), &u2);
      if (u1 != colon || u2 != item.size() - colon - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw std::invalid_argument("sequence item '" + item + "' is not count:seconds (e.g. 5:2.5)");
    }
    if (seg.fingers < 0 || seg.fingers > 5)
      throw std::invalid_argument("sequence item '" + item + "': the finger count must be 0..5");
    if (!(seg.seconds > 0)) throw std::invalid_argument("sequence item '" + item + "': seconds must be > 0");
    out.push_back(seg);
  }
  if (out.empty()) throw std::invalid_argument("empty gesture sequence (expected e.g. 5:2,0:1,2:2)");
  return out;
}

SequenceGenerator::SequenceGenerator(std::uint64_t seed, const Options& o, std::vector<Segment> segments, double fps)
    : renderer_(seed), segments_(std::move(segments)), fps_(fps) {
  Person person = renderer_.sample_person(o);
  for (auto& seg : segments_) {
    Scene s = renderer_.sample_scene(person, seg.fingers, o);
    if (!bases_.empty()) {
      // Same place and setting as the first segment; only the hand's pose changes.
      const Scene& first = bases_.front();
      Scene keep = first;
      keep.fingers = s.fingers;
      keep.raised = s.raised;
      keep.bend_deg = s.bend_deg;
      if (o.paper) {  // the thumb's pose belongs to the gesture
        keep.thumb_angle_deg = s.thumb_angle_deg;
        keep.thumb_reach = s.thumb_reach;
      }
      s = keep;
    }
    starts_.push_back(total_);
    total_ += std::max<long long>(1, std::llround(seg.seconds * fps_));
    bases_.push_back(s);
  }
}

Rendered SequenceGenerator::frame(long long n, int& fingers, Scene* scene) {
  std::size_t k = 0;
  while (k + 1 < starts_.size() && starts_[k + 1] <= n) ++k;
  Scene s = bases_[k];
  const double t = static_cast<double>(n) / fps_;
  // A slow, small drift, as a held hand does.
  s.cx += 0.03 * s.width * std::sin(0.7 * t);
  s.cy += 0.02 * s.height * std::sin(0.9 * t + 1.0);
  s.rotation_deg += 4.0 * std::sin(0.5 * t);
  s.noise_seed = bases_[k].noise_seed + static_cast<std::uint64_t>(n);
  fingers = s.fingers;
  if (scene) *scene = s;
  return renderer_.render(s);
}

std::vector<cv::Point2d> fingertips(const Scene& s) {
  const Frame2 F = frame_of(s);
  std::vector<cv::Point2d> out;
  for (int f = 0; f < 5; ++f)
    if (s.raised[f]) {
      double jx, jy, tx, ty;
      finger_points(s, f, jx, jy, tx, ty);
      out.push_back(F.mapd(tx, ty));
    }
  return out;
}

Rendered Renderer::render(const Scene& s) {
  Rendered r;
  r.bgr.create(s.height, s.width, CV_8UC3);
  r.mask = cv::Mat::zeros(s.height, s.width, CV_8UC1);
  cv::RNG detail(scramble(s.detail_seed));
  draw_background(s, r.bgr, detail);
  draw_extras_behind(s, r.bgr);
  draw_hand(s, r.bgr, r.mask);
  if (s.backlight && s.backlight_dim < 1) {
    // The hand against the light: its pixels darker (the mask is unchanged).
    cv::Mat dim;
    r.bgr.convertTo(dim, -1, s.backlight_dim, 0);
    dim.copyTo(r.bgr, r.mask);
  }
  // Lighting gradient and colour cast in one pass: v * gain[c] * (1 + k * distance along the light direction).
  const double lx = std::cos(rad(s.light_angle_deg)), ly = std::sin(rad(s.light_angle_deg));
  const double diag = std::hypot(s.width, s.height);
  const float ax = static_cast<float>(s.light_strength * lx / diag), ay = static_cast<float>(s.light_strength * ly / diag);
  const float x0 = static_cast<float>(s.width) / 2, y0 = static_cast<float>(s.height) / 2;
  const float g[3] = {static_cast<float>(s.cast[0]), static_cast<float>(s.cast[1]), static_cast<float>(s.cast[2])};
  if (s.light_strength != 0 || g[0] != 1 || g[1] != 1 || g[2] != 1) {
    for (int y = 0; y < s.height; ++y) {
      uchar* p = r.bgr.ptr<uchar>(y);
      const float row = 1.0f + ay * (static_cast<float>(y) - y0);
      for (int x = 0; x < s.width; ++x) {
        const float k = row + ax * (static_cast<float>(x) - x0);
        for (int c = 0; c < 3; ++c) {
          const float v = p[3 * x + c] * g[c] * k;
          p[3 * x + c] = static_cast<uchar>(v < 0 ? 0 : v > 255 ? 255 : v + 0.5f);
        }
      }
    }
  }
  if (s.blur_sigma > 0) cv::GaussianBlur(r.bgr, r.bgr, cv::Size(0, 0), s.blur_sigma);
  if (s.noise_sigma > 0) {
    // Sensor noise from the pre-drawn tile at a per-scene offset.
    const int k = static_cast<int>(std::lround(s.noise_sigma / 16.0 * 256.0));
    cv::RNG nr(scramble(s.noise_seed));
    const int ox = nr.uniform(0, 512), oy = nr.uniform(0, 512);
    for (int y = 0; y < s.height; ++y) {
      uchar* p = r.bgr.ptr<uchar>(y);
      const schar* n = noise_tile_.ptr<schar>((y + oy) & 511);
      for (int x = 0; x < s.width; ++x) {
        const schar* nn = n + 3 * ((x + ox) & 511);
        for (int c = 0; c < 3; ++c) {
          const int v = p[3 * x + c] + ((nn[c] * k) >> 8);
          p[3 * x + c] = static_cast<uchar>(v < 0 ? 0 : v > 255 ? 255 : v);
        }
      }
    }
  }
  return r;
}

std::string Renderer::to_json(const Scene& s) {
  using nlohmann::json;
  json j;
  j["width"] = s.width;
  j["height"] = s.height;
  j["fingers"] = s.fingers;
  j["raised"] = {{"thumb", s.raised[0]}, {"index", s.raised[1]}, {"middle", s.raised[2]}, {"ring", s.raised[3]},
                 {"pinky", s.raised[4]}};
  j["person"] = {{"id", s.person.id},
                 {"skin_bgr", {s.person.skin[0], s.person.skin[1], s.person.skin[2]}},
                 {"left_hand", s.person.left_hand},
                 {"sleeve", s.person.sleeve}};
  j["palm_centre"] = {s.cx, s.cy};
  j["palm_px"] = s.palm_px;
  j["rotation_deg"] = s.rotation_deg;
  j["spread"] = s.spread;
  j["background"] = s.background;
  j["clutter"] = s.clutter;
  j["face"] = s.face;
  j["distractors"] = s.distractors;
  j["light"] = {{"angle_deg", s.light_angle_deg}, {"strength", s.light_strength}};
  j["cast_bgr"] = {s.cast[0], s.cast[1], s.cast[2]};
  j["blur_sigma"] = s.blur_sigma;
  j["noise_sigma"] = s.noise_sigma;
  if (s.thumb_reach != 1 || s.sleeve_from != -1.25)  // conditions: paper
    j["paper"] = {{"thumb_reach", s.thumb_reach}, {"thumb_angle_deg", s.thumb_angle_deg}, {"sleeve_from", s.sleeve_from}};
  if (s.desk || s.own_face || s.backlight || s.thumb_angle_deg != 0) {
    j["extras"] = {{"desk", s.desk}, {"own_face", s.own_face}, {"backlight", s.backlight}, {"thumb_angle_deg", s.thumb_angle_deg}};
    if (s.own_face) j["extras"]["face"] = {s.face_x, s.face_y, s.face_w};
  }
  json tips = json::array();
  for (auto& t : fingertips(s)) tips.push_back({t.x, t.y});
  j["fingertips"] = tips;
  return j.dump(1);
}

}  // namespace gf::synth
