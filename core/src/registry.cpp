#include "gf/registry.hpp"

#include <stdexcept>

namespace gf {

Registry& Registry::global() {
  static Registry r;
  return r;
}

void Registry::add(NodeSpec spec, NodeFactory factory, const std::string& library) {
  auto it = types_.find(spec.type);
  if (it != types_.end())
    throw std::runtime_error("node type '" + spec.type + "' from " + library + " is already registered by " +
                             it->second.library);
  std::string type = spec.type;
  types_.emplace(type, NodeTypeInfo{std::move(spec), std::move(factory), library});
}

void Registry::resolve(const std::string* type) const {
  if (!resolver_ || resolving_) return;
  resolving_ = true;
  const Resolver r = resolver_;  // the resolver may remove itself while it runs
  try {
    r(type);
  } catch (...) {
    resolving_ = false;
    throw;
  }
  resolving_ = false;
}

const NodeTypeInfo* Registry::find(const std::string& type) const {
  auto it = types_.find(type);
  if (it == types_.end() && resolver_ && !resolving_) {
    resolve(&type);
    it = types_.find(type);
  }
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::types() const {
  resolve(nullptr);
  std::vector<std::string> v;
  for (auto& [k, _] : types_) v.push_back(k);
  return v;
}

void Registry::clear() {
  types_.clear();
  resolver_ = nullptr;
  loaded_files_.clear();
}

void Registrar::add(NodeSpec spec, NodeFactory factory) {
  staged_.push_back(NodeTypeInfo{std::move(spec), std::move(factory), library_});
}

}  // namespace gf
