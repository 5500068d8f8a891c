// A trainable classifier written as an outside developer would: core headers only, nothing of tools/ or of the
// shipped plugins. KnnClassifier: k nearest neighbours on a feature vector (z-scored), with a trainer that
// `gestureflow train` and compare's automatic training run, and a packet type of its own (Neighbours).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "gf/param_schema.hpp"
#include "gf/plugin.hpp"
#include "neighbours.hpp"

namespace {

using namespace gf;

struct KnnParams {
  std::string model;
  int k = 3;
  double min_score = 0;
  static const ParamSchema<KnnParams>& schema() {
    static const auto s = ParamSchema<KnnParams>::build([](auto& d) {
      d.field(&KnnParams::model, "model", "model file written by the trainer").require();
      d.field(&KnnParams::k, "k", "neighbours that vote").range(1, 99);
      d.field(&KnnParams::min_score, "min_score", "reject (low_score) below this share of the vote").range(0, 1);
    });
    return s;
  }
};

struct KnnOptions {
  bool standardize = true;
  int max_per_class = 0;
  static const ParamSchema<KnnOptions>& schema() {
    static const auto s = ParamSchema<KnnOptions>::build([](auto& d) {
      d.field(&KnnOptions::standardize, "standardize", "z-score every feature with the training mean and spread");
      d.field(&KnnOptions::max_per_class, "max_per_class", "keep at most this many samples per class (0 = all)").at_least(0);
    });
    return s;
  }
};

struct KnnModel {
  std::vector<std::string> layout;
  std::vector<double> mean, scale;
  std::vector<std::vector<double>> x;
  std::vector<std::string> y;
};

Status fit_knn(TrainContext& c, TrainReport& r) {
  const KnnOptions o = KnnOptions::schema().read(*c.options);
  KnnModel m;
  std::map<std::string, int> kept;
  std::size_t rejected = 0;
  for (auto& s : c.data->samples) {
    const Features& f = s.packet.get<Features>();
    if (!f.reject_reason.empty()) {
      ++rejected;
      continue;
    }
    if (o.max_per_class > 0 && kept[s.label] >= o.max_per_class) continue;
    if (m.layout.empty()) m.layout = f.names;
    if (f.names != m.layout) return Status::error("the feature layout changed between frames");
    ++kept[s.label];
    m.x.push_back(f.values);
    m.y.push_back(s.label);
  }
  if (m.x.size() < 2) return Status::error("fewer than two accepted samples");
  const std::size_t d = m.layout.size();
  m.mean.assign(d, 0);
  m.scale.assign(d, 1);
  if (o.standardize) {
    for (auto& v : m.x)
      for (std::size_t j = 0; j < d; ++j) m.mean[j] += v[j] / static_cast<double>(m.x.size());
    for (std::size_t j = 0; j < d; ++j) {
      double ss = 0;
      for (auto& v : m.x) ss += (v[j] - m.mean[j]) * (v[j] - m.mean[j]);
      const double sd = std::sqrt(ss / static_cast<double>(m.x.size()));
      m.scale[j] = sd > 1e-12 ? sd : 1;
    }
  }
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    for (std::size_t j = 0; j < d; ++j) m.x[i][j] = (m.x[i][j] - m.mean[j]) / m.scale[j];
    c.report_progress("index", static_cast<long long>(i + 1), static_cast<long long>(m.x.size()));
  }
  YAML::Node n;
  n["kind"] = "knn";
  for (auto& s : m.layout) n["features"].push_back(s);
  for (double v : m.mean) n["mean"].push_back(v);
  for (double v : m.scale) n["scale"].push_back(v);
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    YAML::Node row;
    row["label"] = m.y[i];
    for (double v : m.x[i]) row["x"].push_back(v);
    n["samples"].push_back(row);
  }
  n["training"] = c.provenance;
  std::ofstream f(c.artifact);
  f << n << "\n";
  if (!f.flush()) return Status::error(c.artifact + ": cannot write");
  r.line("knn: " + std::to_string(m.x.size()) + " samples indexed (" + std::to_string(rejected) + " rejected frames left out)");
  r.figures["knn"]["samples"] = m.x.size();
  r.figures["knn"]["rejected"] = rejected;
  return Status::ok();
}

class KnnClassifier : public Node {
 public:
  static constexpr In<Features> kFeatures{"FEATURES", "a feature vector in the model's layout"};
  static constexpr Out<Gesture> kGesture{"GESTURE", "the majority label of the k nearest samples"};
  static constexpr Out<gf_test::Neighbours> kNeighbours{"NEIGHBOURS", "the k nearest samples (labels, distances)"};

  static NodeSpec spec() {
    NodeSpec s;
    s.type = "KnnClassifier";
    s.summary = "k nearest neighbours on the features (a test plugin)";
    s.input(kFeatures).output(kGesture).output(kNeighbours).params_from(KnnParams::schema());
    TrainerSpec t;
    t.input = "FEATURES";
    t.artifact_param = "model";
    t.options = KnnOptions::schema().specs();
    t.doc = "Stores the accepted training vectors, z-scored.";
    t.fit = fit_knn;
    s.trainable(std::move(t));
    return s;
  }

  Status open(const Params& p) override {
    cfg_ = KnnParams::schema().read(p);
    try {
      YAML::Node n = YAML::LoadFile(cfg_.model);
      m_.layout = n["features"].as<std::vector<std::string>>();
      m_.mean = n["mean"].as<std::vector<double>>();
      m_.scale = n["scale"].as<std::vector<double>>();
      for (auto row : n["samples"]) {
        m_.y.push_back(row["label"].as<std::string>());
        m_.x.push_back(row["x"].as<std::vector<double>>());
      }
    } catch (const std::exception& e) {
      return Status::error(cfg_.model + ": " + e.what());
    }
    return Status::ok();
  }

  Status process(ProcessContext& ctx) override {
    const Features& f = ctx.in(kFeatures);
    Gesture g;
    gf_test::Neighbours nb;
    if (!f.reject_reason.empty()) {
      g.rejected = true;
      g.reason = f.reject_reason;
    } else {
      if (f.names != m_.layout) return Status::error("feature layout differs from the model's");
      std::vector<std::pair<double, std::size_t>> d;
      for (std::size_t i = 0; i < m_.x.size(); ++i) {
        double s = 0;
        for (std::size_t j = 0; j < f.values.size(); ++j) {
          const double z = (f.values[j] - m_.mean[j]) / m_.scale[j] - m_.x[i][j];
          s += z * z;
        }
        d.push_back({s, i});
      }
      const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(cfg_.k), d.size());
      std::partial_sort(d.begin(), d.begin() + static_cast<long>(k), d.end());
      std::map<std::string, int> votes;
      for (std::size_t i = 0; i < k; ++i) {
        nb.labels.push_back(m_.y[d[i].second]);
        nb.distances.push_back(std::sqrt(d[i].first));
        ++votes[m_.y[d[i].second]];
      }
      auto best = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) { return a.second < b.second; });
      g.label = best->first;
      g.score = static_cast<double>(best->second) / static_cast<double>(k);
      if (g.score < cfg_.min_score) g.rejected = true, g.reason = "low_score";
    }
    ctx.emit(kGesture, std::move(g));
    ctx.emit(kNeighbours, std::move(nb));
    return Status::ok();
  }

 private:
  KnnParams cfg_;
  KnnModel m_;
};

void register_nodes(Registrar& r) { r.add<KnnClassifier>(); }

}  // namespace

GF_PLUGIN("test_knn", "1.0.0", register_nodes)
