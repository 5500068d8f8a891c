// Registers a fresh type and one that the basic plugin already registers: rejected as a whole.
#include "gf/plugin.hpp"
namespace {
class Dummy : public gf::Node {
 public:
  gf::Status process(gf::ProcessContext&) override { return gf::Status::ok(); }
};
gf::NodeSpec spec_named(const char* t) {
  gf::NodeSpec s;
  s.type = t;
  s.summary = "dummy";
  s.input("IN", gf::PortType::Frame);
  return s;
}
void register_nodes(gf::Registrar& r) {
  r.add(spec_named("TestUniqueFromDup"), [] { return std::make_unique<Dummy>(); });
  r.add(spec_named("Identity"), [] { return std::make_unique<Dummy>(); });
}
}  // namespace
GF_PLUGIN("dup_type", "1", register_nodes)
