// gestureflow train — runs a pipeline up to its trainable classifier (SvmClassifier, TemplateClassifier) on every
// image of a dataset's train part, trains the classifier, writes the model file, and evaluates the whole pipeline
// (the real classifier node reading the new model) on the held-out part. See docs/models.md.
#include "train_cmd.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "gf/dataset.hpp"
#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "prepare.hpp"
#include "progress.hpp"
#include "svm_model.hpp"
#include "template_model.hpp"

namespace gf::cli {

namespace {

constexpr int kOk = 0, kRuntime = 1, kInvalid = 2;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100.0 * v);
  return b;
}

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string r;
  for (auto& s : v) r += (r.empty() ? "" : sep) + s;
  return r;
}

// One frame's outcome: its label, and the features (train) or gesture (evaluate) the pipeline produced.
struct Row {
  std::string source;
  std::optional<std::string> label;
  std::optional<Features> features;
  std::optional<Gesture> gesture;
};

// Runs `sub` to the end, collecting the frames' labels and the packets on `features_stream` / `gesture_stream`.
std::map<std::uint64_t, Row> collect(const GraphConfig& sub, const std::string& frame_stream,
                                     const std::string& features_stream, const std::string& gesture_stream,
                                     const std::string& what, long long total) {
  Diagnostics diag;
  auto graph = Graph::create(sub, Registry::global(), diag);
  if (!graph) throw Failure{kRuntime, diag.str()};
  std::mutex mu;
  std::map<std::uint64_t, Row> rows;
  Progress bar(what, total);
  long long done = 0;
  graph->observe(frame_stream, [&](const Packet& p) {
    const Frame& f = p.get<Frame>();
    std::lock_guard<std::mutex> lk(mu);
    Row& r = rows[p.seq()];
    r.source = f.source;
    r.label = f.label;
  });
  if (!features_stream.empty())
    graph->observe(features_stream, [&](const Packet& p) {
      std::lock_guard<std::mutex> lk(mu);
      rows[p.seq()].features = p.get<Features>();
      if (gesture_stream.empty()) bar.update(++done);
    });
  if (!gesture_stream.empty())
    graph->observe(gesture_stream, [&](const Packet& p) {
      std::lock_guard<std::mutex> lk(mu);
      rows[p.seq()].gesture = p.get<Gesture>();
      bar.update(++done);
    });
  RunResult r = graph->run();
  bar.done();
  if (!r.ok) {
    std::string m = r.stop_reason.empty() ? "the pipeline failed" : r.stop_reason;
    for (auto& e : r.errors)
      if (e != r.stop_reason) m += "\n  " + e;
    throw Failure{kRuntime, m};
  }
  if (!r.errors.empty()) log().warn("{} frame(s) skipped after node errors (on_error: skip)", r.errors.size());
  return rows;
}

void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
  if (!f.flush()) throw Failure{kRuntime, p.string() + ": cannot write"};
}

int run_train(const TrainArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  // Parse, override, validate: the same checks as `gestureflow run`.
  GraphConfig cfg;
  if (!prepare(a.pipeline, a.sets, cfg, a.source)) return kInvalid;

  // The classifier to train.
  int ci = -1;
  std::vector<std::string> trainable;
  for (std::size_t i = 0; i < cfg.nodes.size(); ++i) {
    const auto& n = cfg.nodes[i];
    if (n.type != "SvmClassifier" && n.type != "TemplateClassifier") continue;
    trainable.push_back(n.id + " (" + n.type + ")");
    if (a.node.empty() || a.node == n.id) ci = ci == -1 ? static_cast<int>(i) : -2;
  }
  if (trainable.empty()) {
    std::cerr << "error: " << a.pipeline << ": no trainable classifier (SvmClassifier or TemplateClassifier) in the pipeline\n";
    return kInvalid;
  }
  if (ci == -2) {
    std::cerr << "error: " << a.pipeline << ": several trainable classifiers (" << join(trainable)
              << "); choose one with --node ID\n";
    return kInvalid;
  }
  if (ci == -1) {
    std::cerr << "error: " << a.pipeline << ": --node " << a.node << ": no trainable classifier with that id (the pipeline has "
              << join(trainable) << ")\n";
    return kInvalid;
  }
  const NodeConfig clf = cfg.nodes[static_cast<std::size_t>(ci)];
  const bool is_svm = clf.type == "SvmClassifier";
  const std::string features_stream = binding(clf.inputs, "FEATURES")->stream;
  const std::string gesture_stream = binding(clf.outputs, "GESTURE") ? binding(clf.outputs, "GESTURE")->stream : "";
  const Params clf_params = resolve_params(clf, Registry::global().find(clf.type)->spec);
  const std::string out = a.out.empty() ? clf_params.get<std::string>("model") : a.out;

  // Its source: the one source upstream of it.
  const auto prod = producers(cfg);
  const std::set<int> feat_nodes = upstream(cfg, prod.at(features_stream));
  std::vector<int> sources;
  for (int i : feat_nodes)
    if (Registry::global().find(cfg.nodes[static_cast<std::size_t>(i)].type)->spec.is_source()) sources.push_back(i);
  if (sources.size() != 1) {
    std::cerr << "error: " << a.pipeline << ": the classifier '" << clf.id << "' must have exactly one source upstream, it has "
              << sources.size() << "\n";
    return kInvalid;
  }
  NodeConfig& src = cfg.nodes[static_cast<std::size_t>(sources[0])];
  const bool folder = src.type == "ImageFolderSource";
  const PortBinding* frame_out = binding(src.outputs, "FRAME");
  if (!frame_out) {
    std::cerr << "error: " << a.pipeline << ": source '" << src.id << "' has no FRAME output to read labels from\n";
    return kInvalid;
  }
  if (!folder && (!a.dataset.empty() || !a.classes.empty() || !a.split.empty())) {
    std::cerr << "error: --dataset, --classes and --split set an ImageFolderSource's params; the source '" << src.id
              << "' is a " << src.type << " (use --set " << src.id << ".PARAM=VALUE)\n";
    return kInvalid;
  }
  std::string split_desc = "all (no held-out part)";
  bool evaluate = false;
  Dataset train_ds, test_ds;
  if (folder) {
    if (!a.dataset.empty()) set_param(src, "path", YAML::Node(a.dataset));
    if (!a.classes.empty()) set_param(src, "classes", YAML::Node(split_list(a.classes)));
    const NodeSpec& sspec = Registry::global().find(src.type)->spec;
    std::string split_by = resolve_params(src, sspec).get<std::string>("split_by");
    if (a.split == "person") split_by = "group";
    else if (a.split == "seed") split_by = "seed";
    else if (!a.split.empty() && a.split != "all") {
      std::cerr << "error: --split: '" << a.split << "' is not one of person, seed, all\n";
      return kInvalid;
    }
    set_param(src, "split_by", YAML::Node(split_by));
    const bool split_all = a.split == "all";
    set_param(src, "split", YAML::Node(split_all ? "all" : "train"));
    Params sp = resolve_params(src, sspec);
    try {
      DatasetOptions o = dataset_options(sp);
      train_ds = load_dataset(sp.get<std::string>("path"), o);
      if (!split_all) {
        o.split = "test";
        test_ds = load_dataset(sp.get<std::string>("path"), o);
      }
    } catch (const DatasetError& e) {
      std::cerr << "error: " << (a.split == "person" ? "--split person: " : "") << e.what() << "\n";
      return kInvalid;
    }
    if (train_ds.items.empty()) {
      std::cerr << "error: " << train_ds.root << ": the train part is empty\n";
      return kInvalid;
    }
    if (!split_all) {
      char b[160];
      std::snprintf(b, sizeof b, "%s (test_fraction %.2f, seed %lld)",
                    split_by == "group" ? "person-disjoint" : "seeded per image", sp.get<double>("test_fraction"),
                    sp.get<long long>("seed"));
      split_desc = b;
      evaluate = !a.no_evaluate && !test_ds.items.empty();
    }
  }

  std::cout << "train: " << a.pipeline << ", node " << clf.id << " (" << clf.type << "), features from '" << features_stream
            << "'\n";
  if (folder)
    std::cout << "dataset: " << train_ds.root << ", classes " << join(train_ds.labels) << ", split " << split_desc << "\n"
              << "  train part: " << train_ds.items.size() << " images"
              << (train_ds.groups ? " of " + std::to_string(train_ds.groups) + " persons" : std::string())
              << (evaluate ? ", test part: " + std::to_string(test_ds.items.size()) + " images" +
                                 (test_ds.groups ? " of " + std::to_string(test_ds.groups) + " persons" : std::string())
                           : std::string())
              << "\n";

  nlohmann::ordered_json rep;
  rep["pipeline"] = a.pipeline;
  rep["node"] = clf.id;
  rep["kind"] = is_svm ? "svm" : "template";
  rep["dataset"] = folder ? train_ds.root : src.id;
  rep["split"] = split_desc;

  // 1. Features of the train part.
  const auto t_feat = std::chrono::steady_clock::now();
  GraphConfig feat_cfg = subgraph(cfg, feat_nodes);
  auto rows = collect(feat_cfg, frame_out->stream, features_stream, "", "features",
                      folder ? static_cast<long long>(train_ds.items.size()) : 0);
  const double feat_s = seconds_since(t_feat);

  learn::TrainSet set;
  if (folder) set.classes = train_ds.labels;
  std::map<std::string, std::size_t> rejected;
  std::map<std::string, std::map<std::string, std::size_t>> rejected_per_class;
  std::size_t unlabeled = 0, images = 0, no_features = 0;
  std::vector<std::pair<std::string, Features>> accepted;
  for (auto& [seq, r] : rows) {
    ++images;
    if (!r.label) {
      ++unlabeled;
      continue;
    }
    if (!r.features) {
      ++no_features;
      continue;
    }
    if (!r.features->reject_reason.empty()) {
      ++rejected[r.features->reject_reason];
      ++rejected_per_class[*r.label][r.features->reject_reason];
      continue;
    }
    accepted.emplace_back(*r.label, *r.features);
  }
  if (!folder) {
    std::set<std::string> seen;
    for (auto& [l, f] : accepted) seen.insert(l);
    set.classes.assign(seen.begin(), seen.end());
  }
  for (auto& [label, f] : accepted) {
    if (set.layout.empty()) set.layout = f.names;
    if (f.names != set.layout)
      throw Failure{kRuntime, "the features on '" + features_stream + "' changed layout between frames: [" + join(set.layout) +
                                  "] then [" + join(f.names) + "]"};
    auto it = std::find(set.classes.begin(), set.classes.end(), label);
    set.x.push_back(f.values);
    set.y.push_back(static_cast<int>(it - set.classes.begin()));
  }
  if (images == unlabeled && images > 0)
    throw Failure{kRuntime, "the source '" + src.id + "' gives no labels: training needs labeled frames"};
  std::size_t n_rej = 0;
  for (auto& [k, v] : rejected) n_rej += v;
  std::cout << "features: " << images << " images in " << std::fixed << std::setprecision(1) << feat_s << " s; used "
            << set.size() << ", rejected " << n_rej;
  if (n_rej) {
    std::cout << " (";
    bool first = true;
    for (auto& [k, v] : rejected) std::cout << (first ? "" : ", ") << k << " " << v, first = false;
    std::cout << ")";
  }
  if (unlabeled) std::cout << ", unlabeled " << unlabeled;
  if (no_features) std::cout << ", lost before the features " << no_features;
  std::cout << "\n";
  const auto per_class = set.per_class();
  std::cout << "  per class (used / rejected):";
  nlohmann::ordered_json jpc = nlohmann::ordered_json::object();
  for (std::size_t c = 0; c < set.classes.size(); ++c) {
    std::size_t rj = 0;
    for (auto& [k, v] : rejected_per_class[set.classes[c]]) rj += v;
    std::cout << " " << set.classes[c] << ": " << per_class[c] << "/" << rj;
    jpc[set.classes[c]] = {{"used", per_class[c]}, {"rejected", rj}};
  }
  std::cout << "\n";
  rep["train"] = {{"images", images}, {"used", set.size()}, {"rejected", n_rej}, {"rejected_by_reason", rejected},
                  {"unlabeled", unlabeled}, {"per_class", jpc}, {"features_seconds", feat_s}};
  rep["features"] = set.layout;
  rep["classes"] = set.classes;

  // 2. Train.
  learn::ModelHeader* header = nullptr;
  std::optional<learn::SvmModel> svm;
  std::optional<learn::TemplateModel> tmpl;
  YAML::Node training(YAML::NodeType::Map);
  training["pipeline"] = a.pipeline;
  training["node"] = clf.id;
  training["dataset"] = folder ? train_ds.root : src.id;
  training["split"] = split_desc;
  training["images"] = images;
  training["used"] = set.size();
  for (auto& [k, v] : rejected) training["rejected"][k] = v;
  try {
    if (is_svm) {
      learn::SvmTrainOptions o;
      o.folds = a.folds;
      o.jobs = a.jobs;
      o.seed = a.seed;
      if (a.grid == "coarse") {
        for (int e = -5; e <= 15; e += 4) o.log2c.push_back(e);
        for (int e = 3; e >= -15; e -= 4) o.log2g.push_back(e);
      }
      const long long fits = static_cast<long long>((o.log2c.empty() ? 11 : o.log2c.size()) *
                                                    (o.log2g.empty() ? 10 : o.log2g.size())) * std::min<long long>(a.folds, std::max<std::size_t>(2, set.size()));
      Progress bar("grid search", fits);
      std::mutex mu;
      o.progress = [&](long long d, long long) {
        std::lock_guard<std::mutex> lk(mu);
        bar.update(d);
      };
      learn::SvmTrainReport r;
      svm = learn::SvmModel::train(set, o, &r);
      bar.done();
      const int jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      std::cout << "grid search: " << r.grid.size() << " (C, gamma) points x " << a.folds << " folds on " << jobs
                << " threads, " << std::setprecision(1) << r.seconds << " s\n";
      char best[200];
      std::snprintf(best, sizeof best, "  best: C = 2^%g = %g, gamma = 2^%g = %g, cross-validated accuracy %s, %d support vectors\n",
                    std::log2(r.c), r.c, std::log2(r.gamma), r.gamma, pct(r.cv_accuracy).c_str(), r.support_vectors);
      std::cout << best;
      nlohmann::ordered_json grid = nlohmann::ordered_json::array();
      for (auto& g : r.grid) grid.push_back({g.log2c, g.log2g, g.accuracy});
      rep["svm"] = {{"C", r.c}, {"gamma", r.gamma}, {"log2_C", std::log2(r.c)}, {"log2_gamma", std::log2(r.gamma)},
                    {"cv_accuracy", r.cv_accuracy}, {"folds", a.folds}, {"support_vectors", r.support_vectors},
                    {"train_seconds", r.seconds}, {"jobs", jobs}, {"grid", grid}};
      training["folds"] = a.folds;
      training["grid"] = a.grid;
      training["seconds"] = r.seconds;
      header = &svm->header();
    } else {
      learn::TemplateTrainOptions o;
      o.metric = learn::parse_shape_metric(a.metric);
      o.features = split_list(a.template_features);
      o.per_class = a.templates_per_class;
      learn::TemplateTrainReport r;
      tmpl = learn::TemplateModel::train(set, o, &r);
      std::cout << "templates: " << tmpl->templates().size() << " (" << a.templates_per_class << " per class, k-medoids), distance "
                << a.metric << " over " << join(o.features) << "; accuracy on the train part " << pct(r.train_accuracy)
                << ", " << std::fixed << std::setprecision(2) << r.seconds << " s\n";
      rep["template"] = {{"metric", a.metric}, {"use", o.features}, {"per_class", a.templates_per_class},
                         {"templates", tmpl->templates().size()}, {"train_accuracy", r.train_accuracy},
                         {"train_seconds", r.seconds}};
      training["per_class"] = a.templates_per_class;
      header = &tmpl->header();
    }
  } catch (const learn::ModelError& e) {
    throw Failure{kRuntime, std::string("training failed: ") + e.what()};
  }
  header->training = training;
  try {
    if (svm) svm->save(out);
    else tmpl->save(out);
  } catch (const learn::ModelError& e) {
    throw Failure{kRuntime, e.what()};
  }
  std::cout << "model: " << out << " (" << (is_svm ? "svm" : "template") << ", " << set.layout.size() << " features, "
            << set.classes.size() << " classes)\n";
  rep["model"] = out;

  // 3. Evaluate the pipeline with the real classifier node on the held-out part.
  std::vector<std::vector<double>> test_x;
  std::vector<int> test_y;
  if (evaluate && !gesture_stream.empty()) {
    GraphConfig ev = cfg;
    set_param(*find(ev, src.id), "split", YAML::Node("test"));
    set_param(*find(ev, clf.id), "model", YAML::Node(out));
    std::set<int> keep = upstream(ev, ci);
    GraphConfig ev_cfg = subgraph(ev, keep);
    const auto t_ev = std::chrono::steady_clock::now();
    auto erows = collect(ev_cfg, frame_out->stream, features_stream, gesture_stream, "evaluate",
                         static_cast<long long>(test_ds.items.size()));
    const double ev_s = seconds_since(t_ev);
    const std::size_t k = set.classes.size();
    std::vector<std::vector<std::size_t>> conf(k, std::vector<std::size_t>(k + 1, 0));
    std::map<std::string, std::size_t> ev_rej;
    std::size_t n = 0, correct = 0, rej = 0;
    for (auto& [seq, r] : erows) {
      if (!r.label || !r.gesture) continue;
      auto it = std::find(set.classes.begin(), set.classes.end(), *r.label);
      if (it == set.classes.end()) continue;
      const std::size_t t = static_cast<std::size_t>(it - set.classes.begin());
      ++n;
      if (r.features && r.features->reject_reason.empty()) {
        test_x.push_back(r.features->values);
        test_y.push_back(static_cast<int>(t));
      }
      if (r.gesture->rejected) {
        ++rej;
        ++ev_rej[r.gesture->reason];
        ++conf[t][k];
        continue;
      }
      auto pit = std::find(set.classes.begin(), set.classes.end(), r.gesture->label);
      const std::size_t pc = static_cast<std::size_t>(pit - set.classes.begin());
      if (pc < k) ++conf[t][pc];
      if (pc == t) ++correct;
    }
    const double acc = n ? static_cast<double>(correct) / static_cast<double>(n) : 0;
    const double acc_acc = n > rej ? static_cast<double>(correct) / static_cast<double>(n - rej) : 0;
    std::cout << "test part: " << n << " images in " << std::fixed << std::setprecision(1) << ev_s << " s: accuracy "
              << pct(acc) << " (rejections as errors), " << pct(acc_acc) << " of accepted; rejected " << pct(n ? double(rej) / n : 0);
    if (rej) {
      std::cout << " (";
      bool first = true;
      for (auto& [kk, v] : ev_rej) std::cout << (first ? "" : ", ") << kk << " " << v, first = false;
      std::cout << ")";
    }
    std::cout << "\n  class      n  correct  rejected  accuracy\n";
    nlohmann::ordered_json jc = nlohmann::ordered_json::object();
    for (std::size_t c = 0; c < k; ++c) {
      std::size_t nc = 0;
      for (auto v : conf[c]) nc += v;
      const double ac = nc ? static_cast<double>(conf[c][c]) / static_cast<double>(nc) : 0;
      char b[160];
      std::snprintf(b, sizeof b, "  %-8s %4zu  %7zu  %8zu  %8s\n", set.classes[c].c_str(), nc, conf[c][c], conf[c][k],
                    pct(ac).c_str());
      std::cout << b;
      jc[set.classes[c]] = {{"n", nc}, {"correct", conf[c][c]}, {"rejected", conf[c][k]}, {"accuracy", ac}};
    }
    std::cout << "  confusion (rows: truth; columns: predicted, then rejected)\n         ";
    for (auto& l : set.classes) std::printf("%5s", l.substr(0, 5).c_str()), std::fflush(stdout);
    std::cout << "  rej\n";
    for (std::size_t c = 0; c < k; ++c) {
      char b[32];
      std::snprintf(b, sizeof b, "  %-6s ", set.classes[c].substr(0, 6).c_str());
      std::cout << b;
      for (std::size_t j = 0; j <= k; ++j) {
        std::snprintf(b, sizeof b, "%5zu", conf[c][j]);
        std::cout << b;
      }
      std::cout << "\n";
    }
    rep["test"] = {{"images", n},
                   {"accuracy", acc},
                   {"accepted_accuracy", acc_acc},
                   {"rejected", n ? double(rej) / n : 0},
                   {"rejected_by_reason", ev_rej},
                   {"per_class", jc},
                   {"confusion", {{"labels", set.classes}, {"rows_truth_columns_predicted_then_rejected", conf}}},
                   {"seconds", ev_s}};
  } else if (!evaluate) {
    std::cout << "no held-out part to evaluate on" << (a.no_evaluate ? " (--no-evaluate)" : "") << "\n";
  }

  // 4. LIBSVM's text format, to cross-check with svm-scale / svm-train / svm-predict.
  if (!a.export_dir.empty()) {
    namespace fs = std::filesystem;
    fs::path d(a.export_dir);
    std::error_code ec;
    fs::create_directories(d, ec);
    write_text(d / "train.txt", learn::to_libsvm_lines(set.x, set.y));
    if (!test_x.empty()) write_text(d / "test.txt", learn::to_libsvm_lines(test_x, test_y));
    std::string cl;
    for (std::size_t c = 0; c < set.classes.size(); ++c) cl += std::to_string(c) + " " + set.classes[c] + "\n";
    write_text(d / "classes.txt", cl);
    std::string feats;
    for (std::size_t j = 0; j < set.layout.size(); ++j) feats += std::to_string(j + 1) + " " + set.layout[j] + "\n";
    write_text(d / "features.txt", feats);
    if (svm) {
      write_text(d / "range", svm->scaling().range_file_text());
      write_text(d / "model.libsvm", svm->libsvm_text());
    }
    std::cout << "libsvm files: " << d.string() << "/{train.txt" << (test_x.empty() ? "" : ", test.txt")
              << ", classes.txt, features.txt" << (svm ? ", range, model.libsvm" : "") << "}\n";
  }
  const double total_s = seconds_since(t_start);
  rep["seconds"] = total_s;
  std::cout << "done in " << std::fixed << std::setprecision(1) << total_s << " s\n";
  if (!a.report.empty()) {
    std::ofstream f(a.report);
    f << rep.dump(2) << "\n";
    if (!f.flush()) throw Failure{kRuntime, a.report + ": cannot write the report"};
  }
  return kOk;
}

}  // namespace

int train(const TrainArgs& a) {
  return guarded([&] { return run_train(a); });
}

std::function<int()> add_train_command(CLI::App& app, std::function<bool()> load_plugins) {
  auto a = std::make_shared<TrainArgs>();
  auto* c = app.add_subcommand("train", "Train a pipeline's SvmClassifier or TemplateClassifier on a labeled dataset");
  c->footer(
      "Runs the pipeline up to the classifier on every image of the dataset's train part, trains the classifier,\n"
      "writes the model file (versioned, with the feature layout), then runs the whole pipeline with the new model\n"
      "on the held-out part and prints its accuracy. --dataset/--classes/--split set the ImageFolderSource's params.\n"
      "Example:\n"
      "  gestureflow train pipelines/p1_svm.yaml --dataset ../shared/data/sign-language-digits/Dataset \\\n"
      "      --classes 0,1,2,3,4,5 --split person --out out/models/p1_svm.model\n"
      "See docs/models.md.");
  c->add_option("pipeline", a->pipeline, "pipeline YAML file with a trainable classifier")->required();
  c->add_option("--dataset", a->dataset, "dataset folder or manifest (sets the source's path)");
  c->add_option("--classes", a->classes, "dataset labels to use, comma-separated (sets the source's classes)");
  c->add_option("--split", a->split, "person (person-disjoint), seed (per image) or all (no held-out part); default: the source's split_by");
  c->add_option("--out", a->out, "model file to write (default: the classifier's model param)");
  c->add_option("--node", a->node, "the classifier's node id, when the pipeline has several");
  c->add_option("--set", a->sets, "override a param: node.param=value (repeatable)")
      ->allow_extra_args(false);
  c->add_option("--export-libsvm", a->export_dir, "also write train.txt/test.txt (LIBSVM format), range and model.libsvm here");
  c->add_option("--report", a->report, "write every figure as JSON to this file");
  c->add_flag("--no-evaluate", a->no_evaluate, "do not run the held-out part");
  c->add_option("--folds", a->folds, "SVM: cross-validation folds")->default_val(5)->check(CLI::Range(2, 100));
  c->add_option("--grid", a->grid, "SVM: full (grid.py's, log2 C -5..15, log2 gamma 3..-15, step 2) or coarse (step 4)")
      ->default_val("full")
      ->check(CLI::IsMember({"full", "coarse"}));
  c->add_option("--jobs", a->jobs, "SVM: threads for the folds (0 = every core)")->default_val(0)->check(CLI::Range(0, 256));
  c->add_option("--seed", a->seed, "fold assignment and libsvm's probability estimates")->default_val(1);
  c->add_option("--metric", a->metric, "templates: shape distance i1, i2 or i3 (cv::matchShapes)")
      ->default_val("i1")
      ->check(CLI::IsMember({"i1", "i2", "i3"}));
  c->add_option("--templates-per-class", a->templates_per_class, "templates: k-medoids per class")
      ->default_val(1)
      ->check(CLI::Range(1, 1000));
  c->add_option("--template-features", a->template_features, "templates: features to match, comma-separated")
      ->default_val("hu1,hu2,hu3,hu4,hu5,hu6,hu7");
  return [a, load_plugins]() -> int {
    if (!load_plugins()) {
      std::cerr << "error: plugins were rejected (above); nothing was started\n";
      return kInvalid;
    }
    return train(*a);
  };
}

}  // namespace gf::cli
