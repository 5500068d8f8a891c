#pragma once
/// @file registry.hpp
/// The one registry of node types, shared by the host and every plugin (it lives in libgestureflow_core.so).
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "gf/node.hpp"

namespace gf {

using NodeFactory = std::function<std::unique_ptr<Node>()>;

struct NodeTypeInfo {
  NodeSpec spec;
  NodeFactory factory;
  std::string library;  ///< the .so it came from ("<builtin>" for types registered by the host)
};

class GF_API Registry {
 public:
  /// The process-wide registry.
  static Registry& global();

  /// Adds a type; throws std::runtime_error naming both libraries when the type exists.
  void add(NodeSpec spec, NodeFactory factory, const std::string& library);
  /// The type, or nullptr. With a resolver set (lazy plugin loading), a miss first asks it to load the type.
  const NodeTypeInfo* find(const std::string& type) const;
  /// Every type; with a resolver set, it first loads every plugin it has not loaded yet.
  std::vector<std::string> types() const;
  /// Removes every type and forgets which plugin files were loaded, so they can be loaded again.
  void clear();

  /// Plugin files (canonical paths) whose types this registry holds; the loader loads a file once per registry.
  /// The record lives in the registry, so a new registry never inherits an old one's (even at a reused address).
  bool has_loaded(const std::string& canonical_path) const { return loaded_files_.count(canonical_path) > 0; }
  void mark_loaded(const std::string& canonical_path) { loaded_files_.insert(canonical_path); }

  /// Lazy loading (load_plugins_lazily): called with the type on a find() miss, with nullptr when every type is
  /// wanted; it loads plugins into this registry. Never called again while it runs. An empty function removes it.
  using Resolver = std::function<void(const std::string* type)>;
  void set_resolver(Resolver resolver) { resolver_ = std::move(resolver); }
  bool has_resolver() const { return static_cast<bool>(resolver_); }

 private:
  void resolve(const std::string* type) const;
  std::map<std::string, NodeTypeInfo> types_;
  std::set<std::string> loaded_files_;
  Resolver resolver_;
  mutable bool resolving_ = false;
};

/// What a plugin's registration function receives: one `add<NodeClass>()` line per node type.
class GF_API Registrar {
 public:
  explicit Registrar(std::string library) : library_(std::move(library)) {}
  /// NodeClass must have `static NodeSpec spec()` and a default constructor.
  template <class NodeClass>
  void add() {
    add(NodeClass::spec(), [] { return std::unique_ptr<Node>(new NodeClass()); });
  }
  void add(NodeSpec spec, NodeFactory factory);
  const std::string& library() const { return library_; }
  /// Types collected so far; the loader commits them all or none.
  std::vector<NodeTypeInfo>& staged() { return staged_; }

 private:
  std::string library_;
  std::vector<NodeTypeInfo> staged_;
};

}  // namespace gf
