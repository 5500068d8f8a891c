#pragma once
/// @file types.hpp
/// The closed set of port types that travel between nodes, and the immutable shared Packet that carries them.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include <opencv2/core.hpp>

#define GF_API __attribute__((visibility("default")))

namespace gf {

/// (Core's public headers stay C++17: the ROS 1 plugins build with it.)
/// A packet type: the built-in ones (Frame, Mask, HandRegions, Features, Gesture, Command, RobotState) and any a
/// plugin registers under a name (GF_PACKET_TYPE). Port types are checked when a graph is validated, across
/// plugins, so a mismatch never reaches run time. Two plugins that name the same type share it: the name is the
/// contract (put the struct in a header both include).
class PortType {
 public:
  constexpr PortType() = default;
  constexpr explicit PortType(std::uint16_t id) : id_(id) {}
  constexpr std::uint16_t id() const { return id_; }
  constexpr bool operator==(const PortType& o) const { return id_ == o.id_; }
  constexpr bool operator!=(const PortType& o) const { return id_ != o.id_; }
  constexpr bool operator<(const PortType& o) const { return id_ < o.id_; }

  static const PortType Frame, Mask, HandRegions, Features, Gesture, Command, RobotState;

 private:
  std::uint16_t id_ = 0;
};
inline constexpr PortType PortType::Frame{0};
inline constexpr PortType PortType::Mask{1};
inline constexpr PortType PortType::HandRegions{2};
inline constexpr PortType PortType::Features{3};
inline constexpr PortType PortType::Gesture{4};
inline constexpr PortType PortType::Command{5};
inline constexpr PortType PortType::RobotState{6};

/// The name of a packet type ("Frame", or the name a plugin registered).
GF_API const char* port_type_name(PortType t);
/// The type registered under `name`, registering it on first use (thread-safe; the same name gives the same type
/// in every plugin). Built-in names give the built-in types.
GF_API PortType register_packet_type(const std::string& name);
/// The same, naming the C++ type behind it (typeid name and size): a second registration of `name` for another
/// struct throws std::logic_error naming both, so two plugins cannot alias different payloads under one name.
GF_API PortType register_packet_type(const std::string& name, const char* cpp_type, std::size_t size);
/// Every packet type known now, built-in first, then in registration order.
GF_API std::vector<std::string> packet_type_names();

/// A camera or dataset image. Sequence number and timestamp live in the Packet header.
struct Frame {
  cv::Mat bgr;                       ///< CV_8UC3, BGR
  std::string source;                ///< source node id or file name
  std::optional<std::string> label;  ///< ground-truth label, where the data has one
  cv::Mat truth_mask;                ///< ground-truth hand mask (CV_8UC1), may be empty
};

/// A binary image, CV_8UC1 with values 0 or 255.
struct Mask {
  cv::Mat mask;
};

struct HandRegion {
  std::vector<cv::Point> contour;
  cv::Rect box;
  cv::Point2d centroid;
  double area = 0;
};

/// Candidate hand regions after gating. An empty `reject_reason` means the frame was accepted.
struct HandRegions {
  std::vector<HandRegion> regions;
  cv::Size image_size;
  std::string reject_reason;
};

/// A named feature vector.
struct Features {
  std::vector<std::string> names;
  std::vector<double> values;
  std::vector<cv::Point2f> points;  ///< keypoints behind the features (e.g. fingertips), for overlays
  std::string reject_reason;
};

/// A recognized (or rejected) gesture.
struct Gesture {
  std::string label;
  double score = 0;
  bool rejected = false;
  std::string reason;
};

/// A robot-agnostic motion command.
struct Command {
  std::string action;  ///< forward, backward, turn_left, turn_right, stop, turn_back, sit_down, stand_up
  double linear = 0;   ///< m/s
  double angular = 0;  ///< rad/s
  int steps = 0;       ///< for walking robots
  std::string reason;
};

/// What a robot backend reports back.
struct RobotState {
  double x = 0, y = 0, theta = 0;  ///< ground-truth pose
  double v = 0, w = 0;             ///< velocities
  double odom_x = 0, odom_y = 0, odom_theta = 0;
  std::string mode;   ///< the action or motion being executed
  double z = 0;       ///< height of the body's origin (walking robots: the torso)
  std::string phase;  ///< where in its motion (walking robots: standing, stepping, stopping, keyframe k/n, fallen)
  int steps = 0;      ///< steps taken so far, counted from foot contacts (walking robots)
  bool fallen = false;
};

/// One node's share of a frame's path through the graph.
struct TraceEntry {
  std::string node;
  float process_us = 0;  ///< wall time in process()
  float cpu_us = -1;     ///< the calling thread's CPU time in process(); -1 unless RunOptions::cpu_time
};

/// Which PortType a C++ payload type travels as. Built-in types are fixed; plugins declare theirs with
/// GF_PACKET_TYPE(MyStruct, "MyStruct") at namespace scope (outside any namespace).
template <class T> struct PortTraits;
#define GF_PORT_TRAIT(T)                                         \
  template <> struct PortTraits<T> {                             \
    static constexpr PortType type() { return PortType::T; }     \
  };
GF_PORT_TRAIT(Frame)
GF_PORT_TRAIT(Mask)
GF_PORT_TRAIT(HandRegions)
GF_PORT_TRAIT(Features)
GF_PORT_TRAIT(Gesture)
GF_PORT_TRAIT(Command)
GF_PORT_TRAIT(RobotState)
#undef GF_PORT_TRAIT

/// A plugin's own packet type, registered by name the first time it is used (e.g. by the node spec that names it).
#define GF_PACKET_TYPE(T, NAME)                                                  \
  template <> struct gf::PortTraits<T> {                                         \
    static gf::PortType type() {                                                 \
      static const gf::PortType t = gf::register_packet_type(NAME, typeid(T).name(), sizeof(T)); \
      return t;                                                                  \
    }                                                                            \
  };

/// An immutable, shared value with a header (sequence number, timestamp). Copying a Packet copies a pointer:
/// one camera frame feeds any number of consumers without copying pixels.
class Packet {
 public:
  Packet() = default;

  template <class T>
  static Packet make(T value, std::uint64_t seq, double timestamp) {
    Packet p;
    p.type_ = PortTraits<T>::type();
    p.seq_ = seq;
    p.timestamp_ = timestamp;
    p.data_ = std::make_shared<const T>(std::move(value));
    return p;
  }

  bool empty() const { return data_ == nullptr; }
  PortType type() const { return type_; }
  std::uint64_t seq() const { return seq_; }
  double timestamp() const { return timestamp_; }

  /// The payload; throws std::logic_error when the packet is empty or holds another type.
  template <class T>
  const T& get() const {
    if (!data_ || type_ != PortTraits<T>::type()) bad_get(PortTraits<T>::type());
    return *static_cast<const T*>(data_.get());
  }

  /// Same payload, new header.
  Packet restamped(std::uint64_t seq, double timestamp) const {
    Packet p = *this;
    p.seq_ = seq;
    p.timestamp_ = timestamp;
    return p;
  }

  /// Where the frame has been: the nodes on its path so far with their process() time (and CPU time, when the run
  /// measures it). Set by the runtime.
  GF_API const std::vector<TraceEntry>& trace() const;
  /// Steady-clock time (s) at which the frame entered the graph (its source emitted it); 0 if unknown.
  double origin() const { return origin_; }
  /// The runtime's: attach the path and origin.
  void set_trace(std::shared_ptr<const std::vector<TraceEntry>> t, double origin) {
    trace_ = std::move(t);
    origin_ = origin;
  }

 private:
  [[noreturn]] GF_API void bad_get(PortType wanted) const;
  PortType type_ = PortType::Frame;
  std::uint64_t seq_ = 0;
  double timestamp_ = 0;
  double origin_ = 0;
  std::shared_ptr<const void> data_;
  std::shared_ptr<const std::vector<TraceEntry>> trace_;
};

/// Seconds on the steady clock, the time base of Packet::origin().
GF_API double steady_seconds();
/// Sleeps until steady_seconds() reaches `t` (returns at once if it has): live sources pace frames with it.
GF_API void sleep_until_steady(double t);

}  // namespace gf
