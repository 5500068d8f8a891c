#include "node_runner.hpp"

#include <stdexcept>

namespace gf::testing {

NodeRunner::NodeRunner(const std::string& type, const std::string& params_yaml, const Registry& registry) {
  const NodeTypeInfo* info = registry.find(type);
  if (!info) {
    error_ = "unknown node type '" + type + "'";
    return;
  }
  spec_ = info->spec;
  factory_ = info->factory;
  init(params_yaml);
}

NodeRunner::NodeRunner(const NodeSpec& spec, const NodeFactory& factory, const std::string& params_yaml)
    : spec_(spec), factory_(factory) {
  init(params_yaml);
}

void NodeRunner::init(const std::string& params_yaml) {
  NodeConfig cfg;
  cfg.id = "under_test";
  cfg.type = spec_.type;
  cfg.loc = {"<params>", 1, 1};
  YAML::Node p;
  try {
    p = YAML::Load(params_yaml);
  } catch (const YAML::Exception& e) {
    error_ = "params are not valid YAML: " + e.msg;
    return;
  }
  if (p.IsMap())
    for (auto it = p.begin(); it != p.end(); ++it)
      cfg.params[it->first.Scalar()] = ParamValue{it->second, {"<params>", 1, 1}, {"<params>", 1, 1}};
  Diagnostics d;
  check_node_params(cfg, spec_, d);
  if (!d.empty()) {
    error_ = d.str();
    return;
  }
  node_ = factory_();
  ctx_ = std::make_unique<ProcessContext>(spec_, cfg.id);
  Status st = node_->open(resolve_params(cfg, spec_));
  if (st.is_error()) error_ = "open failed: " + st.message();
}

NodeRunner::~NodeRunner() {
  if (node_ && !closed_ && ok()) node_->close();
}

void NodeRunner::push_packet(const std::string& tag, Packet p) {
  int i = spec_.input_index(tag);
  if (i < 0) throw std::invalid_argument("node type " + spec_.type + " has no input '" + tag + "'");
  ctx_->inputs()[i] = std::move(p);
}

Status NodeRunner::run() {
  if (!ok()) return Status::error(error_);
  std::uint64_t seq = next_seq_;
  double ts = static_cast<double>(seq) / 30.0;
  for (auto& in : ctx_->inputs())
    if (!in.empty()) {
      seq = in.seq();
      ts = in.timestamp();
      break;
    }
  if (spec_.is_source())
    ctx_->reset(ctx_->seq(), ctx_->timestamp());
  else
    ctx_->reset(seq, ts);
  Status st;
  try {
    st = node_->process(*ctx_);
  } catch (const std::exception& e) {
    st = Status::error(std::string("exception: ") + e.what());
  }
  for (std::size_t k = 0; k < ctx_->outputs().size(); ++k)
    if (!ctx_->outputs()[k].empty()) out_[spec_.outputs[k].tag].push_back(ctx_->outputs()[k]);
  for (auto& in : ctx_->inputs()) in = Packet();
  next_seq_ = seq + 1;
  return st;
}

const std::vector<Packet>& NodeRunner::outputs(const std::string& tag) const {
  static const std::vector<Packet> none;
  auto it = out_.find(tag);
  return it == out_.end() ? none : it->second;
}

Status NodeRunner::close() {
  closed_ = true;
  return node_ ? node_->close() : Status::ok();
}

}  // namespace gf::testing
