// A plugin whose node dies of a real SIGSEGV (a store through a null pointer) in open() or process(): the
// command must name the node and exit 1, keeping what it wrote before.
#include <cstdlib>
#include <string>

#include "gf/plugin.hpp"

namespace {
void crash() {
  // The pointer comes from the environment, so the compiler cannot prove it null and drop the store.
  volatile int* p = reinterpret_cast<volatile int*>(std::getenv("GF_NO_SUCH_VARIABLE_EVER"));
  *p = 42;
}

class CrashingNode : public gf::Node {
 public:
  static gf::NodeSpec spec() {
    gf::NodeSpec s;
    s.type = "CrashingNode";
    s.summary = "Dies of SIGSEGV in open() or at frame `frame` in process()";
    s.input("FRAME", gf::PortType::Frame, "any frame");
    s.output("FRAME", gf::PortType::Frame, "the frame, until the crash");
    s.param(gf::param_enum("in", "process", {"open", "process"}, "where it crashes"));
    s.param(gf::param_int("frame", 2, "the frame it crashes on (process)"));
    return s;
  }
  gf::Status open(const gf::Params& p) override {
    frame_ = p.get<long long>("frame");
    if (p.get<std::string>("in") == "open") crash();
    return gf::Status::ok();
  }
  gf::Status process(gf::ProcessContext& ctx) override {
    if (static_cast<long long>(ctx.seq()) == frame_) crash();
    ctx.emit("FRAME", ctx.in<gf::Frame>("FRAME"));
    return gf::Status::ok();
  }

 private:
  long long frame_ = 2;
};

void register_nodes(gf::Registrar& r) { r.add<CrashingNode>(); }
}  // namespace

GF_PLUGIN("crashes", "1", register_nodes)
