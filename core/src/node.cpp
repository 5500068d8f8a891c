#include "gf/node.hpp"
#include "gf/param_schema.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace gf {

const char* queue_policy_name(QueuePolicy p) {
  switch (p) {
    case QueuePolicy::Block: return "block";
    case QueuePolicy::DropOldest: return "drop_oldest";
    case QueuePolicy::Latest: return "latest";
  }
  return "?";
}

std::optional<QueuePolicy> parse_queue_policy(std::string_view s) {
  if (s == "block") return QueuePolicy::Block;
  if (s == "drop_oldest") return QueuePolicy::DropOldest;
  if (s == "latest") return QueuePolicy::Latest;
  return std::nullopt;
}

const char* param_type_name(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Double: return "double";
    case ParamType::String: return "string";
    case ParamType::Enum: return "enum";
    case ParamType::DoubleList: return "list of double";
    case ParamType::StringList: return "list of string";
    case ParamType::Map: return "map";
  }
  return "?";
}

static std::string num(double v) {
  std::ostringstream o;
  if (v == static_cast<double>(static_cast<long long>(v)) && std::abs(v) < 1e15)
    o << static_cast<long long>(v);
  else
    o << v;
  return o.str();
}

std::string ParamSpec::range_text() const {
  if (!min && !max) return {};
  std::string s = min ? (min_exclusive ? "(" : "[") + num(*min) : "(-inf";
  s += ", ";
  s += max ? num(*max) + (max_exclusive ? ")" : "]") : "inf)";
  return s;
}

// Shortest text that reads back as the same double ("117.4", not "117.40000000000001").
static YAML::Node double_node(double v);
namespace detail {
YAML::Node default_node(double v) { return double_node(v); }
}  // namespace detail
static YAML::Node double_node(double v) {
  char buf[64];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return YAML::Node(std::string(buf));
}

static ParamSpec make(std::string name, ParamType t, YAML::Node def, std::string doc) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = t;
  p.default_value = std::move(def);
  p.doc = std::move(doc);
  return p;
}

ParamSpec param_bool(std::string name, bool def, std::string doc) {
  return make(std::move(name), ParamType::Bool, YAML::Node(def), std::move(doc));
}
ParamSpec param_int(std::string name, long long def, std::string doc) {
  return make(std::move(name), ParamType::Int, YAML::Node(def), std::move(doc));
}
ParamSpec param_double(std::string name, double def, std::string doc) {
  return make(std::move(name), ParamType::Double, double_node(def), std::move(doc));
}
ParamSpec param_string(std::string name, std::string def, std::string doc) {
  return make(std::move(name), ParamType::String, YAML::Node(def), std::move(doc));
}
ParamSpec param_enum(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  auto p = make(std::move(name), ParamType::Enum, YAML::Node(def), std::move(doc));
  p.choices = std::move(choices);
  return p;
}
ParamSpec param_doubles(std::string name, std::vector<double> def, std::string doc) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double d : def) n.push_back(double_node(d));
  return make(std::move(name), ParamType::DoubleList, n, std::move(doc));
}
ParamSpec param_strings(std::string name, std::vector<std::string> def, std::string doc) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (auto& d : def) n.push_back(d);
  return make(std::move(name), ParamType::StringList, n, std::move(doc));
}
ParamSpec param_map(std::string name, std::string doc) {
  return make(std::move(name), ParamType::Map, YAML::Node(YAML::NodeType::Map), std::move(doc));
}
ParamSpec param_required(std::string name, ParamType type, std::string doc) {
  auto p = make(std::move(name), type, YAML::Node(), std::move(doc));
  p.required = true;
  return p;
}

const ParamSpec* NodeSpec::find_param(std::string_view name) const {
  for (auto& p : params)
    if (p.name == name) return &p;
  return nullptr;
}
int NodeSpec::input_index(std::string_view tag) const {
  for (std::size_t i = 0; i < inputs.size(); ++i)
    if (inputs[i].tag == tag) return static_cast<int>(i);
  return -1;
}
int NodeSpec::output_index(std::string_view tag) const {
  for (std::size_t i = 0; i < outputs.size(); ++i)
    if (outputs[i].tag == tag) return static_cast<int>(i);
  return -1;
}

const YAML::Node& Params::raw(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::out_of_range("no parameter '" + name + "'");
  return it->second;
}

ProcessContext::ProcessContext(const NodeSpec& spec, std::string node_id)
    : spec_(&spec), node_id_(std::move(node_id)), inputs_(spec.inputs.size()), outputs_(spec.outputs.size()) {}

static const Packet kEmpty;

const Packet& ProcessContext::input(std::string_view tag) const {
  int i = spec_->input_index(tag);
  if (i < 0) throw std::logic_error("node '" + node_id_ + "' has no input '" + std::string(tag) + "'");
  return inputs_[i];
}

void ProcessContext::emit_packet(std::string_view tag, Packet p) {
  int i = spec_->output_index(tag);
  if (i < 0) throw std::logic_error("node '" + node_id_ + "' has no output '" + std::string(tag) + "'");
  emit_packet(i, std::move(p));
}

void ProcessContext::emit_packet(int index, Packet p) {
  const auto& port = spec_->outputs.at(index);
  if (!p.empty() && p.type() != port.type)
    throw std::logic_error("node '" + node_id_ + "' emitted a " + port_type_name(p.type()) + " on output '" +
                           port.tag + "', which is " + port_type_name(port.type));
  outputs_[index] = std::move(p);
}

void ProcessContext::reset(std::uint64_t seq, double timestamp) {
  seq_ = seq;
  timestamp_ = timestamp;
  for (auto& o : outputs_) o = Packet();
}

Node::~Node() = default;
Status Node::open(const Params&) { return Status::ok(); }
Status Node::close() { return Status::ok(); }

}  // namespace gf
