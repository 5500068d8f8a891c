#pragma once
/// @file port.hpp
/// Typed port handles (as MediaPipe's api2): one constant per port, used by `spec()` and `process()` alike, so
/// a wrong tag or a wrong packet type is a compile error, not a run-time lookup failure.
///
///     static constexpr gf::In<gf::Mask> kMask{"MASK", "binary skin mask"};
///     static constexpr gf::Out<gf::HandRegions> kRegions{"REGIONS", "the kept region"};
///     static NodeSpec spec() { NodeSpec s; s.input(kMask).output(kRegions); ... }
///     Status process(ProcessContext& ctx) { const Mask& m = ctx.in(kMask); ctx.emit(kRegions, HandRegions{...}); }
#include <string_view>

#include "gf/types.hpp"

namespace gf {

/// An input port of packet type T. `optional`: may be left unconnected (then `ctx.has(port)` is false).
template <class T>
struct In {
  std::string_view tag;
  std::string_view doc = {};
  bool optional = false;
  using type = T;
};

/// An output port of packet type T.
template <class T>
struct Out {
  std::string_view tag;
  std::string_view doc = {};
  using type = T;
};

/// An optional input: `static constexpr auto kMask = gf::optional_in<gf::Mask>("MASK", "doc");`
template <class T>
constexpr In<T> optional_in(std::string_view tag, std::string_view doc = {}) {
  return In<T>{tag, doc, true};
}

}  // namespace gf
