// Compiles: ports and payloads agree (the pair of typed_ports_bad.cpp, built with the same flags).
#include "gf/node.hpp"

struct Good : gf::Node {
  static constexpr gf::In<gf::Mask> kMask{"MASK"};
  static constexpr gf::Out<gf::Gesture> kGesture{"GESTURE"};
  gf::Status process(gf::ProcessContext& ctx) override {
    const gf::Mask& m = ctx.in(kMask);
    gf::Gesture g;
    g.rejected = m.mask.empty();
    ctx.emit(kGesture, g);
    return gf::Status::ok();
  }
};
int main() { return 0; }
