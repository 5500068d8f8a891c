#pragma once
// Procedural gesture scenes with pixel-exact ground truth, for `gestureflow synth`, the SynthSource node and
// the tests. A hand is a palm, four two-segment fingers and a thumb, a wrist/forearm that runs off the image
// (optionally in a sleeve), drawn from primitives in hand-local units (palm width = 1) without anti-aliasing, so
// the mask is exactly the skin pixels of the hand. Scenes vary skin tone (light to dark), pose (which fingers
// make a count), spread, bend, in-plane rotation, scale, position, handedness, lighting gradient, colour cast,
// blur and sensor noise, over plain, gradient or cluttered backgrounds with optional face-like blobs and
// skin-coloured distractors. Everything random comes from one seed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace gf::synth {

enum class Difficulty { Easy, Medium, Hard };
Difficulty parse_difficulty(const std::string& s);  // throws std::invalid_argument
const char* difficulty_name(Difficulty d);

/// Fixed traits of one simulated person (shared by all their scenes).
struct Person {
  int id = 0;
  cv::Vec3b skin;                      // BGR
  std::array<double, 5> length{};      // finger length factors (thumb, index, middle, ring, pinky)
  double palm_px = 120;                // palm width at 640x480
  bool left_hand = false;
  bool sleeve = false;
  cv::Vec3b sleeve_color;
};

/// Everything that determines one rendered scene.
struct Scene {
  int width = 640, height = 480;
  int fingers = 0;                      // raised fingers = the label
  std::array<bool, 5> raised{};         // thumb, index, middle, ring, pinky
  Person person;
  double cx = 320, cy = 260;            // palm centre (px)
  double palm_px = 120;                 // palm width (px)
  double rotation_deg = 0;              // in-plane, 0 = fingers up
  double spread = 1;                    // finger fan factor
  std::array<double, 5> bend_deg{};     // bend at the middle joint of raised fingers
  std::string background = "plain";     // plain | gradient | clutter
  cv::Vec3b wall, wall2;
  int clutter = 0;
  bool face = false;
  int distractors = 0;
  double light_angle_deg = 0, light_strength = 0;  // multiplicative gradient across the image
  cv::Vec3d cast{1, 1, 1};              // per-channel gain (B, G, R)
  double blur_sigma = 0, noise_sigma = 0;
  std::uint64_t detail_seed = 0;        // placement of clutter, face, distractors
  std::uint64_t noise_seed = 0;         // offset into the noise tile
  // Extras (Options::extras): what real photos show and the papers' conditions exclude. All off by default.
  bool desk = false;                    // a wooden/beige desk across the lower image, behind the hand
  cv::Vec3b desk_color;
  double desk_top = 0;                  // image y of the desk's edge
  bool own_face = false;                // the person's face, neck and shirt beside the hand, in their own skin
  double face_x = 0, face_y = 0, face_w = 0;
  cv::Vec3b shirt_color;
  bool backlight = false;               // a bright window behind, the hand in shadow
  double backlight_dim = 1;             // hand brightness factor under backlight
  double sleeve_from = -1.25;           // hand-local y where a sleeve begins (the wrist is at -0.4)
  double thumb_reach = 1;               // thumb length factor (the papers' open hand: the thumb spread up and out)
  double thumb_angle_deg = 0;           // non-zero: the raised thumb points this far from up (e.g. -90: sideways)
};

struct Rendered {
  cv::Mat bgr;   // CV_8UC3
  cv::Mat mask;  // CV_8UC1, 255 = hand skin (palm, fingers, wrist/forearm skin; not the sleeve)
};

/// Extras a scene may get, each named as on the command line (`gestureflow synth --extras desk,face,...`).
enum Extra : unsigned { kDesk = 1, kFace = 2, kBacklight = 4, kWarm = 8, kThumb = 16 };
/// "desk,face,backlight,warm,thumb" or "all" -> bits; throws std::invalid_argument naming an unknown one.
unsigned parse_extras(const std::vector<std::string>& names);
std::vector<std::string> extra_names();

struct Options {
  int width = 640, height = 480;
  Difficulty difficulty = Difficulty::Medium;
  unsigned extras = 0;  ///< Extra bits; each extra is drawn in about half the scenes (thumb: whenever the thumb is up)
  /// The papers' conditions: each count in its one canonical pose (1 = index, 2 = index + middle, 3 = index to
  /// ring, 4 = the four fingers, 5 = the open hand, 0 = a fist), a plain wall, long sleeves, a frontal upright hand,
  /// even light. Draws the same random numbers as without it, then overrides those traits.
  bool paper = false;
};

/// The one pose both papers show for `count` (0..5): index first, the thumb only in 5.
std::array<bool, 5> paper_fingers(int count);

class Renderer {
 public:
  explicit Renderer(std::uint64_t seed);
  /// A new simulated person.
  Person sample_person(const Options& o);
  /// A random scene of `person` showing `fingers` raised fingers (0..5), in one of several poses.
  Scene sample_scene(const Person& person, int fingers, const Options& o);
  /// Renders a scene (deterministic for a given scene).
  Rendered render(const Scene& s);
  /// The scene as JSON (the render parameters written beside each image).
  static std::string to_json(const Scene& s);

 private:
  cv::RNG rng_;
  int next_person_ = 0;
  cv::Mat noise_tile_;  // CV_8SC3, N(0, 16) values, reused at random offsets: cheap sensor noise
};

/// One segment of a timed gesture sequence: `fingers` raised for `seconds`.
struct Segment {
  int fingers = 0;
  double seconds = 1;
};
/// "5:2,0:1.5,2:2" (count:seconds, ...). Throws std::invalid_argument with the offending item.
std::vector<Segment> parse_sequence(const std::string& spec);

/// Frames of one person showing a timed gesture sequence, the hand drifting slowly, one scene setting (background,
/// lighting) throughout: the recording the robot demos replay.
class SequenceGenerator {
 public:
  SequenceGenerator(std::uint64_t seed, const Options& o, std::vector<Segment> segments, double fps);
  long long total_frames() const { return total_; }
  /// Renders frame `n` (0-based, n < total_frames()); `fingers` gets its label.
  Rendered frame(long long n, int& fingers, Scene* scene = nullptr);

 private:
  Renderer renderer_;
  std::vector<Segment> segments_;
  std::vector<Scene> bases_;  // one per segment, sharing the first one's placement and setting
  std::vector<long long> starts_;
  double fps_;
  long long total_ = 0;
};

/// Image positions of the raised fingertips of a scene (for tests and overlays).
std::vector<cv::Point2d> fingertips(const Scene& s);

/// Which fingers make `count` in pose number `pose` (several poses per count).
std::array<bool, 5> pose_fingers(int count, int pose);
int pose_count(int count);

}  // namespace gf::synth
