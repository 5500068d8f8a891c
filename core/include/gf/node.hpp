#pragma once
/// @file node.hpp
/// The node API: a static spec (typed ports, parameter schema) read before any node is built, and the
/// open/process/close lifecycle. A node is never run concurrently with itself, so its state needs no locks.
#include <cstdint>
#include <map>
#include <memory>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "gf/port.hpp"
#include "gf/status.hpp"
#include "gf/trainer.hpp"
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
  bool writes = false;  ///< the value is a file the node writes (listed by `gestureflow run` at the end)

  ParamSpec& range(double lo, double hi) { min = lo; max = hi; return *this; }
  ParamSpec& above(double lo) { min = lo; min_exclusive = true; return *this; }
  ParamSpec& at_least(double lo) { min = lo; return *this; }
  ParamSpec& at_most(double hi) { max = hi; return *this; }
  ParamSpec& open_range(double lo, double hi) { min = lo; max = hi; min_exclusive = max_exclusive = true; return *this; }
  ParamSpec& size(std::size_t n) { length = n; return *this; }
  ParamSpec& describe(std::string d) { doc = std::move(d); return *this; }
  /// The YAML must set it (the default is dropped).
  ParamSpec& require() { required = true; default_value = YAML::Node(); return *this; }
  /// The value names a file (or folder) the node writes: `gestureflow run` lists it, with its size, at the end.
  ParamSpec& output() { writes = true; return *this; }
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

/// A node type's trainer (gf/trainer.hpp).
struct TrainerSpec {
  /// Input port whose packets form the training set; empty: a file trainer (its data are files, `--data`).
  std::string input;
  /// Where labels come from: "frame" (the label of the frame each packet belongs to) is the one source today.
  std::string labels = "frame";
  /// The param the node reads its artifact from; train writes the artifact there unless `--out` says otherwise.
  std::string artifact_param = "model";
  /// File trainers: what `--data` takes.
  std::string data_doc;
  /// Options, validated like node params (`--opt NAME=VALUE`).
  std::vector<ParamSpec> options;
  /// Legacy command-line flags kept as aliases of options, e.g. {"folds", "folds"} makes `--folds 5` mean
  /// `--opt folds=5`. The command registers each flag once, shared by every trainer that names it.
  std::vector<std::pair<std::string, std::string>> flag_aliases;
  /// Extra subcommand names that run this trainer on `--data` files (e.g. `fit-skin TABLE`).
  std::vector<std::string> command_aliases;
  /// A file trainer may run without an artifact path: it then only reports.
  bool artifact_optional = false;
  std::string doc;  ///< one paragraph: what it fits and how
  TrainFn fit;
};

struct PortSpec {
  std::string tag;  ///< UPPER_CASE
  PortType type = PortType::Frame;
  bool optional = false;  ///< inputs only: may be left unconnected
  std::string doc;
  std::optional<QueuePolicy> default_policy;  ///< outputs only: policy of streams it produces unless YAML says
};

/// What a source node opens, so `--source SCHEME:ARG`, `--source FILE` and `--dataset PATH` resolve through the
/// registry (a user's source plugin can claim `realsense:` without touching the command).
struct SourceUriSpec {
  std::vector<std::string> schemes;     ///< e.g. {"video"}: `--source video:clip.avi`
  std::vector<std::string> extensions;  ///< lower case with the dot, e.g. {".avi", ".mp4"}: `--source clip.avi`
  bool directories = false;             ///< a folder path is one of this source's inputs
  std::string arg_param = "path";       ///< the param the part after "SCHEME:" (or the path) sets
  /// Params set when the scheme is given with no argument (e.g. `--source synth-sequence`).
  std::map<std::string, std::string> bare_defaults;
  /// Reads a labeled dataset (classes, aliases, split, split_by, ... as core's dataset_options()): train and
  /// compare split it and read its labels before the run.
  bool dataset = false;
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
  /// Set for sources: the URIs and files it opens.
  std::optional<SourceUriSpec> source_uri;
  /// A sink that records per-frame results (its Gesture input is the pipeline's answer, e.g. for compare).
  bool results_sink = false;
  /// Set for trainable nodes: how `gestureflow train` fits the node's artifact (gf/trainer.hpp).
  std::optional<TrainerSpec> trainer;
  /// Checks across params (a speed within its limit, a stop within its deadline), run by validation once every
  /// param passed its own check. `at` names the param whose YAML value the error points to (the node's line when
  /// it is left at its default); `check` gets the params with defaults filled in and returns the error, or "".
  struct ParamRule {
    std::string at;
    std::string doc;  ///< the rule in words, for inspect and docs/nodes.md
    std::function<std::string(const Params&)> check;
  };
  std::vector<ParamRule> param_rules;
  NodeSpec& rule(std::string at, std::string doc, std::function<std::string(const Params&)> check) {
    param_rules.push_back({std::move(at), std::move(doc), std::move(check)});
    return *this;
  }
  /// The first rule `p` breaks, as "param 'AT': error", or "": what open() checks for a node built without
  /// validation (validation itself reports every broken rule at its YAML line).
  std::string rule_error(const Params& p) const {
    for (const auto& r : param_rules)
      if (std::string e = r.check(p); !e.empty()) return "param '" + r.at + "': " + e;
    return {};
  }

  /// Typed ports (gf/port.hpp): the same constants process() uses.
  template <class T>
  NodeSpec& input(const In<T>& port) {
    inputs.push_back({std::string(port.tag), PortTraits<T>::type(), port.optional, std::string(port.doc), std::nullopt});
    return *this;
  }
  template <class T>
  NodeSpec& output(const Out<T>& port, std::optional<QueuePolicy> pol = std::nullopt) {
    outputs.push_back({std::string(port.tag), PortTraits<T>::type(), false, std::string(port.doc), pol});
    return *this;
  }
  /// Every param of a ParamSchema (gf/param_schema.hpp), in declaration order.
  template <class Schema>
  NodeSpec& params_from(const Schema& schema) {
    for (auto& p : schema.specs()) params.push_back(p);
    return *this;
  }
  NodeSpec& trainable(TrainerSpec t) { trainer = std::move(t); return *this; }
  NodeSpec& opens(SourceUriSpec u) { source_uri = std::move(u); return *this; }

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
  /// Typed access (gf/port.hpp): the type comes from the port constant.
  template <class T>
  const T& in(const In<T>& port) const {
    return input(port.tag).template get<T>();
  }
  template <class T>
  bool has(const In<T>& port) const {
    return !input(port.tag).empty();
  }
  template <class T>
  const Packet& packet(const In<T>& port) const {
    return input(port.tag);
  }
  template <class T, class V>
  void emit(const Out<T>& port, V&& value) {
    emit_packet(port.tag, Packet::make<T>(T(std::forward<V>(value)), seq_, timestamp_));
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
