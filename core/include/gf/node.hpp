#pragma once
/// @file node.hpp
/// The node API: a static spec (typed ports, parameter schema) read before any node is built, and the
/// open/process/close lifecycle. A node is never run concurrently with itself, so its state needs no locks.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "gf/status.hpp"
#include "gf/types.hpp"

namespace gf {

/// How a stream's queue behaves when its consumer falls behind.
enum class QueuePolicy {
  Block,       ///< lossless: the producer waits (recorded data)
  DropOldest,  ///< bounded: the oldest queued packet is dropped
  Latest,      ///< live: keep only the newest, and at most one frame in flight downstream
};
GF_API const char* queue_policy_name(QueuePolicy p);
GF_API std::optional<QueuePolicy> parse_queue_policy(std::string_view s);

enum class ParamType { Bool, Int, Double, String, Enum, DoubleList, StringList, Map };
GF_API const char* param_type_name(ParamType t);

/// One entry of a node's parameter schema. Drives validation, `gestureflow inspect` and the docs.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  YAML::Node default_value;  ///< null when the parameter is required
  bool required = false;
  std::optional<double> min, max;  ///< numeric range (for lists: of every element)
  bool min_exclusive = false, max_exclusive = false;
  std::vector<std::string> choices;  ///< for Enum
  std::optional<std::size_t> length;  ///< exact element count for lists
  std::string doc;

  ParamSpec& range(double lo, double hi) { min = lo; max = hi; return *this; }
  ParamSpec& above(double lo) { min = lo; min_exclusive = true; return *this; }
  ParamSpec& at_least(double lo) { min = lo; return *this; }
  ParamSpec& at_most(double hi) { max = hi; return *this; }
  ParamSpec& open_range(double lo, double hi) { min = lo; max = hi; min_exclusive = max_exclusive = true; return *this; }
  ParamSpec& size(std::size_t n) { length = n; return *this; }
  ParamSpec& describe(std::string d) { doc = std::move(d); return *this; }
  /// The range as text, e.g. "(0, 50]"; empty when unbounded.
  GF_API std::string range_text() const;
};

GF_API ParamSpec param_bool(std::string name, bool def, std::string doc = {});
GF_API ParamSpec param_int(std::string name, long long def, std::string doc = {});
GF_API ParamSpec param_double(std::string name, double def, std::string doc = {});
GF_API ParamSpec param_string(std::string name, std::string def, std::string doc = {});
GF_API ParamSpec param_enum(std::string name, std::string def, std::vector<std::string> choices, std::string doc = {});
GF_API ParamSpec param_doubles(std::string name, std::vector<double> def, std::string doc = {});
GF_API ParamSpec param_strings(std::string name, std::vector<std::string> def, std::string doc = {});
GF_API ParamSpec param_map(std::string name, std::string doc = {});  ///< any YAML map; default {}
/// A parameter with no default that the YAML must set.
GF_API ParamSpec param_required(std::string name, ParamType type, std::string doc = {});

struct PortSpec {
  std::string tag;  ///< UPPER_CASE
  PortType type = PortType::Frame;
  bool optional = false;  ///< inputs only: may be left unconnected
  std::string doc;
  std::optional<QueuePolicy> default_policy;  ///< outputs only: policy of streams it produces unless YAML says
};

/// The static contract of a node type.
struct NodeSpec {
  std::string type;  ///< PascalCase
  std::string summary;  ///< one line
  std::string doc;      ///< purpose, paper and section it reproduces
  std::vector<PortSpec> inputs, outputs;
  std::vector<ParamSpec> params;
  std::string example;    ///< a short YAML example
  bool blocking_io = false;  ///< runs on the I/O thread (camera reads, robot stepping)

  NodeSpec& input(std::string tag, PortType t, std::string d = {}) {
    inputs.push_back({std::move(tag), t, false, std::move(d), std::nullopt});
    return *this;
  }
  NodeSpec& optional_input(std::string tag, PortType t, std::string d = {}) {
    inputs.push_back({std::move(tag), t, true, std::move(d), std::nullopt});
    return *this;
  }
  NodeSpec& output(std::string tag, PortType t, std::string d = {}, std::optional<QueuePolicy> pol = std::nullopt) {
    outputs.push_back({std::move(tag), t, false, std::move(d), pol});
    return *this;
  }
  NodeSpec& param(ParamSpec p) { params.push_back(std::move(p)); return *this; }

  bool is_source() const { return inputs.empty(); }
  GF_API const ParamSpec* find_param(std::string_view name) const;
  GF_API int input_index(std::string_view tag) const;   ///< -1 when absent
  GF_API int output_index(std::string_view tag) const;  ///< -1 when absent
};

/// Validated parameter values, defaults filled in.
class GF_API Params {
 public:
  Params() = default;
  void set(const std::string& name, YAML::Node value) { values_[name] = std::move(value); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const YAML::Node& raw(const std::string& name) const;
  template <class T>
  T get(const std::string& name) const {
    return raw(name).as<T>();
  }
  const std::map<std::string, YAML::Node>& all() const { return values_; }

 private:
  std::map<std::string, YAML::Node> values_;
};

/// What a node sees during one process() call: the aligned input packets of one frame, and where to emit.
class GF_API ProcessContext {
 public:
  ProcessContext(const NodeSpec& spec, std::string node_id);

  const std::string& node_id() const { return node_id_; }
  std::uint64_t seq() const { return seq_; }
  double timestamp() const { return timestamp_; }

  /// The input packet on port `tag` (empty for an unconnected optional input).
  const Packet& input(std::string_view tag) const;
  const Packet& input(int index) const { return inputs_[index]; }
  bool has_input(std::string_view tag) const { return !input(tag).empty(); }
  template <class T>
  const T& in(std::string_view tag) const {
    return input(tag).get<T>();
  }

  /// Emit a value on output `tag`, stamped with this call's sequence number and timestamp.
  template <class T>
  void emit(std::string_view tag, T value) {
    emit_packet(tag, Packet::make<T>(std::move(value), seq_, timestamp_));
  }
  /// Emit a ready packet (keeps its own header). Its type must match the port's.
  void emit_packet(std::string_view tag, Packet p);
  void emit_packet(int index, Packet p);

  /// Ask the graph to stop (as Ctrl-C does): sources stop, queued frames drain. E.g. a window's "q".
  void request_stop() { stop_requested_ = true; }
  bool stop_requested() const { return stop_requested_; }

  /// Sources: set the header of the packets emitted next.
  void set_clock(std::uint64_t seq, double timestamp) { seq_ = seq; timestamp_ = timestamp; }

  // Runtime side.
  void reset(std::uint64_t seq, double timestamp);
  std::vector<Packet>& inputs() { return inputs_; }
  std::vector<Packet>& outputs() { return outputs_; }
  const NodeSpec& spec() const { return *spec_; }

 private:
  const NodeSpec* spec_;
  std::string node_id_;
  std::uint64_t seq_ = 0;
  double timestamp_ = 0;
  std::vector<Packet> inputs_, outputs_;
  bool stop_requested_ = false;
};

/// Base class of every node.
class GF_API Node {
 public:
  virtual ~Node();
  /// Called once before the first frame, with validated parameters.
  virtual Status open(const Params& params);
  /// Called per aligned input set (or repeatedly for a source, until it returns end_of_stream()).
  virtual Status process(ProcessContext& ctx) = 0;
  /// Called once after the last frame, also after an error stopped the graph.
  virtual Status close();
};

}  // namespace gf
