// A plugin that (wrongly) registers another struct under the test plugins' packet type name "Neighbours": the
// loader must refuse it with a sentence naming both C++ types, not let the two payloads alias.
#include "gf/plugin.hpp"

namespace gf_test_alias {
struct Neighbours {  // same name, another layout
  int count = 0;
};
}  // namespace gf_test_alias

GF_PACKET_TYPE(gf_test_alias::Neighbours, "Neighbours")

namespace {
using namespace gf;
class AliasSink : public Node {
 public:
  static constexpr In<gf_test_alias::Neighbours> kIn{"NEIGHBOURS", "not the same Neighbours"};
  static NodeSpec spec() {
    NodeSpec s;
    s.type = "AliasSink";
    s.summary = "a sink of a packet type whose name another plugin already uses for another struct";
    s.input(kIn);
    return s;
  }
  Status process(ProcessContext&) override { return Status::ok(); }
};
void register_nodes(Registrar& r) { r.add<AliasSink>(); }
}  // namespace

GF_PLUGIN("test_alias", "1.0.0", register_nodes)
