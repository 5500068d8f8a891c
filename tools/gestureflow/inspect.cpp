#include "inspect.hpp"

#include <filesystem>
#include <iomanip>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "gf/text.hpp"

namespace gf::cli {

static std::string yaml_text(const YAML::Node& n) {
  if (!n || n.IsNull()) return "";
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

static std::string type_text(const ParamSpec& p) {
  if (p.type == ParamType::Enum) {
    std::string s;
    for (auto& c : p.choices) s += (s.empty() ? "" : "|") + c;
    return s;
  }
  std::string s = param_type_name(p.type);
  if (p.length) s += " (" + std::to_string(*p.length) + ")";
  return s;
}

static std::string default_text(const ParamSpec& p) { return p.required ? "(required)" : yaml_text(p.default_value); }

static std::string indent(const std::string& text, const std::string& pad) {
  std::string out, line;
  std::istringstream in(text);
  while (std::getline(in, line)) out += pad + line + "\n";
  return out;
}

std::string describe_node(const NodeTypeInfo& info) {
  const NodeSpec& s = info.spec;
  std::ostringstream o;
  o << s.type << " - " << s.summary << "\n";
  o << "plugin: " << info.library << "\n";
  if (s.blocking_io) o << "runs on the I/O thread\n";
  if (!s.doc.empty()) o << "\n" << s.doc << "\n";
  auto ports = [&](const char* title, const std::vector<PortSpec>& v) {
    o << "\n" << title << ":";
    if (v.empty()) {
      o << " none\n";
      return;
    }
    o << "\n";
    auto type_of = [](const PortSpec& p) {
      std::string t = port_type_name(p.type);
      if (p.optional) t += " (optional)";
      if (p.default_policy) t += std::string(" [") + queue_policy_name(*p.default_policy) + "]";
      return t;
    };
    std::size_t w = 3, wt = 4;
    for (auto& p : v) {
      w = std::max(w, p.tag.size());
      wt = std::max(wt, type_of(p).size());
    }
    for (auto& p : v)
      o << "  " << std::left << std::setw(static_cast<int>(w) + 2) << p.tag << std::setw(static_cast<int>(wt) + 2)
        << type_of(p) << p.doc << "\n";
  };
  ports("inputs", s.inputs);
  ports("outputs", s.outputs);
  o << "\nparams:";
  if (s.params.empty()) {
    o << " none\n";
  } else {
    o << "\n";
    std::size_t wn = 4, wt = 4, wd = 7, wr = 5;
    for (auto& p : s.params) {
      wn = std::max(wn, p.name.size());
      wt = std::max(wt, type_text(p).size());
      wd = std::max(wd, default_text(p).size());
      wr = std::max(wr, p.range_text().size());
    }
    auto row = [&](const std::string& a, const std::string& b, const std::string& c, const std::string& d,
                   const std::string& e) {
      o << "  " << std::left << std::setw(static_cast<int>(wn) + 2) << a << std::setw(static_cast<int>(wt) + 2) << b
        << std::setw(static_cast<int>(wd) + 2) << c << std::setw(static_cast<int>(wr) + 2) << d << e << "\n";
    };
    row("name", "type", "default", "range", "doc");
    for (auto& p : s.params) row(p.name, type_text(p), default_text(p), p.range_text(), p.doc);
    if (!s.param_rules.empty()) {
      o << "\nchecks across params:\n";
      for (auto& r : s.param_rules) o << "  " << r.doc << "\n";
    }
  }
  if (s.source_uri) {
    const auto& u = *s.source_uri;
    o << "\nopens:";
    for (auto& sc : u.schemes) o << " " << sc << ":ARG";
    if (!u.extensions.empty()) o << " *" << join(u.extensions, " *");
    if (u.directories) o << " FOLDER/";
    o << "  (--source, --dataset; the argument sets '" << u.arg_param << "')" << (u.dataset ? ", a labeled dataset" : "") << "\n";
  }
  if (s.trainer) {
    const auto& t = *s.trainer;
    o << "\ntrainer: " << (t.input.empty() ? "reads files (--data): " + t.data_doc : "learns from the " + t.input + " packets of labeled frames")
      << "; writes param '" << t.artifact_param << "'\n";
    if (!t.doc.empty()) o << "  " << t.doc << "\n";
    if (!t.command_aliases.empty()) o << "  also: gestureflow " << join(t.command_aliases, ", gestureflow ") << " FILE\n";
    o << "trainer options (--opt NAME=VALUE):";
    if (t.options.empty()) {
      o << " none\n";
    } else {
      o << "\n";
      std::size_t wn = 4, wt = 4, wd = 7;
      for (auto& p : t.options) {
        wn = std::max(wn, p.name.size());
        wt = std::max(wt, type_text(p).size());
        wd = std::max(wd, default_text(p).size());
      }
      for (auto& p : t.options) {
        std::string flag;
        for (auto& [f, n] : t.flag_aliases)
          if (n == p.name) flag = " (--" + f + ")";
        o << "  " << std::left << std::setw(static_cast<int>(wn) + 2) << p.name << std::setw(static_cast<int>(wt) + 2)
          << type_text(p) << std::setw(static_cast<int>(wd) + 2) << default_text(p) << p.doc << flag << "\n";
      }
    }
  }
  if (!s.example.empty()) o << "\nexample:\n" << indent(s.example, "  ");
  return o.str();
}

std::string nodes_markdown(const Registry& registry) {
  std::ostringstream o;
  o << "# Node reference\n\n"
    << "Generated from the node specs by `gestureflow inspect --all --markdown`; do not edit by hand "
       "(a test checks that this file matches the code).\n";
  for (const auto& type : registry.types()) {
    const NodeTypeInfo& info = *registry.find(type);
    const NodeSpec& s = info.spec;
    o << "\n## " << s.type << "\n\n" << s.summary << ".";
    o << " Plugin `" << std::filesystem::path(info.library).filename().string() << "`.";
    if (s.blocking_io) o << " Runs on the I/O thread.";
    o << "\n\n";
    if (!s.doc.empty()) o << s.doc << "\n\n";
    auto ports = [&](const char* title, const std::vector<PortSpec>& v) {
      if (v.empty()) return;
      o << "| " << title << " | type | doc |\n|---|---|---|\n";
      for (auto& p : v) {
        std::string t = port_type_name(p.type);
        if (p.optional) t += " (optional)";
        if (p.default_policy) t += std::string(", default `") + queue_policy_name(*p.default_policy) + "`";
        o << "| `" << p.tag << "` | " << t << " | " << p.doc << " |\n";
      }
      o << "\n";
    };
    ports("input", s.inputs);
    ports("output", s.outputs);
    if (!s.params.empty()) {
      o << "| param | type | default | range | doc |\n|---|---|---|---|---|\n";
      for (auto& p : s.params) {
        std::string tt = type_text(p);
        for (auto& ch : tt)
          if (ch == '|') ch = '/';
        o << "| `" << p.name << "` | " << tt << " | `" << default_text(p) << "` | " << p.range_text() << " | "
          << p.doc << " |\n";
      }
      o << "\n";
      if (!s.param_rules.empty()) {
        o << "Checks across params (validation errors):\n";
        for (auto& r : s.param_rules) o << "- `" << r.doc << "`\n";
        o << "\n";
      }
    }
    if (s.source_uri) {
      const auto& u = *s.source_uri;
      std::vector<std::string> what;
      for (auto& sc : u.schemes) what.push_back("`" + sc + ":`");
      for (auto& e : u.extensions) what.push_back("`*" + e + "`");
      if (u.directories) what.push_back("folders");
      o << "Opens " << join(what) << " (`--source`, `--dataset`; the argument sets `" << u.arg_param << "`)"
        << (u.dataset ? "; a labeled dataset" : "") << ".\n\n";
    }
    if (s.trainer) {
      const auto& t = *s.trainer;
      o << "**Trainer**: " << (t.input.empty() ? "reads files (`--data`): " + t.data_doc : "learns from the `" + t.input + "` packets of labeled frames")
        << "; writes param `" << t.artifact_param << "`. " << t.doc;
      if (!t.command_aliases.empty()) o << " Also `gestureflow " << join(t.command_aliases, "`, `gestureflow ") << " FILE`.";
      o << "\n\n";
      if (!t.options.empty()) {
        o << "| trainer option | type | default | range | doc |\n|---|---|---|---|---|\n";
        for (auto& p : t.options) {
          std::string tt = type_text(p);
          for (auto& ch : tt)
            if (ch == '|') ch = '/';
          o << "| `" << p.name << "` | " << tt << " | `" << default_text(p) << "` | " << p.range_text() << " | " << p.doc << " |\n";
        }
        o << "\n";
      }
    }
    if (!s.example.empty()) o << "```yaml\n" << s.example << "\n```\n";
  }
  return o.str();
}

}  // namespace gf::cli
