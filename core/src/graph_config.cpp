#include "gf/graph_config.hpp"

#include "gf/graph_model.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <fstream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace gf {

namespace {

SourceLoc loc_of(const std::string& file, const YAML::Node& n) {
  auto m = n.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}
SourceLoc loc_of(const std::string& file, const YAML::Mark& m) {
  if (m.line < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

// Limits on what a pipeline file may be: far above any real pipeline, far below what would exhaust the machine.
constexpr std::uintmax_t kMaxPipelineBytes = 4u << 20;  // 4 MiB
constexpr std::size_t kMaxYamlNodes = 200000;             // after aliases are expanded (an alias bomb stops here)
constexpr int kMaxYamlDepth = 64;

// Where the text stops being UTF-8 (1-based line and column, and the byte); line 0 when it is valid.
struct BadByte {
  int line = 0, col = 0;
  unsigned byte = 0;
};
BadByte first_non_utf8(const std::string& text) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    bool ok = c != 0 && len > 0 && i + len <= text.size() && !(len == 2 && c < 0xc2);  // no NUL, no overlong forms
    for (std::size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (!ok) return {line, col, c};
    if (c == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
    i += len;
  }
  return {};
}

const std::vector<std::string> kTopKeys = {"name", "description", "threads", "stall_timeout", "include", "streams", "nodes"};
const std::vector<std::string> kNodeKeys = {"id", "type", "params", "inputs", "outputs", "on_error"};
const std::vector<std::string> kStreamKeys = {"policy", "capacity"};

std::string kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Null: return "nothing";
    default: return "'" + n.Scalar() + "'";
  }
}

bool scalar_string(const YAML::Node& n, std::string& out) {
  if (!n.IsScalar()) return false;
  out = n.Scalar();
  return true;
}

class Parser {
 public:
  Parser(GraphConfig& cfg, Diagnostics& diag) : cfg_(cfg), diag_(diag) {}

  void parse_file(const std::string& path, const SourceLoc& from, bool top) {
    std::error_code ec;
    std::string canon = fs::weakly_canonical(path, ec).string();
    if (std::find(stack_.begin(), stack_.end(), canon) != stack_.end()) {
      diag_.error(from, "include cycle: '" + path + "' is already being included");
      return;
    }
    const SourceLoc where = top ? SourceLoc{path, 0, 0} : from;
    const std::string what = top ? std::string("pipeline file") : "included file '" + path + "'";
    // Only a regular file of a sane size is read: /dev/zero, a FIFO or a 50 MB file would hang or exhaust memory.
    if (fs::exists(path, ec) && !fs::is_regular_file(path, ec)) {
      diag_.error(where, what + " is not a regular file");
      return;
    }
    if (const auto size = fs::file_size(path, ec); !ec && size > kMaxPipelineBytes) {
      diag_.error(where, what + " is " + std::to_string(size) + " bytes; a pipeline file may be at most " +
                             std::to_string(kMaxPipelineBytes >> 20) + " MiB");
      return;
    }
    std::ifstream in(path);
    if (!in) {
      if (top)
        diag_.error({path, 0, 0}, "cannot open pipeline file");
      else
        diag_.error(from, "cannot open included file '" + path + "'");
      return;
    }
    std::stringstream ss;
    ss << in.rdbuf();
    stack_.push_back(canon);
    parse_text(ss.str(), path, top);
    stack_.pop_back();
  }

  // Duplicate keys (yaml-cpp keeps both, and which one a reader sees is an accident), nesting deeper than any
  // pipeline needs, and aliases that expand to more nodes than any pipeline has (an alias bomb). False on any.
  bool check_structure(const YAML::Node& root, const std::string& file) {
    std::size_t count = 0;
    bool ok = true;
    std::function<bool(const YAML::Node&, int)> walk = [&](const YAML::Node& n, int depth) {
      if (++count > kMaxYamlNodes) {
        diag_.error({file, 1, 1}, "the YAML expands to more than " + std::to_string(kMaxYamlNodes) +
                                      " values (aliases repeated?); a pipeline has far fewer");
        return false;
      }
      if (depth > kMaxYamlDepth) {
        diag_.error(loc_of(file, n), "the YAML is nested more than " + std::to_string(kMaxYamlDepth) + " levels deep");
        return false;
      }
      if (n.IsMap()) {
        std::map<std::string, YAML::Mark> seen;
        for (auto it = n.begin(); it != n.end(); ++it) {
          if (it->first.IsScalar()) {
            const auto [pos, fresh] = seen.emplace(it->first.Scalar(), it->first.Mark());
            if (!fresh) {
              diag_.error(loc_of(file, it->first), "duplicate key '" + it->first.Scalar() + "' (first at line " +
                                                       std::to_string(pos->second.line + 1) + ")");
              ok = false;
            }
          }
          if (!walk(it->second, depth + 1)) return false;
        }
      } else if (n.IsSequence()) {
        for (auto it = n.begin(); it != n.end(); ++it)
          if (!walk(*it, depth + 1)) return false;
      }
      return true;
    };
    return walk(root, 0) && ok;
  }

  void parse_text(const std::string& text, const std::string& file, bool top) {
    if (const BadByte b = first_non_utf8(text); b.line > 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", b.byte);
      diag_.error({file, b.line, b.col}, std::string("the file is not UTF-8 text (byte ") + hex + ")");
      return;
    }
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      diag_.error(loc_of(file, e.mark), "YAML syntax error: " + e.msg);
      return;
    } catch (const std::exception& e) {  // yaml-cpp's own limits (e.g. nesting)
      diag_.error({file, 1, 1}, std::string("YAML error: ") + e.what());
      return;
    }
    if (!check_structure(root, file)) return;
    if (!root.IsMap()) {
      diag_.error(root.IsNull() ? SourceLoc{file, 1, 1} : loc_of(file, root),
                  "a pipeline must be a YAML map with a 'nodes:' list");
      return;
    }
    for (auto it = root.begin(); it != root.end(); ++it) {
      std::string key = it->first.Scalar();
      const YAML::Node v = it->second;  // a copy: the iterator yields a temporary proxy
      SourceLoc kl = loc_of(file, it->first);
      if (key == "name") {
        // The name becomes a folder and file name (compare's models, overlays): a plain word, never a path.
        const std::string nm = v.IsScalar() ? v.Scalar() : "";
        const bool plain = !nm.empty() && nm != "." && nm != ".." &&
                           std::all_of(nm.begin(), nm.end(), [](unsigned char c) {
                             return std::isalnum(c) || c == '_' || c == '-' || c == '.';
                           });
        if (!plain)
          diag_.error(loc_of(file, v), "'name' must be a plain word (letters, digits, '_', '-', '.'), not a path; got " +
                                           kind_of(v));
        else if (top)
          cfg_.name = nm;
      } else if (key == "description") {
      } else if (key == "threads") {
        std::string s;
        if (!scalar_string(v, s)) {
          diag_.error(loc_of(file, v), "'threads' must be auto or a whole number >= 0, got " + kind_of(v));
        } else if (s == "auto") {
          if (top) cfg_.threads = -1;
        } else {
          try {
            std::size_t used = 0;
            int t = std::stoi(s, &used);
            if (used != s.size() || t < 0 || t > 256) throw std::invalid_argument(s);
            if (top) cfg_.threads = t;
          } catch (...) {
            diag_.error(loc_of(file, v), "'threads' must be auto or a whole number from 0 to 256, got '" + s + "'");
          }
        }
      } else if (key == "stall_timeout") {
        double t = 0;
        try {
          t = v.as<double>();
        } catch (...) {
          t = -1;
        }
        if (!(t > 0))
          diag_.error(loc_of(file, v), "'stall_timeout' must be a number of seconds > 0, got " + kind_of(v));
        else if (top)
          cfg_.stall_timeout_s = t;
      } else if (key == "include") {
        parse_includes(v, file);
      } else if (key == "streams") {
        parse_streams(v, file);
      } else if (key == "nodes") {
        parse_nodes(v, file);
      } else {
        diag_.error(kl, "unknown top-level key '" + key + "'" + did_you_mean(key, kTopKeys));
      }
    }
  }

 private:
  void parse_includes(const YAML::Node& v, const std::string& file) {
    std::vector<YAML::Node> items;
    if (v.IsScalar() || v.IsMap())
      items.push_back(v);
    else if (v.IsSequence())
      for (auto x : v) items.push_back(x);
    else {
      diag_.error(loc_of(file, v), "'include' must be a file name, a {file, as, params, replace} map, or a list of them");
      return;
    }
    for (auto& x : items) {
      if (x.IsMap()) {
        parse_include_map(x, file);
        continue;
      }
      if (!x.IsScalar()) {
        diag_.error(loc_of(file, x), "'include' entries must be file names or {file, as, params, replace} maps, got " + kind_of(x));
        continue;
      }
      parse_file(resolve(x.Scalar(), file), loc_of(file, x), false);
    }
  }

  static std::string resolve(const std::string& name, const std::string& file) {
    fs::path p = name;
    if (p.is_relative()) p = fs::path(file).parent_path() / p;
    return p.lexically_normal().string();
  }

  // include: {file: F, as: NS, params: {ID: {PARAM: V}}, replace: {ID: {type: T, params: {...}}}}
  void parse_include_map(const YAML::Node& x, const std::string& file) {
    static const std::vector<std::string> keys = {"file", "as", "params", "replace"};
    std::string name, ns;
    YAML::Node params, replace;
    bool has_params = false, has_replace = false;
    SourceLoc at = loc_of(file, x);
    for (auto it = x.begin(); it != x.end(); ++it) {
      const std::string k = it->first.Scalar();
      const YAML::Node val = it->second;
      if (k == "file") {
        if (!val.IsScalar() || val.Scalar().empty())
          diag_.error(loc_of(file, val), "include: 'file' must be a file name, got " + kind_of(val));
        else
          name = val.Scalar(), at = loc_of(file, val);
      } else if (k == "as") {
        if (!val.IsScalar() || val.Scalar().empty() || val.Scalar().find_first_of("/. ") != std::string::npos)
          diag_.error(loc_of(file, val), "include: 'as' must be a namespace name without '/', '.' or spaces, got " + kind_of(val));
        else
          ns = val.Scalar();
      } else if (k == "params") {
        params = val;
        has_params = true;
      } else if (k == "replace") {
        replace = val;
        has_replace = true;
      } else {
        diag_.error(loc_of(file, it->first), "include: unknown key '" + k + "'" + did_you_mean(k, keys));
      }
    }
    if (name.empty()) {
      if (!x["file"]) diag_.error(loc_of(file, x), "include: a {file, as, params, replace} entry needs 'file'");
      return;
    }
    GraphConfig sub;
    sub.file = cfg_.file;
    Parser child(sub, diag_);
    child.stack_ = stack_;
    child.parse_file(resolve(name, file), at, false);
    const std::string who = "include '" + name + "'";
    std::vector<std::string> ids;
    for (auto& n : sub.nodes) ids.push_back(n.id);
    auto node_of = [&](const YAML::Node& key) -> NodeConfig* {
      for (auto& n : sub.nodes)
        if (n.id == key.Scalar()) return &n;
      diag_.error(loc_of(file, key), who + ": no node '" + key.Scalar() + "' in it" + did_you_mean(key.Scalar(), ids));
      return nullptr;
    };
    auto read_params = [&](NodeConfig& n, const YAML::Node& m, const std::string& what) {
      if (m.IsNull()) return;
      if (!m.IsMap()) {
        diag_.error(loc_of(file, m), who + ": " + what + " of node '" + n.id + "' must be a map of params, got " + kind_of(m));
        return;
      }
      for (auto pt = m.begin(); pt != m.end(); ++pt)
        n.params[pt->first.Scalar()] = ParamValue{pt->second, loc_of(file, pt->first), loc_of(file, pt->second)};
    };
    if (has_params) {
      if (!params.IsMap())
        diag_.error(loc_of(file, params), who + ": 'params' must map node ids to {param: value}, got " + kind_of(params));
      else
        for (auto it = params.begin(); it != params.end(); ++it)
          if (NodeConfig* n = node_of(it->first)) read_params(*n, it->second, "params");
    }
    if (has_replace) {
      static const std::vector<std::string> rkeys = {"type", "params", "on_error"};
      if (!replace.IsMap())
        diag_.error(loc_of(file, replace), who + ": 'replace' must map node ids to {type, params}, got " + kind_of(replace));
      else
        for (auto it = replace.begin(); it != replace.end(); ++it) {
          NodeConfig* n = node_of(it->first);
          if (!n) continue;
          const YAML::Node body = it->second;
          if (!body.IsMap() || !body["type"] || !body["type"].IsScalar() || body["type"].Scalar().empty()) {
            diag_.error(loc_of(file, body), who + ": replacing node '" + n->id + "' needs {type: T, params: {...}}, got " + kind_of(body));
            continue;
          }
          n->type = body["type"].Scalar();
          n->type_loc = loc_of(file, body["type"]);
          n->params.clear();  // the new type's params are its own
          for (auto jt = body.begin(); jt != body.end(); ++jt) {
            const std::string k = jt->first.Scalar();
            if (k == "type") continue;
            if (k == "params") {
              read_params(*n, jt->second, "replace params");
            } else if (k == "on_error" && jt->second.IsScalar() &&
                       (jt->second.Scalar() == "stop" || jt->second.Scalar() == "skip")) {
              n->on_error = jt->second.Scalar() == "skip" ? ErrorPolicy::Skip : ErrorPolicy::Stop;
            } else {
              diag_.error(loc_of(file, jt->first), who + ": replacing node '" + n->id + "': unknown or bad key '" + k + "'" +
                                                        did_you_mean(k, rkeys));
            }
          }
        }
    }
    if (!ns.empty()) {
      std::set<std::string> produced, shared;
      for (auto& n : sub.nodes)
        for (auto& b : n.outputs) produced.insert(b.stream);
      for (auto& n : sub.nodes)
        for (auto& b : n.inputs)
          if (!produced.count(b.stream)) shared.insert(b.stream);
      apply_namespace(sub, ns, shared);
    }
    for (auto& n : sub.nodes) cfg_.nodes.push_back(std::move(n));
    for (auto& st : sub.streams) {
      if (auto* prev = cfg_.find_stream(st.name)) {
        diag_.error(st.loc, "stream '" + st.name + "' is configured twice (first at " + prev->loc.str() + ")");
        continue;
      }
      cfg_.streams.push_back(std::move(st));
    }
  }

  void parse_streams(const YAML::Node& v, const std::string& file) {
    if (!v.IsMap()) {
      diag_.error(loc_of(file, v), "'streams' must be a map from stream name to {policy, capacity}");
      return;
    }
    for (auto it = v.begin(); it != v.end(); ++it) {
      StreamConfig s;
      s.name = it->first.Scalar();
      s.loc = loc_of(file, it->first);
      if (auto* prev = cfg_.find_stream(s.name)) {
        diag_.error(s.loc, "stream '" + s.name + "' is configured twice (first at " + prev->loc.str() + ")");
        continue;
      }
      const YAML::Node body = it->second;
      if (!body.IsMap()) {
        diag_.error(loc_of(file, body), "stream '" + s.name + "': expected a map with 'policy' and/or 'capacity', got " + kind_of(body));
        continue;
      }
      for (auto jt = body.begin(); jt != body.end(); ++jt) {
        std::string k = jt->first.Scalar();
        const YAML::Node x = jt->second;
        if (k == "policy") {
          auto p = x.IsScalar() ? parse_queue_policy(x.Scalar()) : std::nullopt;
          if (!p)
            diag_.error(loc_of(file, x), "stream '" + s.name + "': policy " + kind_of(x) +
                                             " is not one of block, drop_oldest, latest" +
                                             (x.IsScalar() ? did_you_mean(x.Scalar(), {"block", "drop_oldest", "latest"}) : ""));
          else
            s.policy = *p;
        } else if (k == "capacity") {
          long long c = 0;
          bool ok = x.IsScalar();
          if (ok) {
            try {
              std::size_t used = 0;
              c = std::stoll(x.Scalar(), &used);
              ok = used == x.Scalar().size();
            } catch (...) {
              ok = false;
            }
          }
          if (!ok || c < 1 || c > 100000)
            diag_.error(loc_of(file, x), "stream '" + s.name + "': capacity " + kind_of(x) + " is not a whole number in [1, 100000]");
          else
            s.capacity = static_cast<int>(c);
        } else {
          diag_.error(loc_of(file, jt->first), "stream '" + s.name + "': unknown key '" + k + "'" + did_you_mean(k, kStreamKeys));
        }
      }
      if (s.policy == QueuePolicy::Latest && s.capacity && *s.capacity != 1)
        diag_.error(s.loc, "stream '" + s.name + "': policy 'latest' keeps one packet; capacity must be 1 or left out");
      cfg_.streams.push_back(std::move(s));
    }
  }

  void parse_bindings(const YAML::Node& v, const std::string& file, const std::string& what, const std::string& who,
                      std::vector<PortBinding>& out) {
    if (!v.IsMap()) {
      diag_.error(loc_of(file, v), who + ": '" + what + "' must be a map from port tag to stream name, got " + kind_of(v));
      return;
    }
    for (auto it = v.begin(); it != v.end(); ++it) {
      PortBinding b;
      b.tag = it->first.Scalar();
      b.loc = loc_of(file, it->first);
      b.stream_loc = loc_of(file, it->second);
      if (!it->second.IsScalar() || it->second.Scalar().empty()) {
        diag_.error(b.stream_loc, who + ": " + what + " '" + b.tag + "' must name one stream, got " + kind_of(it->second));
        continue;
      }
      b.stream = it->second.Scalar();
      out.push_back(std::move(b));
    }
  }

  void parse_nodes(const YAML::Node& v, const std::string& file) {
    if (!v.IsSequence()) {
      diag_.error(loc_of(file, v), "'nodes' must be a list of node entries (each with id and type)");
      return;
    }
    for (auto item : v) {
      if (!item.IsMap()) {
        diag_.error(loc_of(file, item), "a node entry must be a map with 'id' and 'type', got " + kind_of(item));
        continue;
      }
      NodeConfig n;
      n.loc = loc_of(file, item);
      // id first: every later message names the node.
      if (auto id = item["id"]) {
        n.id_loc = loc_of(file, id);
        if (id.IsScalar() && !id.Scalar().empty())
          n.id = id.Scalar();
        else
          diag_.error(n.id_loc, "node 'id' must be a non-empty name, got " + kind_of(id));
      } else {
        diag_.error(n.loc, "node entry has no 'id'");
      }
      std::string who = "node '" + n.id + "'";
      if (auto t = item["type"]) {
        n.type_loc = loc_of(file, t);
        if (t.IsScalar() && !t.Scalar().empty())
          n.type = t.Scalar();
        else
          diag_.error(n.type_loc, who + ": 'type' must be a node type name, got " + kind_of(t));
      } else {
        diag_.error(n.loc, who + ": no 'type'");
      }
      for (auto it = item.begin(); it != item.end(); ++it) {
        std::string k = it->first.Scalar();
        const YAML::Node x = it->second;
        if (k == "id" || k == "type") continue;
        if (k == "params") {
          if (x.IsNull()) continue;
          if (!x.IsMap()) {
            diag_.error(loc_of(file, x), who + ": 'params' must be a map, got " + kind_of(x));
            continue;
          }
          for (auto pt = x.begin(); pt != x.end(); ++pt)
            n.params[pt->first.Scalar()] = ParamValue{pt->second, loc_of(file, pt->first), loc_of(file, pt->second)};
        } else if (k == "inputs") {
          if (!x.IsNull()) parse_bindings(x, file, "input", who, n.inputs);
        } else if (k == "outputs") {
          if (!x.IsNull()) parse_bindings(x, file, "output", who, n.outputs);
        } else if (k == "on_error") {
          if (x.IsScalar() && x.Scalar() == "stop")
            n.on_error = ErrorPolicy::Stop;
          else if (x.IsScalar() && x.Scalar() == "skip")
            n.on_error = ErrorPolicy::Skip;
          else
            diag_.error(loc_of(file, x), who + ": on_error " + kind_of(x) + " is not one of stop, skip");
        } else {
          diag_.error(loc_of(file, it->first), who + ": unknown key '" + k + "'" + did_you_mean(k, kNodeKeys));
        }
      }
      cfg_.nodes.push_back(std::move(n));
    }
  }

  GraphConfig& cfg_;
  Diagnostics& diag_;
  std::vector<std::string> stack_;
};

// --- parameter checks ---

bool parse_int(const YAML::Node& n, long long& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  try {
    std::size_t used = 0;
    out = std::stoll(s, &used, 0);
    return used == s.size();
  } catch (...) {
    return false;
  }
}

bool parse_double(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  try {
    out = n.as<double>();
    return std::isfinite(out);
  } catch (...) {
    return false;
  }
}

bool in_range(const ParamSpec& p, double v) {
  if (p.min && (p.min_exclusive ? !(v > *p.min) : !(v >= *p.min))) return false;
  if (p.max && (p.max_exclusive ? !(v < *p.max) : !(v <= *p.max))) return false;
  return true;
}

// Returns an error message (without the node prefix), or empty.
std::string check_param(const ParamSpec& p, const YAML::Node& v) {
  const std::string want = std::string("expected ") + param_type_name(p.type) + ", got " + kind_of(v);
  switch (p.type) {
    case ParamType::Bool: {
      bool b;
      if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b)) return want;
      return {};
    }
    case ParamType::Int: {
      long long i;
      if (!parse_int(v, i)) return want;
      if (!in_range(p, static_cast<double>(i))) return v.Scalar() + " is outside " + p.range_text();
      return {};
    }
    case ParamType::Double: {
      double d;
      if (!parse_double(v, d)) return want;
      if (!in_range(p, d)) return v.Scalar() + " is outside " + p.range_text();
      return {};
    }
    case ParamType::String:
      if (!v.IsScalar()) return want;
      return {};
    case ParamType::Enum: {
      if (!v.IsScalar()) return want;
      if (std::find(p.choices.begin(), p.choices.end(), v.Scalar()) != p.choices.end()) return {};
      std::string list;
      for (auto& c : p.choices) list += (list.empty() ? "" : ", ") + c;
      return "'" + v.Scalar() + "' is not one of " + list + did_you_mean(v.Scalar(), p.choices);
    }
    case ParamType::DoubleList: {
      if (!v.IsSequence()) return want;
      if (p.length && v.size() != *p.length)
        return "expected " + std::to_string(*p.length) + " numbers, got " + std::to_string(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) {
        double d;
        if (!parse_double(v[i], d)) return "element " + std::to_string(i) + ": expected double, got " + kind_of(v[i]);
        if (!in_range(p, d)) return "element " + std::to_string(i) + ": " + v[i].Scalar() + " is outside " + p.range_text();
      }
      return {};
    }
    case ParamType::StringList: {
      if (!v.IsSequence()) return want;
      if (p.length && v.size() != *p.length)
        return "expected " + std::to_string(*p.length) + " strings, got " + std::to_string(v.size());
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!v[i].IsScalar()) return "element " + std::to_string(i) + ": expected string, got " + kind_of(v[i]);
      return {};
    }
    case ParamType::Map:
      if (!v.IsMap()) return want;
      return {};
  }
  return {};
}

}  // namespace

const NodeConfig* GraphConfig::find_node(const std::string& id) const {
  for (auto& n : nodes)
    if (n.id == id) return &n;
  return nullptr;
}

const StreamConfig* GraphConfig::find_stream(const std::string& name) const {
  for (auto& s : streams)
    if (s.name == name) return &s;
  return nullptr;
}

GraphConfig parse_graph_file(const std::string& path, Diagnostics& diag) {
  GraphConfig cfg;
  cfg.file = path;
  Parser(cfg, diag).parse_file(path, {path, 0, 0}, true);
  return cfg;
}

GraphConfig parse_graph_string(const std::string& yaml, const std::string& name, Diagnostics& diag) {
  GraphConfig cfg;
  cfg.file = name;
  Parser(cfg, diag).parse_text(yaml, name, true);
  return cfg;
}

void apply_overrides(GraphConfig& cfg, const std::vector<std::string>& sets, Diagnostics& diag) {
  std::vector<std::string> ids;
  for (auto& n : cfg.nodes) ids.push_back(n.id);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::string& s = sets[k];
    // All --set items sort together, in command-line order.
    SourceLoc loc{"<command line>", 0, static_cast<int>(k) + 1, "--set " + s};
    auto eq = s.find('=');
    auto dot = s.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq) {
      diag.error(loc, "expected node.param=value");
      continue;
    }
    std::string id = s.substr(0, dot), param = s.substr(dot + 1, eq - dot - 1), value = s.substr(eq + 1);
    NodeConfig* node = nullptr;
    for (auto& n : cfg.nodes)
      if (n.id == id) node = &n;
    if (!node) {
      diag.error(loc, "no node '" + id + "' in the pipeline" + did_you_mean(id, ids));
      continue;
    }
    YAML::Node v;
    try {
      v = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      diag.error(loc, "value is not valid YAML: " + e.msg);
      continue;
    }
    node->params[param] = ParamValue{v, loc, loc};
  }
}

void check_node_params(const NodeConfig& n, const NodeSpec& spec, Diagnostics& diag) {
  const std::string who = "node '" + n.id + "' (" + n.type + ")";
  std::vector<std::string> pnames;
  for (auto& p : spec.params) pnames.push_back(p.name);
  const std::size_t errors_before = diag.size();
  for (auto& [name, pv] : n.params) {
    const ParamSpec* ps = spec.find_param(name);
    if (!ps) {
      std::string hint = hint_or_list(name, pnames);
      if (pnames.empty()) hint = " (it takes no params)";
      diag.error(pv.loc, who + ": unknown param '" + name + "'" + hint);
      continue;
    }
    std::string err = check_param(*ps, pv.value);
    if (!err.empty()) diag.error(pv.value_loc, who + ": param '" + name + "': " + err);
  }
  for (auto& ps : spec.params)
    if (ps.required && !n.params.count(ps.name))
      diag.error(n.loc, who + ": missing required param '" + ps.name + "' (" + param_type_name(ps.type) + ")");
  if (spec.param_rules.empty() || diag.size() != errors_before) return;  // rules read only params that passed
  const Params resolved = resolve_params(n, spec);
  for (auto& r : spec.param_rules) {
    std::string err;
    try {
      err = r.check(resolved);
    } catch (const std::exception& e) {
      err = e.what();
    }
    if (err.empty()) continue;
    auto it = n.params.find(r.at);
    diag.error(it != n.params.end() ? it->second.value_loc : n.loc, who + ": param '" + r.at + "': " + err);
  }
}

namespace {

struct Producer {
  int node;
  std::string tag;
  const NodeSpec* spec;
  const PortSpec* port;
  SourceLoc loc;
};

using Producers = std::map<std::string, Producer>;

// Ids, types, params and ports of every node; each stream's producer (two producers are an error).
void check_nodes(const GraphConfig& cfg, const Registry& registry, Diagnostics& diag, Producers& producers,
                 std::vector<const NodeSpec*>& specs) {
  std::map<std::string, SourceLoc> ids;
  specs.assign(cfg.nodes.size(), nullptr);
  for (std::size_t i = 0; i < cfg.nodes.size(); ++i) {
    const NodeConfig& n = cfg.nodes[i];
    if (!n.id.empty()) {
      auto [it, fresh] = ids.emplace(n.id, n.id_loc);
      if (!fresh) diag.error(n.id_loc, "duplicate node id '" + n.id + "' (first defined at " + it->second.str() + ")");
    }
    const NodeTypeInfo* info = n.type.empty() ? nullptr : registry.find(n.type);
    if (!n.type.empty() && !info)
      diag.error(n.type_loc, "node '" + n.id + "': unknown node type '" + n.type + "'" + did_you_mean(n.type, registry.types()));  // listing every type loads every plugin: only on a miss
    const NodeSpec* spec = info ? &info->spec : nullptr;
    specs[i] = spec;
    const std::string who = "node '" + n.id + "' (" + n.type + ")";

    if (spec) {
      std::vector<std::string> inames, onames;
      for (auto& p : spec->inputs) inames.push_back(p.tag);
      for (auto& p : spec->outputs) onames.push_back(p.tag);
      check_node_params(n, *spec, diag);
      std::set<std::string> bound_inputs;
      for (auto& b : n.inputs) {
        if (spec->input_index(b.tag) < 0) {
          std::string hint = hint_or_list(b.tag, inames);
          if (inames.empty()) hint = " (it is a source and takes no inputs)";
          diag.error(b.loc, who + ": unknown input port '" + b.tag + "'" + hint);
        } else {
          bound_inputs.insert(b.tag);
        }
      }
      for (auto& port : spec->inputs)
        if (!port.optional && !bound_inputs.count(port.tag))
          diag.error(n.loc, who + ": required input '" + port.tag + "' (" + port_type_name(port.type) + ") is not connected");
      // A node with inputs, all optional, none connected, would have nothing to wait for.
      if (!spec->inputs.empty() && bound_inputs.empty() &&
          std::all_of(spec->inputs.begin(), spec->inputs.end(), [](const PortSpec& p) { return p.optional; })) {
        std::string tags;
        for (auto& port : spec->inputs) tags += (tags.empty() ? "'" : ", '") + port.tag + "'";
        diag.error(n.loc, who + ": no input is connected; connect at least one of " + tags);
      }
      for (auto& b : n.outputs)
        if (spec->output_index(b.tag) < 0) {
          std::string hint = hint_or_list(b.tag, onames);
          if (onames.empty()) hint = " (it is a sink and has no outputs)";
          diag.error(b.loc, who + ": unknown output port '" + b.tag + "'" + hint);
        }
    }
    for (auto& b : n.outputs) {
      const PortSpec* port = nullptr;
      if (spec && spec->output_index(b.tag) >= 0) port = &spec->outputs[spec->output_index(b.tag)];
      else if (spec) continue;  // reported above
      auto it = producers.find(b.stream);
      if (it != producers.end()) {
        const auto& first = cfg.nodes[it->second.node];
        diag.error(b.stream_loc, "stream '" + b.stream + "' has two producers: node '" + first.id + "' output '" +
                                     it->second.tag + "' (" + it->second.loc.str() + ") and node '" + n.id +
                                     "' output '" + b.tag + "'");
        continue;
      }
      producers.emplace(b.stream, Producer{static_cast<int>(i), b.tag, spec, port, b.stream_loc});
    }
  }
}

// Every input stream must have a producer of the same type; returns the streams read.
std::set<std::string> check_inputs(const GraphConfig& cfg, const std::vector<const NodeSpec*>& specs,
                                   const Producers& producers, Diagnostics& diag) {
  std::vector<std::string> produced;
  for (auto& [s, _] : producers) produced.push_back(s);
  std::set<std::string> consumed;
  for (std::size_t i = 0; i < cfg.nodes.size(); ++i) {
    const NodeConfig& n = cfg.nodes[i];
    const NodeSpec* spec = specs[i];
    const std::string who = "node '" + n.id + "' (" + n.type + ")";
    for (auto& b : n.inputs) {
      consumed.insert(b.stream);
      int idx = spec ? spec->input_index(b.tag) : -1;
      if (spec && idx < 0) continue;
      auto it = producers.find(b.stream);
      if (it == producers.end()) {
        diag.error(b.stream_loc, who + ": input '" + b.tag + "' reads stream '" + b.stream +
                                     "', which no node produces" + did_you_mean(b.stream, produced));
        continue;
      }
      const Producer& p = it->second;
      if (spec && p.port && p.port->type != spec->inputs[idx].type) {
        const auto& pn = cfg.nodes[p.node];
        diag.error(b.stream_loc, who + ": input '" + b.tag + "' expects " + port_type_name(spec->inputs[idx].type) +
                                     " but stream '" + b.stream + "' carries " + port_type_name(p.port->type) +
                                     " from node '" + pn.id + "' (" + pn.type + ") output '" + p.tag + "'");
      }
    }
  }
  return consumed;
}

// Stream settings must name a stream that exists.
void check_stream_settings(const GraphConfig& cfg, const Producers& producers, const std::set<std::string>& consumed,
                           Diagnostics& diag) {
  std::vector<std::string> produced;
  for (auto& [s, _] : producers) produced.push_back(s);
  std::vector<std::string> used(produced);
  used.insert(used.end(), consumed.begin(), consumed.end());
  for (auto& s : cfg.streams)
    if (!producers.count(s.name) && !consumed.count(s.name))
      diag.error(s.loc, "stream '" + s.name + "' in 'streams:' is not produced or read by any node" +
                            did_you_mean(s.name, used));
}

// Cycles, through the streams (the graph model's edges, with the stream of each).
void check_cycles(const GraphConfig& cfg, Diagnostics& diag) {
  const std::size_t N = cfg.nodes.size();
  const GraphModel model = GraphModel::build(cfg);
  std::vector<std::vector<std::pair<int, std::string>>> succ(N);
  for (auto& [stream, readers] : model.consumers) {
    const int p = model.producer_of(stream);
    if (p < 0) continue;
    for (auto& r : readers) succ[static_cast<std::size_t>(p)].push_back({r.node, stream});
  }
  std::vector<int> color(N, 0), parent(N, -1);
  std::vector<std::string> via(N);
  std::function<void(int)> dfs = [&](int u) {
    color[u] = 1;
    for (auto& [v, stream] : succ[u]) {
      if (color[v] == 0) {
        parent[v] = u;
        via[v] = stream;
        dfs(v);
      } else if (color[v] == 1) {
        std::vector<int> path{u};
        std::vector<std::string> streams{stream};
        for (int w = u; w != v; w = parent[w]) {
          streams.push_back(via[w]);
          path.push_back(parent[w]);
        }
        std::reverse(path.begin(), path.end());
        std::reverse(streams.begin(), streams.end());
        std::string msg = "cycle: node '" + cfg.nodes[v].id + "'";
        for (std::size_t k = 1; k < path.size(); ++k) msg += " -> '" + cfg.nodes[path[k]].id + "'";
        msg += " -> '" + cfg.nodes[v].id + "' (streams";
        for (std::size_t k = 0; k < streams.size(); ++k) msg += (k ? ", '" : " '") + streams[k] + "'";
        msg += "); graphs must be acyclic";
        diag.error(cfg.nodes[v].loc, msg);
      }
    }
    color[u] = 2;
  };
  for (std::size_t i = 0; i < N; ++i)
    if (color[i] == 0) dfs(static_cast<int>(i));
}

}  // namespace

namespace {
// Two nodes writing one file (two ResultsWriters on one path, a video over a results file) would corrupt it
// silently: every param declared as an output file (ParamSpec::output()) must name a different file.
void check_output_files(const GraphConfig& cfg, const std::vector<const NodeSpec*>& specs, Diagnostics& diag) {
  std::map<std::string, std::pair<std::string, std::string>> seen;  // normalised path -> (node, param)
  for (std::size_t i = 0; i < cfg.nodes.size(); ++i) {
    if (!specs[i]) continue;
    const NodeConfig& n = cfg.nodes[i];
    for (const auto& ps : specs[i]->params) {
      if (!ps.writes) continue;
      auto it = n.params.find(ps.name);
      if (it == n.params.end() || !it->second.value.IsScalar()) continue;
      const std::string v = it->second.value.Scalar();
      if (v.empty()) continue;
      const std::string key = fs::path(v).lexically_normal().string();
      const auto [pos, fresh] = seen.emplace(key, std::make_pair(n.id, ps.name));
      if (!fresh)
        diag.error(it->second.value_loc, "node '" + n.id + "': " + ps.name + " '" + v + "' is also written by node '" +
                                             pos->second.first + "' (" + pos->second.second +
                                             "): two nodes writing one file would corrupt it");
    }
  }
}
}  // namespace

void validate_graph(const GraphConfig& cfg, const Registry& registry, Diagnostics& diag) {
  if (cfg.nodes.empty()) {
    diag.error({cfg.file, 1, 1}, "pipeline has no nodes");
    return;
  }
  Producers producers;
  std::vector<const NodeSpec*> specs;
  check_nodes(cfg, registry, diag, producers, specs);
  const std::set<std::string> consumed = check_inputs(cfg, specs, producers, diag);
  check_stream_settings(cfg, producers, consumed, diag);
  check_cycles(cfg, diag);
  check_output_files(cfg, specs, diag);

  bool all_known = std::all_of(specs.begin(), specs.end(), [](auto* s) { return s != nullptr; });
  bool any_source = std::any_of(specs.begin(), specs.end(), [](auto* s) { return s && s->is_source(); });
  if (all_known && !any_source) diag.error({cfg.file, 1, 1}, "pipeline has no source node (a node with no inputs)");
  diag.sort();
}

Params resolve_params(const NodeConfig& n, const NodeSpec& spec) {
  Params p;
  for (auto& ps : spec.params)
    if (!ps.required) p.set(ps.name, YAML::Clone(ps.default_value));
  for (auto& [name, pv] : n.params) p.set(name, pv.value);
  return p;
}

std::vector<int> topological_order(const GraphConfig& cfg) { return GraphModel::build(cfg).order; }

}  // namespace gf
