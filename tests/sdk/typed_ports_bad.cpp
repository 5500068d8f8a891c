// Must not compile: a Mask read from a Gesture port and a Mask emitted on a Gesture port.
#include "gf/node.hpp"

struct Bad : gf::Node {
  static constexpr gf::In<gf::Gesture> kGestureIn{"GESTURE"};
  static constexpr gf::Out<gf::Gesture> kGesture{"GESTURE"};
  gf::Status process(gf::ProcessContext& ctx) override {
    const gf::Mask& m = ctx.in(kGestureIn);  // error: the port carries Gesture
    ctx.emit(kGesture, m);                   // error: a Mask is no Gesture
    return gf::Status::ok();
  }
};
int main() { return 0; }
