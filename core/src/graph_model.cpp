#include "gf/graph_model.hpp"

#include <algorithm>

namespace gf {

GraphModel GraphModel::build(const GraphConfig& cfg) {
  GraphModel m;
  const std::size_t N = cfg.nodes.size();
  m.succ.assign(N, {});
  m.pred.assign(N, {});
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t k = 0; k < cfg.nodes[i].outputs.size(); ++k)
      m.producer.emplace(cfg.nodes[i].outputs[k].stream, End{static_cast<int>(i), static_cast<int>(k)});
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t k = 0; k < cfg.nodes[i].inputs.size(); ++k) {
      const std::string& s = cfg.nodes[i].inputs[k].stream;
      m.consumers[s].push_back(End{static_cast<int>(i), static_cast<int>(k)});
      auto it = m.producer.find(s);
      if (it == m.producer.end()) continue;
      auto& su = m.succ[static_cast<std::size_t>(it->second.node)];
      if (std::find(su.begin(), su.end(), static_cast<int>(i)) == su.end()) {
        su.push_back(static_cast<int>(i));
        m.pred[i].push_back(it->second.node);
      }
    }
  // Kahn's algorithm, always taking the first ready node in file order (stable).
  std::vector<int> indeg(N, 0);
  for (std::size_t i = 0; i < N; ++i) indeg[i] = static_cast<int>(m.pred[i].size());
  std::vector<bool> done(N, false);
  while (m.order.size() < N) {
    int pick = -1;
    for (std::size_t i = 0; i < N; ++i)
      if (!done[i] && indeg[i] == 0) {
        pick = static_cast<int>(i);
        break;
      }
    if (pick < 0) break;  // a cycle: validation reports it
    done[static_cast<std::size_t>(pick)] = true;
    m.order.push_back(pick);
    for (int v : m.succ[static_cast<std::size_t>(pick)]) --indeg[static_cast<std::size_t>(v)];
  }
  return m;
}

int GraphModel::producer_of(const std::string& stream) const {
  auto it = producer.find(stream);
  return it == producer.end() ? -1 : it->second.node;
}

static std::set<int> reach(const std::vector<std::vector<int>>& adj, int start) {
  std::set<int> seen;
  std::vector<int> todo{start};
  while (!todo.empty()) {
    const int i = todo.back();
    todo.pop_back();
    if (i < 0 || !seen.insert(i).second) continue;
    for (int j : adj[static_cast<std::size_t>(i)]) todo.push_back(j);
  }
  return seen;
}

std::set<int> GraphModel::upstream(int node) const { return reach(pred, node); }
std::set<int> GraphModel::downstream(int node) const { return reach(succ, node); }

std::vector<int> GraphModel::sources(const GraphConfig& cfg, const std::set<int>& among) const {
  std::vector<int> r;
  for (int i : among)
    if (cfg.nodes[static_cast<std::size_t>(i)].inputs.empty()) r.push_back(i);
  return r;
}

GraphConfig subgraph(const GraphConfig& cfg, const std::set<int>& keep) {
  GraphConfig sub;
  sub.name = cfg.name;
  sub.file = cfg.file;
  sub.threads = cfg.threads;
  sub.stall_timeout_s = cfg.stall_timeout_s;
  std::set<std::string> used;
  for (int i : keep) {
    const auto& n = cfg.nodes[static_cast<std::size_t>(i)];
    sub.nodes.push_back(n);
    for (auto& b : n.inputs) used.insert(b.stream);
    for (auto& b : n.outputs) used.insert(b.stream);
  }
  for (auto& s : cfg.streams)
    if (used.count(s.name)) sub.streams.push_back(s);
  return sub;
}

void apply_namespace(GraphConfig& cfg, const std::string& ns, const std::set<std::string>& shared) {
  const std::string pre = ns + "/";
  auto rename = [&](std::string& s) {
    if (!shared.count(s)) s = pre + s;
  };
  for (auto& n : cfg.nodes) {
    n.id = pre + n.id;
    for (auto& b : n.inputs) rename(b.stream);
    for (auto& b : n.outputs) rename(b.stream);
  }
  for (auto& s : cfg.streams) rename(s.name);
}

std::pair<std::string, std::string> split_namespace(const std::string& id) {
  const auto slash = id.rfind('/');
  if (slash == std::string::npos) return {"", id};
  return {id.substr(0, slash), id.substr(slash + 1)};
}

const PortBinding* find_binding(const std::vector<PortBinding>& v, const std::string& tag) {
  for (auto& b : v)
    if (b.tag == tag) return &b;
  return nullptr;
}

void set_param(NodeConfig& n, const std::string& name, YAML::Node value) {
  ParamValue pv;
  pv.value = std::move(value);
  n.params[name] = pv;
}

}  // namespace gf
