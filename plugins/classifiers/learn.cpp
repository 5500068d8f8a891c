#include "learn.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

#include "gf/files.hpp"

namespace gf::learn {

std::vector<std::size_t> TrainSet::per_class() const {
  std::vector<std::size_t> n(classes.size(), 0);
  for (int c : y)
    if (c >= 0 && static_cast<std::size_t>(c) < n.size()) ++n[static_cast<std::size_t>(c)];
  return n;
}

namespace {
std::vector<std::string> strings(const YAML::Node& n, const std::string& path, const char* key) {
  if (!n || !n.IsSequence()) throw ModelError(path + ": '" + key + "' must be a list of names");
  std::vector<std::string> out;
  for (const auto& e : n) out.push_back(e.as<std::string>());
  return out;
}
}  // namespace

YAML::Node read_model_file(const std::string& path, const std::string& want_kind, ModelHeader& h) {
  if (!std::filesystem::exists(path)) throw ModelError(path + ": no such model file");
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ":" + std::to_string(e.mark.line + 1) + ": not a YAML model file (" + e.msg + ")");
  }
  if (!doc.IsMap() || !doc["gestureflow_model"])
    throw ModelError(path + ": not a gestureflow model file (no 'gestureflow_model:' version key)");
  try {
    h.version = doc["gestureflow_model"].as<int>();
    if (h.version != kModelVersion)
      throw ModelError(path + ": model format version " + std::to_string(h.version) + "; this gestureflow reads version " +
                       std::to_string(kModelVersion) + " (retrain with gestureflow train)");
    h.kind = doc["kind"] ? doc["kind"].as<std::string>() : "";
    if (!want_kind.empty() && h.kind != want_kind)
      throw ModelError(path + ": a '" + h.kind + "' model, but this node reads '" + want_kind + "' models");
    h.features = strings(doc["features"], path, "features");
    h.classes = strings(doc["classes"], path, "classes");
    if (h.classes.size() < 2) throw ModelError(path + ": 'classes' needs at least two labels");
    h.training = doc["training"] ? doc["training"] : YAML::Node(YAML::NodeType::Map);
    if (!doc[h.kind] || !doc[h.kind].IsMap()) throw ModelError(path + ": no '" + h.kind + ":' section");
    return doc[h.kind];
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

void write_model_file(const std::string& path, const ModelHeader& h, const YAML::Node& body) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "gestureflow_model" << YAML::Value << kModelVersion;
  out << YAML::Key << "kind" << YAML::Value << h.kind;
  out << YAML::Key << "features" << YAML::Value << YAML::Flow << h.features;
  out << YAML::Key << "classes" << YAML::Value << YAML::Flow << h.classes;
  if (h.training && h.training.IsMap() && h.training.size()) out << YAML::Key << "training" << YAML::Value << h.training;
  out << YAML::Key << h.kind << YAML::Value << body;
  out << YAML::EndMap;
  if (!out.good()) throw ModelError(path + ": cannot encode the model (" + out.GetLastError() + ")");
  try {
    write_file_atomic(path, std::string("# gestureflow model - written by `gestureflow train`, read by ") +
                                (h.kind == "svm" ? "SvmClassifier" : "TemplateClassifier") + " (docs/models.md)\n" + out.c_str() + "\n",
                      "the model file");
  } catch (const std::runtime_error& e) {
    throw ModelError(e.what());
  }
}

std::string layout_mismatch(const std::string& model_path, const std::vector<std::string>& m,
                            const std::vector<std::string>& s) {
  if (m == s) return {};
  auto join = [](const std::vector<std::string>& v) {
    std::string r;
    for (auto& x : v) r += (r.empty() ? "" : ", ") + x;
    return "[" + r + "]";
  };
  return "model " + model_path + " reads features " + join(m) + " but the stream carries " + join(s) +
         ": retrain the model with this pipeline (gestureflow train)";
}

std::vector<int> stratified_folds(const std::vector<int>& y, int n_classes, int folds, unsigned seed) {
  std::vector<int> fold(y.size(), 0);
  std::mt19937 rng(seed);
  int next = 0;  // continue the round-robin across classes so fold sizes stay even
  for (int c = 0; c < n_classes; ++c) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < y.size(); ++i)
      if (y[i] == c) idx.push_back(i);
    std::shuffle(idx.begin(), idx.end(), rng);
    for (std::size_t i : idx) {
      fold[i] = next;
      next = (next + 1) % folds;
    }
  }
  return fold;
}

}  // namespace gf::learn
