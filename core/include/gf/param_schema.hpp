#pragma once
/// @file param_schema.hpp
/// Parameters declared once (as GStreamer's GParamSpec): a plain struct holds the values with their defaults,
/// and one schema names each member with its doc and range. The node's spec, its `open()` and docs/nodes.md all
/// come from that one declaration.
///
///     struct ThresholdParams {
///       int threshold = 128;
///       bool invert = false;
///       static const gf::ParamSchema<ThresholdParams>& schema() {
///         static const auto s = gf::ParamSchema<ThresholdParams>::build([](auto& d) {
///           d.field(&ThresholdParams::threshold, "threshold", "gray level").range(0, 255);
///           d.field(&ThresholdParams::invert, "invert", "dark pixels become 255");
///         });
///         return s;
///       }
///     };
///     // spec():  s.params_from(ThresholdParams::schema());
///     // open():  p_ = ThresholdParams::schema().read(params);
#include <deque>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "gf/node.hpp"

namespace gf {

namespace detail {
template <class T>
struct ParamKind;
template <> struct ParamKind<bool> { static constexpr ParamType type = ParamType::Bool; };
template <> struct ParamKind<int> { static constexpr ParamType type = ParamType::Int; };
template <> struct ParamKind<long long> { static constexpr ParamType type = ParamType::Int; };
template <> struct ParamKind<double> { static constexpr ParamType type = ParamType::Double; };
template <> struct ParamKind<std::string> { static constexpr ParamType type = ParamType::String; };
template <> struct ParamKind<std::vector<double>> { static constexpr ParamType type = ParamType::DoubleList; };
template <> struct ParamKind<std::vector<std::string>> { static constexpr ParamType type = ParamType::StringList; };
template <> struct ParamKind<YAML::Node> { static constexpr ParamType type = ParamType::Map; };

/// The YAML form of a default value (doubles in their shortest exact text, as param_double writes them).
GF_API YAML::Node default_node(double v);
template <class T>
YAML::Node to_default(const T& v) {
  if constexpr (std::is_same_v<T, double>) return default_node(v);
  else if constexpr (std::is_same_v<T, std::vector<double>>) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (double x : v) n.push_back(default_node(x));
    return n;
  } else if constexpr (std::is_same_v<T, YAML::Node>) {
    return v.IsDefined() && !v.IsNull() ? YAML::Clone(v) : YAML::Node(YAML::NodeType::Map);
  } else if constexpr (std::is_same_v<T, int>) {
    return YAML::Node(static_cast<long long>(v));
  } else {
    return YAML::Node(v);
  }
}
}  // namespace detail

/// The parameters of a node type, bound to the members of struct C.
template <class C>
class ParamSchema {
 public:
  /// Runs `declare(schema)` once; `declare` calls field()/choice() for every member.
  template <class F>
  static ParamSchema build(F&& declare) {
    ParamSchema s;
    declare(s);
    return s;
  }

  /// A member with its default from `C{}`. Returns the ParamSpec to refine (range, required, size).
  template <class T>
  ParamSpec& field(T C::*member, std::string name, std::string doc) {
    static_assert(std::is_default_constructible_v<C>, "the params struct needs its defaults in-class");
    const C defaults{};
    ParamSpec p;
    p.name = std::move(name);
    p.type = detail::ParamKind<T>::type;
    p.default_value = detail::to_default(defaults.*member);
    p.doc = std::move(doc);
    specs_.push_back(std::move(p));
    const std::string key = specs_.back().name;
    readers_.push_back([member, key](C& c, const Params& ps) {
      if (!ps.has(key)) return;  // a required param left unset: only in a graph that failed validation
      const YAML::Node& v = ps.raw(key);
      if constexpr (std::is_same_v<T, YAML::Node>) c.*member = YAML::Clone(v);
      else c.*member = v.as<T>();
    });
    return specs_.back();
  }

  /// A string member that takes one of `choices`.
  ParamSpec& choice(std::string C::*member, std::string name, std::vector<std::string> choices, std::string doc) {
    ParamSpec& p = field(member, std::move(name), std::move(doc));
    p.type = ParamType::Enum;
    p.choices = std::move(choices);
    return p;
  }

  /// The schema as the spec lists it.
  std::vector<ParamSpec> specs() const { return {specs_.begin(), specs_.end()}; }

  /// Validated params (defaults filled in by the graph) into a C.
  C read(const Params& ps) const {
    C c{};
    for (auto& r : readers_) r(c, ps);
    return c;
  }

 private:
  std::deque<ParamSpec> specs_;  // a deque: the reference field() returns stays valid
  std::vector<std::function<void(C&, const Params&)>> readers_;
};

}  // namespace gf
