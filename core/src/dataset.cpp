#include "gf/dataset.hpp"
#include "gf/log.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace fs = std::filesystem;

namespace gf {

namespace {
// A relative manifest path that climbs out of the manifest's folder ("../../etc/passwd"). Absolute paths are the
// manifest author's explicit choice and are kept.
bool leaves(const std::filesystem::path& p) {
  if (!p.is_relative()) return false;
  int depth = 0;
  for (const auto& part : p.lexically_normal()) {
    if (part == "..") --depth;
    else if (part != "." && !part.empty()) ++depth;
    if (depth < 0) return true;
  }
  return false;
}
}  // namespace

namespace {

const std::set<std::string> kImageExt = {".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp", ".ppm", ".pgm"};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_image(const fs::path& p) { return kImageExt.count(lower(p.extension().string())) != 0; }
bool is_mask(const fs::path& p) { return lower(p.stem().string()).size() > 5 && lower(p.stem().extension().string()) == ".mask"; }

std::string trim(const std::string& s) {
  auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

std::string group_of(const std::string& filename, const DatasetOptions& opt, const std::regex* re) {
  if (!re) return {};
  std::smatch m;
  if (!std::regex_search(filename, m, *re) || m.size() < 2) return {};
  std::string g = m[1].str();
  if (opt.group_size > 0) {
    try {
      std::size_t used = 0;
      long long n = std::stoll(g, &used);
      if (used == g.size()) return std::to_string((n - opt.group_origin) / opt.group_size);
    } catch (...) {
    }
  }
  return g;
}

void read_folder(const fs::path& root, const DatasetOptions& opt, std::vector<DatasetItem>& items,
                 std::vector<std::string>& class_order) {
  std::unique_ptr<std::regex> re;
  if (!opt.group_regex.empty()) {
    try {
      re = std::make_unique<std::regex>(opt.group_regex);
    } catch (const std::regex_error& e) {
      throw DatasetError("group regex '" + opt.group_regex + "' is not a valid regular expression: " + e.what());
    }
  }
  // A broken link or a link loop (ELOOP) in the folder is skipped with a warning, never fatal.
  auto kind = [](const fs::directory_entry& e, bool dir) {
    std::error_code ec;
    const bool r = dir ? e.is_directory(ec) : e.is_regular_file(ec);
    if (ec) log().warn("dataset: skipping {}: {}", e.path().string(), ec.message());
    return !ec && r;
  };
  std::vector<fs::path> dirs;
  for (auto& e : fs::directory_iterator(root))
    if (kind(e, true)) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (auto& d : dirs) {
    std::string label = d.filename().string();
    if (!label.empty() && label[0] == '.') continue;
    class_order.push_back(label);
    std::vector<fs::path> files;
    for (auto& e : fs::directory_iterator(d))
      if (is_image(e.path()) && !is_mask(e.path()) && kind(e, false)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (auto& f : files) {
      DatasetItem it;
      it.path = f.string();
      it.raw_label = label;
      fs::path mask = f.parent_path() / (f.stem().string() + ".mask.png");
      if (std::error_code mec; fs::exists(mask, mec)) it.mask_path = mask.string();
      it.group = group_of(f.filename().string(), opt, re.get());
      items.push_back(std::move(it));
    }
  }
  if (class_order.empty())
    throw DatasetError(root.string() + ": no class folders (expected " + root.string() + "/<label>/*.png|jpg|...)");
}

void read_csv_manifest(const fs::path& file, std::vector<DatasetItem>& items, std::vector<std::string>& class_order) {
  std::ifstream in(file);
  if (!in) throw DatasetError(file.string() + ": cannot open manifest");
  std::string line;
  std::size_t lineno = 0;
  std::map<std::string, int> col;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++lineno;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    auto f = csv_fields(line);
    if (header.empty()) {
      header = f;
      for (std::size_t i = 0; i < f.size(); ++i) col[lower(f[i])] = static_cast<int>(i);
      for (const char* need : {"path", "label"})
        if (!col.count(need))
          throw DatasetError(file.string() + ":" + std::to_string(lineno) + ": the header has no '" + need +
                             "' column (expected path,label[,mask][,group])");
      if (!col.count("group")) {
        if (col.count("person")) col["group"] = col["person"];
        else if (col.count("session")) col["group"] = col["session"];
      }
      continue;
    }
    if (f.size() != header.size())
      throw DatasetError(file.string() + ":" + std::to_string(lineno) + ": expected " + std::to_string(header.size()) +
                         " fields, got " + std::to_string(f.size()));
    DatasetItem it;
    fs::path p = f[col["path"]];
    if (p.empty()) throw DatasetError(file.string() + ":" + std::to_string(lineno) + ": empty path");
    if (leaves(p)) throw DatasetError(file.string() + ":" + std::to_string(lineno) + ": path '" + p.string() + "' leaves the manifest's folder");
    it.path = (p.is_relative() ? file.parent_path() / p : p).lexically_normal().string();
    it.raw_label = f[col["label"]];
    if (it.raw_label.empty()) throw DatasetError(file.string() + ":" + std::to_string(lineno) + ": empty label");
    if (col.count("mask") && !f[col["mask"]].empty()) {
      fs::path m = f[col["mask"]];
      it.mask_path = (m.is_relative() ? file.parent_path() / m : m).lexically_normal().string();
    }
    if (col.count("group")) it.group = f[col["group"]];
    if (std::find(class_order.begin(), class_order.end(), it.raw_label) == class_order.end())
      class_order.push_back(it.raw_label);
    items.push_back(std::move(it));
  }
  if (header.empty()) throw DatasetError(file.string() + ": empty manifest");
}

void read_yaml_manifest(const fs::path& file, std::vector<DatasetItem>& items, std::vector<std::string>& class_order) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw DatasetError(file.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  YAML::Node list = root.IsMap() ? root["items"] : root;
  if (!list || !list.IsSequence())
    throw DatasetError(file.string() + ": expected a list of {path, label[, mask][, group]} (or 'items:' with one)");
  for (auto e : list) {
    const std::string where = file.string() + ":" + std::to_string(e.Mark().line + 1);
    if (!e.IsMap() || !e["path"] || !e["label"]) throw DatasetError(where + ": an item needs 'path' and 'label'");
    // Every field is a plain value: a list, a map or a null there is an error, not an exception out of yaml-cpp.
    for (const char* k : {"path", "label", "mask", "group", "person", "session"})
      if (e[k] && !e[k].IsScalar())
        throw DatasetError(where + ": '" + k + "' must be a plain value, not " + (e[k].IsMap() ? "a map" : e[k].IsSequence() ? "a list" : "empty"));
    DatasetItem it;
    fs::path p = e["path"].as<std::string>();
    if (leaves(p)) throw DatasetError(where + ": path '" + p.string() + "' leaves the manifest's folder");
    it.path = (p.is_relative() ? file.parent_path() / p : p).lexically_normal().string();
    it.raw_label = e["label"].as<std::string>();
    if (e["mask"]) {
      fs::path m = e["mask"].as<std::string>();
      it.mask_path = (m.is_relative() ? file.parent_path() / m : m).lexically_normal().string();
    }
    for (const char* g : {"group", "person", "session"})
      if (e[g]) {
        it.group = e[g].as<std::string>();
        break;
      }
    if (std::find(class_order.begin(), class_order.end(), it.raw_label) == class_order.end())
      class_order.push_back(it.raw_label);
    items.push_back(std::move(it));
  }
}

}  // namespace

std::uint64_t stable_hash(const std::string& s, std::uint64_t seed) {
  std::uint64_t h = 1469598103934665603ull ^ (seed * 1099511628211ull);
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  // Final avalanche, so that nearby keys ("person 12", "person 13") spread.
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  return h;
}

std::vector<std::string> split_list(const std::string& spec) {
  std::vector<std::string> out;
  std::stringstream ss(spec);
  std::string x;
  while (std::getline(ss, x, ','))
    if (!trim(x).empty()) out.push_back(trim(x));
  return out;
}

std::map<std::string, std::string> parse_aliases(const std::string& spec) {
  std::map<std::string, std::string> out;
  for (auto& e : split_list(spec)) {
    auto eq = e.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == e.size())
      throw DatasetError("label alias '" + e + "' is not of the form label=name");
    out[trim(e.substr(0, eq))] = trim(e.substr(eq + 1));
  }
  return out;
}

DatasetOptions dataset_options(const Params& p) {
  DatasetOptions o;
  o.classes = p.get<std::vector<std::string>>("classes");
  for (auto& a : p.get<std::vector<std::string>>("aliases"))
    for (auto& [k, v] : parse_aliases(a)) o.aliases[k] = v;
  o.split = p.get<std::string>("split");
  o.split_by = p.get<std::string>("split_by");
  o.test_fraction = p.get<double>("test_fraction");
  o.seed = static_cast<std::uint64_t>(p.get<long long>("seed"));
  o.group_regex = p.get<std::string>("group_regex");
  o.group_size = p.get<long long>("group_size");
  o.group_origin = p.get<long long>("group_origin");
  return o;
}

Dataset load_dataset(const std::string& path, const DatasetOptions& opt) {
  if (opt.split != "all" && opt.split != "train" && opt.split != "test")
    throw DatasetError("split '" + opt.split + "' is not one of all, train, test");
  if (opt.split_by != "seed" && opt.split_by != "group")
    throw DatasetError("split_by '" + opt.split_by + "' is not one of seed, group");
  if (!(opt.test_fraction >= 0 && opt.test_fraction <= 1))
    throw DatasetError("test_fraction must be in [0, 1]");
  fs::path root(path);
  std::error_code ec;
  if (!fs::exists(root, ec)) throw DatasetError(path + ": no such dataset folder or manifest");
  Dataset ds;
  ds.root = path;
  std::vector<DatasetItem> items;
  std::vector<std::string> class_order;
  if (fs::is_directory(root)) {
    read_folder(root, opt, items, class_order);
  } else {
    std::string ext = lower(root.extension().string());
    if (ext == ".csv")
      read_csv_manifest(root, items, class_order);
    else if (ext == ".yaml" || ext == ".yml")
      read_yaml_manifest(root, items, class_order);
    else
      throw DatasetError(path + ": not a folder, a .csv manifest or a .yaml manifest");
  }
  // Class subset, in the order asked for.
  std::vector<std::string> classes = opt.classes.empty() ? class_order : opt.classes;
  for (auto& c : classes)
    if (std::find(class_order.begin(), class_order.end(), c) == class_order.end()) {
      std::string have;
      for (auto& k : class_order) have += (have.empty() ? "" : ", ") + k;
      throw DatasetError(path + ": class '" + c + "' is not in the dataset (it has: " + have + ")");
    }
  for (auto& [from, to] : opt.aliases)
    if (std::find(class_order.begin(), class_order.end(), from) == class_order.end())
      throw DatasetError(path + ": label alias '" + from + "=" + to + "' names a class the dataset does not have");
  std::set<std::string> keep(classes.begin(), classes.end());
  auto alias = [&](const std::string& l) {
    auto it = opt.aliases.find(l);
    return it == opt.aliases.end() ? l : it->second;
  };
  std::map<std::string, std::size_t> raw_count;
  std::set<std::string> groups;
  for (auto& it : items) {
    if (!keep.count(it.raw_label)) continue;
    ++raw_count[it.raw_label];
    if (opt.split != "all") {
      std::string key;
      if (opt.split_by == "group") {
        if (it.group.empty())
          throw DatasetError(path + ": split by group needs a person/session for every image, and " + it.path +
                             " has none (give a 'group' column, or group_regex for a folder)");
        key = "group:" + it.group;
      } else {
        key = "path:" + fs::path(it.path).lexically_relative(root.has_filename() && fs::is_directory(root) ? root : root.parent_path()).string();
      }
      const double u = static_cast<double>(stable_hash(key, opt.seed) % 1000000) / 1e6;
      const bool is_test = u < opt.test_fraction;
      if (is_test != (opt.split == "test")) continue;
    }
    it.label = alias(it.raw_label);
    if (!it.group.empty()) groups.insert(it.group);
    ds.items.push_back(it);
  }
  for (auto& c : classes)
    if (!raw_count[c]) throw DatasetError(path + ": class '" + c + "' has no images");
  std::sort(ds.items.begin(), ds.items.end(), [](const DatasetItem& a, const DatasetItem& b) { return a.path < b.path; });
  for (auto& c : classes) {
    std::string l = alias(c);
    if (std::find(ds.labels.begin(), ds.labels.end(), l) == ds.labels.end()) ds.labels.push_back(l);
  }
  for (auto& it : ds.items) ++ds.per_label[it.label];
  ds.groups = groups.size();
  return ds;
}

}  // namespace gf
