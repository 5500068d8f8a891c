#pragma once
#include <string>

#include "gf/registry.hpp"

namespace gf::cli {
/// The text `gestureflow inspect TYPE` prints, all from the node spec.
std::string describe_node(const NodeTypeInfo& info);
/// The Markdown reference of every node type (docs/nodes.md is generated from this).
std::string nodes_markdown(const Registry& registry);
}  // namespace gf::cli
