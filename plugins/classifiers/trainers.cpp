#include "trainers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "gf/dataset.hpp"
#include "gf/text.hpp"
#include "gf/param_schema.hpp"
#include "svm_model.hpp"
#include "template_model.hpp"

namespace gf {

namespace {

void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
  if (!f.flush()) throw learn::ModelError(p.string() + ": cannot write");
}

struct SvmOptions {
  int folds = 5;
  std::string grid = "full";
  int seed = 1;
  std::string export_libsvm;
  static const ParamSchema<SvmOptions>& schema() {
    static const auto s = ParamSchema<SvmOptions>::build([](auto& d) {
      d.field(&SvmOptions::folds, "folds", "cross-validation folds of the grid search").range(2, 100);
      d.choice(&SvmOptions::grid, "grid", {"full", "coarse"},
               "full: grid.py's (log2 C -5..15, log2 gamma 3..-15, step 2); coarse: step 4");
      d.field(&SvmOptions::seed, "seed", "fold assignment and libsvm's probability estimates").at_least(0);
      d.field(&SvmOptions::export_libsvm, "export_libsvm",
              "also write train.txt/test.txt (LIBSVM format), range and model.libsvm to this folder");
    });
    return s;
  }
};

struct TemplateOptions {
  std::string metric = "i1";
  int templates_per_class = 1;
  std::string template_features = "hu1,hu2,hu3,hu4,hu5,hu6,hu7";
  static const ParamSchema<TemplateOptions>& schema() {
    static const auto s = ParamSchema<TemplateOptions>::build([](auto& d) {
      d.choice(&TemplateOptions::metric, "metric", {"i1", "i2", "i3"}, "shape distance (cv::matchShapes)");
      d.field(&TemplateOptions::templates_per_class, "templates_per_class", "k-medoids per class").range(1, 1000);
      d.field(&TemplateOptions::template_features, "template_features", "features to match, comma-separated");
    });
    return s;
  }
};

YAML::Node provenance_with(const TrainContext& c, const learn::TrainSet& set, const TrainReport& r) {
  YAML::Node t = YAML::Clone(c.provenance);
  t["used"] = set.size();
  if (r.figures["train"] && r.figures["train"]["rejected_by_reason"])
    t["rejected"] = YAML::Clone(r.figures["train"]["rejected_by_reason"]);
  return t;
}

// The held-out part as LIBSVM data (accepted frames of known classes only).
void held_out_xy(const TrainData& d, const learn::TrainSet& set, std::vector<std::vector<double>>& x, std::vector<int>& y) {
  if (!d.held_out) return;
  for (auto& s : d.held_out()) {
    const Features& f = s.packet.get<Features>();
    if (!f.reject_reason.empty()) continue;
    auto it = std::find(set.classes.begin(), set.classes.end(), s.label);
    if (it == set.classes.end()) continue;
    x.push_back(f.values);
    y.push_back(static_cast<int>(it - set.classes.begin()));
  }
}

void export_libsvm(const std::string& dir, const TrainData& d, const learn::TrainSet& set, const learn::SvmModel* svm,
                   TrainReport& r) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path p(dir);
  write_text(p / "train.txt", learn::to_libsvm_lines(set.x, set.y));
  std::vector<std::vector<double>> tx;
  std::vector<int> ty;
  held_out_xy(d, set, tx, ty);
  if (!tx.empty()) write_text(p / "test.txt", learn::to_libsvm_lines(tx, ty));
  std::string cl, feats;
  for (std::size_t c = 0; c < set.classes.size(); ++c) cl += std::to_string(c) + " " + set.classes[c] + "\n";
  for (std::size_t j = 0; j < set.layout.size(); ++j) feats += std::to_string(j + 1) + " " + set.layout[j] + "\n";
  write_text(p / "classes.txt", cl);
  write_text(p / "features.txt", feats);
  if (svm) {
    write_text(p / "range", svm->scaling().range_file_text());
    write_text(p / "model.libsvm", svm->libsvm_text());
  }
  r.line("libsvm files: " + dir + "/{train.txt" + (tx.empty() ? "" : ", test.txt") + ", classes.txt, features.txt" +
         (svm ? ", range, model.libsvm" : "") + "}");
}

Status fit_svm(TrainContext& c, TrainReport& r) {
  const SvmOptions o = SvmOptions::schema().read(*c.options);
  try {
    learn::TrainSet set = features_train_set(*c.data, r);
    learn::SvmTrainOptions so;
    so.folds = o.folds;
    so.jobs = c.jobs;
    so.seed = static_cast<unsigned>(o.seed);
    if (o.grid == "coarse") {
      for (int e = -5; e <= 15; e += 4) so.log2c.push_back(e);
      for (int e = 3; e >= -15; e -= 4) so.log2g.push_back(e);
    }
    const long long fits = static_cast<long long>((so.log2c.empty() ? 11 : so.log2c.size()) *
                                                  (so.log2g.empty() ? 10 : so.log2g.size())) *
                           std::min<long long>(o.folds, static_cast<long long>(std::max<std::size_t>(2, set.size())));
    so.progress = [&c, fits](long long d, long long) { c.report_progress("grid search", d, fits); };
    so.stop = [&c] { return c.stop_requested(); };
    learn::SvmTrainReport sr;
    learn::SvmModel svm = learn::SvmModel::train(set, so, &sr);
    const int jobs = c.jobs > 0 ? c.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    char b[240];
    std::snprintf(b, sizeof b, "grid search: %zu (C, gamma) points x %d folds on %d threads, %.1f s", sr.grid.size(),
                  o.folds, jobs, sr.seconds);
    r.line(b);
    std::snprintf(b, sizeof b,
                  "  best: C = 2^%g = %g, gamma = 2^%g = %g, cross-validated accuracy %s, %d support vectors",
                  std::log2(sr.c), sr.c, std::log2(sr.gamma), sr.gamma, percent(sr.cv_accuracy).c_str(), sr.support_vectors);
    r.line(b);
    YAML::Node fig;
    fig["C"] = sr.c;
    fig["gamma"] = sr.gamma;
    fig["log2_C"] = std::log2(sr.c);
    fig["log2_gamma"] = std::log2(sr.gamma);
    fig["cv_accuracy"] = sr.cv_accuracy;
    fig["folds"] = o.folds;
    fig["support_vectors"] = sr.support_vectors;
    fig["train_seconds"] = sr.seconds;
    fig["jobs"] = jobs;
    YAML::Node grid(YAML::NodeType::Sequence);
    for (auto& g : sr.grid) {
      YAML::Node row(YAML::NodeType::Sequence);
      row.push_back(g.log2c);
      row.push_back(g.log2g);
      row.push_back(g.accuracy);
      grid.push_back(row);
    }
    fig["grid"] = grid;
    r.figures["svm"] = fig;
    YAML::Node t = provenance_with(c, set, r);
    t["folds"] = o.folds;
    t["grid"] = o.grid;
    t["seconds"] = sr.seconds;
    svm.header().training = t;
    if (c.artifact.empty()) return Status::error("no model file to write (give --out)");
    svm.save(c.artifact);
    r.line("model: " + c.artifact + " (svm, " + std::to_string(set.layout.size()) + " features, " +
           std::to_string(set.classes.size()) + " classes)");
    if (!o.export_libsvm.empty()) export_libsvm(o.export_libsvm, *c.data, set, &svm, r);
  } catch (const learn::TrainingStopped&) {
    return Status::error("stopped during the grid search: no model written");
  } catch (const learn::ModelError& e) {
    return Status::error(std::string("training failed: ") + e.what());
  }
  return Status::ok();
}

Status fit_template(TrainContext& c, TrainReport& r) {
  const TemplateOptions o = TemplateOptions::schema().read(*c.options);
  try {
    learn::TrainSet set = features_train_set(*c.data, r);
    learn::TemplateTrainOptions to;
    to.metric = learn::parse_shape_metric(o.metric);
    to.features = split_list(o.template_features);
    to.per_class = o.templates_per_class;
    learn::TemplateTrainReport tr;
    learn::TemplateModel m = learn::TemplateModel::train(set, to, &tr);
    char b[64];
    std::snprintf(b, sizeof b, ", %.2f s", tr.seconds);
    r.line("templates: " + std::to_string(m.templates().size()) + " (" + std::to_string(o.templates_per_class) +
           " per class, k-medoids), distance " + o.metric + " over " + join(to.features) + "; accuracy on the train part " +
           percent(tr.train_accuracy) + b);
    YAML::Node fig;
    fig["metric"] = o.metric;
    YAML::Node use(YAML::NodeType::Sequence);
    for (auto& f : to.features) use.push_back(f);
    fig["use"] = use;
    fig["per_class"] = o.templates_per_class;
    fig["templates"] = m.templates().size();
    fig["train_accuracy"] = tr.train_accuracy;
    fig["train_seconds"] = tr.seconds;
    r.figures["template"] = fig;
    YAML::Node t = provenance_with(c, set, r);
    t["per_class"] = o.templates_per_class;
    m.header().training = t;
    if (c.artifact.empty()) return Status::error("no model file to write (give --out)");
    m.save(c.artifact);
    r.line("model: " + c.artifact + " (template, " + std::to_string(set.layout.size()) + " features, " +
           std::to_string(set.classes.size()) + " classes)");
  } catch (const learn::ModelError& e) {
    return Status::error(std::string("training failed: ") + e.what());
  }
  return Status::ok();
}

}  // namespace

learn::TrainSet features_train_set(const TrainData& data, TrainReport& report) {
  learn::TrainSet set;
  set.classes = data.classes;
  std::map<std::string, std::size_t> rejected;
  std::map<std::string, std::size_t> rejected_per_class;
  std::vector<const TrainSample*> accepted;
  for (auto& s : data.samples) {
    const Features& f = s.packet.get<Features>();
    if (!f.reject_reason.empty()) {
      ++rejected[f.reject_reason];
      ++rejected_per_class[s.label];
      continue;
    }
    accepted.push_back(&s);
  }
  if (set.classes.empty()) {
    std::set<std::string> seen;
    for (auto* s : accepted) seen.insert(s->label);
    set.classes.assign(seen.begin(), seen.end());
  }
  for (auto* s : accepted) {
    const Features& f = s->packet.get<Features>();
    if (set.layout.empty()) set.layout = f.names;
    if (f.names != set.layout)
      throw learn::ModelError("the features changed layout between frames: [" + join(set.layout) + "] then [" +
                              join(f.names) + "]");
    auto it = std::find(set.classes.begin(), set.classes.end(), s->label);
    if (it == set.classes.end()) continue;  // a label outside the chosen classes
    set.x.push_back(f.values);
    set.y.push_back(static_cast<int>(it - set.classes.begin()));
  }
  std::size_t n_rej = 0;
  std::string why;
  for (auto& [k, v] : rejected) {
    n_rej += v;
    why += (why.empty() ? "" : ", ") + k + " " + std::to_string(v);
  }
  report.line("training set: used " + std::to_string(set.size()) + ", rejected " + std::to_string(n_rej) +
              (why.empty() ? "" : " (" + why + ")"));
  const auto per_class = set.per_class();
  std::string pc = "  per class (used / rejected):";
  YAML::Node jpc(YAML::NodeType::Map);
  for (std::size_t c = 0; c < set.classes.size(); ++c) {
    const std::size_t rj = rejected_per_class.count(set.classes[c]) ? rejected_per_class[set.classes[c]] : 0;
    pc += " " + set.classes[c] + ": " + std::to_string(per_class[c]) + "/" + std::to_string(rj);
    jpc[set.classes[c]]["used"] = per_class[c];
    jpc[set.classes[c]]["rejected"] = rj;
  }
  report.line(pc);
  YAML::Node tr = report.figures["train"];
  tr["used"] = set.size();
  tr["rejected"] = n_rej;
  YAML::Node rr(YAML::NodeType::Map);
  for (auto& [k, v] : rejected) rr[k] = v;
  tr["rejected_by_reason"] = rr;
  tr["per_class"] = jpc;
  YAML::Node layout(YAML::NodeType::Sequence);
  for (auto& n : set.layout) layout.push_back(n);
  report.figures["features"] = layout;
  return set;
}

TrainerSpec svm_trainer() {
  TrainerSpec t;
  t.input = "FEATURES";
  t.artifact_param = "model";
  t.options = SvmOptions::schema().specs();
  t.flag_aliases = {{"folds", "folds"}, {"grid", "grid"}, {"seed", "seed"}, {"export-libsvm", "export_libsvm"}};
  t.doc = "svm-scale ranges to [-1, 1], then C and gamma by a k-fold cross-validated grid search (LIBSVM's grid.py "
          "grid, every (point, fold) fit on its own core), then the final RBF model with probability estimates.";
  t.fit = fit_svm;
  return t;
}

TrainerSpec template_trainer() {
  TrainerSpec t;
  t.input = "FEATURES";
  t.artifact_param = "model";
  t.options = TemplateOptions::schema().specs();
  t.flag_aliases = {{"metric", "metric"},
                    {"templates-per-class", "templates_per_class"},
                    {"template-features", "template_features"}};
  t.doc = "Per-class k-medoid templates over the chosen Hu features, nearest by cv::matchShapes' i1/i2/i3.";
  t.fit = fit_template;
  return t;
}

}  // namespace gf
