#include "identity_node.hpp"

#include <chrono>
#include <stdexcept>
#include <thread>

namespace gf {

const ParamSchema<IdentityParams>& IdentityParams::schema() {
  static const auto s = ParamSchema<IdentityParams>::build([](auto& d) {
    using P = IdentityParams;
    d.field(&P::sleep_ms, "sleep_ms", "sleep this long per frame").range(0, 600000);
    d.field(&P::fail_every, "fail_every", "fail on frames with seq % fail_every == fail_offset (0 = never)").range(0, 1e9);
    d.field(&P::fail_offset, "fail_offset", "see fail_every").range(0, 1e9);
    d.field(&P::throws, "throw", "fail by throwing an exception instead of returning an error");
    d.field(&P::drop_every, "drop_every", "emit nothing for frames with seq % drop_every == drop_offset (0 = never)").range(0, 1e9);
    d.field(&P::drop_offset, "drop_offset", "see drop_every").range(0, 1e9);
  });
  return s;
}

NodeSpec IdentityNode::spec() {
  NodeSpec s;
  s.type = "Identity";
  s.summary = "Passes frames through; can sleep, fail or drop frames (debugging and tests)";
  s.doc = "Emits its input packet unchanged (no pixel copy). sleep_ms simulates a slow stage; fail_every/"
          "fail_offset make it fail on frames with seq % fail_every == fail_offset; drop_every/drop_offset make "
          "it emit nothing for such frames.";
  s.input(kIn).output(kOut);
  s.params_from(IdentityParams::schema());
  s.example = "- id: pass\n  type: Identity\n  inputs: {IN: frames}\n  outputs: {OUT: frames2}";
  return s;
}

Status IdentityNode::open(const Params& p) {
  const IdentityParams cfg = IdentityParams::schema().read(p);
  sleep_ms_ = cfg.sleep_ms;
  fail_every_ = cfg.fail_every;
  fail_offset_ = cfg.fail_offset;
  throw_ = cfg.throws;
  drop_every_ = cfg.drop_every;
  drop_offset_ = cfg.drop_offset;
  return Status::ok();
}

Status IdentityNode::process(ProcessContext& ctx) {
  if (sleep_ms_ > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(sleep_ms_));
  const auto seq = static_cast<long long>(ctx.seq());
  if (fail_every_ > 0 && seq % fail_every_ == fail_offset_) {
    if (throw_) throw std::runtime_error("planted exception");
    return Status::error("planted failure");
  }
  if (drop_every_ > 0 && seq % drop_every_ == drop_offset_) return Status::ok();
  ctx.emit_packet(0, ctx.input(0));  // the same packet, by index: no copy, no tag lookup (the per-hop benchmark)
  return Status::ok();
}

}  // namespace gf
