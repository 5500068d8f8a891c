#pragma once
// One-node test harness (linked into tests only): build a node from its spec and params, push packets,
// run process() once, read what it emitted — without a graph or a scheduler.
//
//   gf::testing::NodeRunner r("Threshold", "{threshold: 100}");
//   ASSERT_TRUE(r.ok()) << r.error();
//   r.push("FRAME", gf::Frame{img});
//   ASSERT_TRUE(r.run().is_ok());
//   const gf::Mask& m = r.last<gf::Mask>("MASK");
#include <map>
#include <string>
#include <vector>

#include "gf/graph_config.hpp"
#include "gf/registry.hpp"

namespace gf::testing {

class NodeRunner {
 public:
  NodeRunner(const std::string& type, const std::string& params_yaml = "{}",
             const Registry& registry = Registry::global());
  NodeRunner(const NodeSpec& spec, const NodeFactory& factory, const std::string& params_yaml = "{}");
  ~NodeRunner();

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const NodeSpec& spec() const { return spec_; }

  /// Queues an input for the next run(), stamped with the next sequence number.
  template <class T>
  void push(const std::string& tag, T value) {
    push_packet(tag, Packet::make<T>(std::move(value), next_seq_, static_cast<double>(next_seq_) / 30.0));
  }
  void push_packet(const std::string& tag, Packet p);

  /// One process() call with the pushed inputs.
  Status run();
  /// Everything emitted on `tag` so far, in order.
  const std::vector<Packet>& outputs(const std::string& tag) const;
  template <class T>
  const T& last(const std::string& tag) const {
    return outputs(tag).back().get<T>();
  }
  /// Forgets what was emitted (its packets let go, as a graph's consumers do once they are done with them).
  void clear_outputs() { out_.clear(); }
  Status close();

 private:
  void init(const std::string& params_yaml);
  NodeSpec spec_;
  NodeFactory factory_;
  std::unique_ptr<Node> node_;
  std::unique_ptr<ProcessContext> ctx_;
  std::map<std::string, std::vector<Packet>> out_;
  std::string error_;
  std::uint64_t next_seq_ = 0;
  bool closed_ = false;
};

}  // namespace gf::testing
