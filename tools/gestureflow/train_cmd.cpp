// gestureflow train — trains any node whose spec declares a trainer (gf/trainer.hpp). A packet trainer: runs the
// pipeline up to the node on every labeled frame of the train part, hands the packets of the trainer's input port
// to the plugin's fit(), which writes the artifact; then evaluates the whole pipeline (the real node reading the
// new artifact) on the held-out part. A file trainer: fit() reads the --data files. See docs/models.md.
#include "train_cmd.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <fstream>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "gf/dataset.hpp"
#include "gf/text.hpp"
#include "gf/graph.hpp"
#include "gf/graph_model.hpp"
#include "gf/log.hpp"
#include "gf/metrics.hpp"
#include "prepare.hpp"
#include "progress.hpp"

namespace gf::cli {

namespace {

using json = nlohmann::ordered_json;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// YAML figures (what a trainer reports) as JSON, numbers as numbers.
json to_json(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      json o = json::object();
      for (auto it = n.begin(); it != n.end(); ++it) o[it->first.Scalar()] = to_json(it->second);
      return o;
    }
    case YAML::NodeType::Sequence: {
      json a = json::array();
      for (auto x : n) a.push_back(to_json(x));
      return a;
    }
    case YAML::NodeType::Scalar: {
      const std::string& s = n.Scalar();
      long long i;
      double d;
      if (n.Tag() != "!" && YAML::convert<long long>::decode(n, i) && s.find_first_of(".eE") == std::string::npos) return i;
      if (n.Tag() != "!" && YAML::convert<double>::decode(n, d) && !s.empty() &&
          s.find_first_not_of("0123456789+-.eE") == std::string::npos)
        return d;
      if (s == "true" || s == "false") return s == "true";
      return s;
    }
    default:
      return nullptr;
  }
}

// The trainer's options: --opt NAME=VALUE and the legacy flags, validated against its schema like node params.
Params trainer_options(const TrainerSpec& t, const TrainArgs& a, const std::string& who) {
  NodeSpec schema;
  schema.type = who;
  schema.params = t.options;
  NodeConfig opts;
  opts.id = "--opt";
  opts.type = who;
  int k = 0;
  auto add = [&](const std::string& name, const std::string& value, const std::string& shown) {
    SourceLoc loc{"<command line>", 0, ++k, shown};
    YAML::Node v;
    try {
      v = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw Failure{kExitInvalid, shown + ": the value is not YAML: " + e.msg};
    }
    opts.params[name] = ParamValue{v, loc, loc};
  };
  for (auto& [flag, value] : a.legacy) {
    std::string name;
    for (auto& [f, n] : t.flag_aliases)
      if (f == flag) name = n;
    if (name.empty()) {  // a flag of another trainer: ignored with a word, as train did before trainers had options
      log().warn("--{} is not an option of {}'s trainer: ignored (gestureflow inspect {} lists its options)", flag, who, who);
      continue;
    }
    add(name, value, "--" + flag + " " + value);
  }
  for (auto& o : a.options) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw Failure{kExitInvalid, "--opt " + o + ": expected NAME=VALUE"};
    add(o.substr(0, eq), o.substr(eq + 1), "--opt " + o);
  }
  Diagnostics diag;
  check_node_params(opts, schema, diag);
  if (!diag.empty()) {
    std::string m = diag.str();
    while (!m.empty() && m.back() == '\n') m.pop_back();
    throw Failure{kExitInvalid, "trainer options:\n" + m};
  }
  return resolve_params(opts, schema);
}

// Runs fit() with a progress bar per stage; prints its lines. Throws Failure on an error status: exit 1 with `who`
// before the message; for a file trainer (whose errors are about its input file, which they name) exit 2, as is.
TrainReport run_fit(const TrainerSpec& t, TrainContext& ctx, const std::string& who) {
  std::mutex mu;
  std::unique_ptr<Progress> bar;
  std::string stage;
  ctx.progress = [&](const std::string& s, long long done, long long total) {
    std::lock_guard<std::mutex> lk(mu);
    if (!bar || s != stage) {
      if (bar) bar->done();
      bar = std::make_unique<Progress>(s, total);
      stage = s;
    }
    bar->update(done);
  };
  ctx.stop = [] { return StopOnSignal::received() != 0; };
  TrainReport report;
  Status st = t.fit(ctx, report);
  if (bar) bar->done();
  for (auto& l : report.lines) std::cout << l << "\n";
  if (const int sig = StopOnSignal::received()) {
    if (!st.is_ok()) throw Failure{exit_for_signal(sig), "interrupted by " + StopOnSignal::name(sig) + " during training: no model written"};
    throw Failure{exit_for_signal(sig), "interrupted by " + StopOnSignal::name(sig) + " at the end of training" +
                                            (ctx.artifact.empty() ? std::string() : ": the model was written (" + ctx.artifact + ")") +
                                            "; no evaluation, no report"};
  }
  if (!st.is_ok()) {
    if (t.input.empty()) throw Failure{kExitInvalid, st.message()};
    throw Failure{kExitRuntime, who + ": " + st.message()};
  }
  return report;
}

// One frame's outcome: its label, and the packet on the trainer's input or the gesture the node produced.
struct Row {
  std::string source;
  std::optional<std::string> label;
  Packet input;
  std::optional<Gesture> gesture;
};

// Runs `sub` to the end, collecting each frame's label and the packets on `input_stream` / `gesture_stream`.
// A signal stops the pass: Failure with 128 + N, "interrupted by SIGINT while reading WHAT (k of n images): NOTE".
std::map<std::uint64_t, Row> collect(const GraphConfig& sub, const std::string& frame_stream, const std::string& input_stream,
                                     const std::string& gesture_stream, const std::string& what, long long total,
                                     const std::string& interrupted_note) {
  Diagnostics diag;
  auto graph = Graph::create(sub, Registry::global(), diag);
  if (!graph) throw Failure{kExitRuntime, diag.str()};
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
  if (!input_stream.empty())
    graph->observe(input_stream, [&](const Packet& p) {
      std::lock_guard<std::mutex> lk(mu);
      rows[p.seq()].input = p;
      if (gesture_stream.empty()) bar.update(++done);
    });
  if (!gesture_stream.empty())
    graph->observe(gesture_stream, [&](const Packet& p) {
      std::lock_guard<std::mutex> lk(mu);
      rows[p.seq()].gesture = p.get<Gesture>();
      bar.update(++done);
    });
  StopOnSignal::retarget(graph.get());  // Ctrl-C stops this pass (the train command's handler is in place)
  RunResult r = graph->run();
  StopOnSignal::retarget(nullptr);
  bar.done();
  if (const int sig = StopOnSignal::received())
    throw Failure{exit_for_signal(sig), "interrupted by " + StopOnSignal::name(sig) + " while reading " + what + " (" +
                                            std::to_string(done) + (total > 0 ? " of " + std::to_string(total) : std::string()) +
                                            " images)" + (interrupted_note.empty() ? std::string() : ": " + interrupted_note)};
  if (!r.ok) {
    std::string m = r.stop_reason.empty() ? "the pipeline failed" : r.stop_reason;
    for (auto& e : r.errors)
      if (e != r.stop_reason) m += "\n  " + e;
    throw Failure{kExitRuntime, m};
  }
  if (!r.errors.empty()) log().warn("{} frame(s) skipped after node errors (on_error: skip)", r.errors.size());
  return rows;
}

// The trainable node of a pipeline: --node, or the only one.
int pick_trainable(const GraphConfig& cfg, const TrainArgs& a) {
  int ci = -1;
  std::vector<std::string> trainable;
  for (std::size_t i = 0; i < cfg.nodes.size(); ++i) {
    const auto& n = cfg.nodes[i];
    const auto& tr = Registry::global().find(n.type)->spec.trainer;
    if (!tr || (a.node.empty() && tr->input.empty() == a.data.empty())) continue;  // --data picks a file trainer
    trainable.push_back(n.id + " (" + n.type + ")");
    if (a.node.empty() || a.node == n.id) ci = ci == -1 ? static_cast<int>(i) : -2;
  }
  if (trainable.empty())
    throw Failure{kExitInvalid, a.pipeline + ": no trainable node in the pipeline (no node type there declares a trainer; "
                                             "gestureflow plugins marks those that do)"};
  if (ci == -2) throw Failure{kExitInvalid, a.pipeline + ": several trainable nodes (" + join(trainable) + "); choose one with --node ID"};
  if (ci == -1)
    throw Failure{kExitInvalid, a.pipeline + ": --node " + a.node + ": no trainable node with that id (the pipeline has " +
                                    join(trainable) + ")"};
  return ci;
}

// The source upstream of the trainer's input, with the dataset it reads (dataset sources).
struct SourcePart {
  int index = -1;
  std::string frame_stream;
  bool dataset = false;
  Dataset train, test;
  std::string split_desc = "all (no held-out part)";
  bool evaluate = false;
  bool mirrored = false;  // --augment mirror: the train part's frames twice, as read and mirrored
};

// The source node read the held-out part: split test, and no mirrored copies (--augment is for training only).
void to_held_out(NodeConfig& src, const SourcePart& sp) {
  set_param(src, "split", YAML::Node("test"));
  if (sp.mirrored) set_param(src, "mirror", YAML::Node(false));
}

SourcePart plan_source(GraphConfig& cfg, const std::set<int>& up, const std::string& clf_id, const TrainArgs& a) {
  SourcePart s;
  const GraphModel model = GraphModel::build(cfg);
  const auto sources = model.sources(cfg, up);
  if (sources.size() != 1)
    throw Failure{kExitInvalid, a.pipeline + ": the node '" + clf_id + "' must have exactly one source upstream, it has " +
                                    std::to_string(sources.size())};
  s.index = sources[0];
  NodeConfig& src = cfg.nodes[static_cast<std::size_t>(s.index)];
  const NodeSpec& sspec = Registry::global().find(src.type)->spec;
  for (auto& b : src.outputs) {
    const int k = sspec.output_index(b.tag);
    if (k >= 0 && sspec.outputs[static_cast<std::size_t>(k)].type == PortType::Frame) s.frame_stream = b.stream;
  }
  if (s.frame_stream.empty())
    throw Failure{kExitInvalid, a.pipeline + ": source '" + src.id + "' has no Frame output to read labels from"};
  s.dataset = sspec.source_uri && sspec.source_uri->dataset;
  if (!s.dataset && a.augment != "none")
    throw Failure{kExitInvalid, "--augment " + a.augment + ": the source '" + src.id + "' is a " + src.type +
                                    ", not a dataset (use --source dataset:PATH)"};
  if (!s.dataset) {
    if (!a.dataset.empty() || !a.classes.empty() || !a.split.empty())
      throw Failure{kExitInvalid, "--dataset, --classes and --split set a dataset source's params; the source '" + src.id +
                                      "' is a " + src.type + " (use --set " + src.id + ".PARAM=VALUE, or --source dataset:PATH)"};
    return s;
  }
  const std::string path_param = sspec.source_uri->arg_param;
  if (!a.dataset.empty()) set_param(src, path_param, YAML::Node(a.dataset));
  if (!a.classes.empty()) set_param(src, "classes", YAML::Node(split_list(a.classes)));
  std::string split_by = resolve_params(src, sspec).get<std::string>("split_by");
  if (a.split == "person") split_by = "group";
  else if (a.split == "seed") split_by = "seed";
  else if (!a.split.empty() && a.split != "all")
    throw Failure{kExitInvalid, "--split: '" + a.split + "' is not one of person, seed, all"};
  set_param(src, "split_by", YAML::Node(split_by));
  const bool split_all = a.split == "all";
  set_param(src, "split", YAML::Node(split_all ? "all" : "train"));
  if (a.augment == "mirror") {
    if (!sspec.find_param("mirror"))
      throw Failure{kExitInvalid, "--augment mirror: the source '" + src.id + "' (" + src.type + ") has no 'mirror' param"};
    set_param(src, "mirror", YAML::Node(true));  // the train part only: the held-out runs turn it off
    s.mirrored = true;
  } else if (a.augment != "none") {
    throw Failure{kExitInvalid, "--augment: '" + a.augment + "' is not one of none, mirror"};
  }
  Params sp = resolve_params(src, sspec);
  try {
    DatasetOptions o = dataset_options(sp);
    s.train = load_dataset(sp.get<std::string>(path_param), o);
    if (!split_all) {
      o.split = "test";
      s.test = load_dataset(sp.get<std::string>(path_param), o);
    }
  } catch (const DatasetError& e) {
    throw Failure{kExitInvalid, (a.split == "person" ? "--split person: " : "") + std::string(e.what())};
  }
  if (s.train.items.empty()) throw Failure{kExitInvalid, s.train.root + ": the train part is empty"};
  if (!split_all) {
    char b[160];
    std::snprintf(b, sizeof b, "%s (test_fraction %.2f, seed %lld)", split_by == "group" ? "person-disjoint" : "seeded per image",
                  sp.get<double>("test_fraction"), sp.get<long long>("seed"));
    s.split_desc = b;
    s.evaluate = !a.no_evaluate && !s.test.items.empty();
  }
  return s;
}

// Labeled samples of the trainer's input, in frame order; counts the frames without a label or a packet.
std::vector<TrainSample> samples_of(const std::map<std::uint64_t, Row>& rows, std::size_t& unlabeled, std::size_t& lost) {
  std::vector<TrainSample> v;
  for (auto& [seq, r] : rows) {
    if (!r.label) {
      ++unlabeled;
      continue;
    }
    if (r.input.empty()) {
      ++lost;
      continue;
    }
    v.push_back(TrainSample{r.input, *r.label, r.source, seq});
  }
  return v;
}

// The whole pipeline up to the node, with the new artifact, on the held-out part: accuracy and confusion.
json evaluate(const GraphConfig& cfg, const SourcePart& sp, const NodeConfig& clf, const std::string& artifact_param,
              const std::string& artifact, const std::string& input_stream, const std::string& gesture_stream,
              const std::vector<std::string>& classes) {
  GraphConfig ev = cfg;
  to_held_out(ev.nodes[static_cast<std::size_t>(sp.index)], sp);
  int ci = -1;
  for (std::size_t i = 0; i < ev.nodes.size(); ++i)
    if (ev.nodes[i].id == clf.id) ci = static_cast<int>(i);
  set_param(ev.nodes[static_cast<std::size_t>(ci)], artifact_param, YAML::Node(artifact));
  const GraphConfig ev_cfg = subgraph(ev, GraphModel::build(ev).upstream(ci));
  const auto t0 = std::chrono::steady_clock::now();
  auto rows = collect(ev_cfg, sp.frame_stream, input_stream, gesture_stream, "evaluate",
                      static_cast<long long>(sp.test.items.size()), "the model was written (" + artifact + "); no report");
  const double ev_s = seconds_since(t0);
  std::vector<metrics::Prediction> preds;
  std::map<std::string, std::size_t> ev_rej;
  for (auto& [seq, r] : rows) {
    if (!r.label || !r.gesture) continue;
    if (std::find(classes.begin(), classes.end(), *r.label) == classes.end()) continue;
    metrics::Prediction p{*r.label, std::nullopt};
    if (r.gesture->rejected) ++ev_rej[r.gesture->reason];
    else p.predicted = r.gesture->label;
    preds.push_back(p);
  }
  const metrics::Confusion conf = metrics::make_confusion(classes, preds);
  const std::size_t n = conf.total(), correct = conf.correct(), rej = conf.rejected();
  const double acc = n ? static_cast<double>(correct) / static_cast<double>(n) : 0;
  const double acc_acc = n > rej ? static_cast<double>(correct) / static_cast<double>(n - rej) : 0;
  std::cout << "test part: " << n << " images in " << std::fixed << std::setprecision(1) << ev_s << " s: accuracy " << percent(acc)
            << " (rejections as errors), " << percent(acc_acc) << " of accepted; rejected " << percent(n ? double(rej) / n : 0);
  if (rej) {
    std::cout << " (";
    bool first = true;
    for (auto& [k, v] : ev_rej) std::cout << (first ? "" : ", ") << k << " " << v, first = false;
    std::cout << ")";
  }
  std::cout << "\n  class      n  correct  rejected  accuracy\n";
  json jc = json::object();
  const std::size_t rejcol = conf.columns.size();
  for (std::size_t c = 0; c < conf.rows.size(); ++c) {
    const std::size_t nc = conf.row_total(c), ok = conf.counts[c][c], rc = conf.counts[c][rejcol];
    const double ac = nc ? static_cast<double>(ok) / static_cast<double>(nc) : 0;
    char b[160];
    std::snprintf(b, sizeof b, "  %-8s %4zu  %7zu  %8zu  %8s\n", conf.rows[c].c_str(), nc, ok, rc, percent(ac).c_str());
    std::cout << b;
    jc[conf.rows[c]] = {{"n", nc}, {"correct", ok}, {"rejected", rc}, {"accuracy", ac}};
  }
  std::cout << "  confusion (rows: truth; columns: predicted, then rejected)\n         ";
  char b[32];
  for (auto& l : conf.columns) std::snprintf(b, sizeof b, "%5s", l.substr(0, 5).c_str()), std::cout << b;
  std::cout << "  rej\n";
  for (std::size_t c = 0; c < conf.rows.size(); ++c) {
    std::snprintf(b, sizeof b, "  %-6s ", conf.rows[c].substr(0, 6).c_str());
    std::cout << b;
    for (std::size_t j = 0; j <= rejcol; ++j) std::snprintf(b, sizeof b, "%5zu", conf.counts[c][j]), std::cout << b;
    std::cout << "\n";
  }
  return {{"images", n},
          {"accuracy", acc},
          {"accepted_accuracy", acc_acc},
          {"rejected", n ? double(rej) / n : 0},
          {"rejected_by_reason", ev_rej},
          {"per_class", jc},
          {"confusion", {{"labels", conf.rows}, {"columns", conf.columns}, {"rows_truth_columns_predicted_then_rejected", conf.counts}}},
          {"seconds", ev_s}};
}

void write_report(const std::string& path, const json& rep) {
  if (path.empty()) return;
  std::ofstream f(path);
  f << rep.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
  if (!f.flush()) throw Failure{kExitRuntime, path + ": cannot write the report"};
}

// A file trainer: fit() reads the --data files (with or without a pipeline around the node).
int train_files(const NodeSpec& spec, const Params* node_params, const std::string& artifact, const TrainArgs& a,
                YAML::Node provenance) {
  const TrainerSpec& t = *spec.trainer;
  if (a.data.empty())
    throw Failure{kExitInvalid, spec.type + "'s trainer reads files: give --data FILE (" + t.data_doc + ")"};
  if (artifact.empty() && !t.artifact_optional) throw Failure{kExitInvalid, spec.type + "'s trainer needs --out FILE"};
  const Params opts = trainer_options(t, a, spec.type);
  TrainData data;
  data.files = a.data;
  TrainContext ctx;
  ctx.data = &data;
  ctx.options = &opts;
  Params empty;
  ctx.node_params = node_params ? node_params : &empty;
  ctx.artifact = artifact;
  ctx.provenance = provenance;
  ctx.jobs = a.jobs;
  const TrainReport r = run_fit(t, ctx, spec.type);
  json rep;
  rep["type"] = spec.type;
  rep["data"] = a.data;
  if (!artifact.empty()) rep["model"] = artifact;
  for (auto it = r.figures.begin(); it != r.figures.end(); ++it) rep[it->first.Scalar()] = to_json(it->second);
  write_report(a.report, rep);
  return kExitOk;
}

int run_train(const TrainArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  // Ctrl-C / SIGTERM: the pass under way stops, a trainer that polls TrainContext::stop stops, and the command
  // exits 128 + N saying what was and was not written (a second Ctrl-C kills).
  StopOnSignal on_signal(nullptr);
  if (a.pipeline.empty()) {  // `train --type T --data F` (or a trainer's alias command)
    const NodeTypeInfo* info = Registry::global().find(a.type);
    if (!info)
      throw Failure{kExitInvalid, a.type.empty() ? std::string("give a pipeline, or --type TYPE --data FILE")
                                                 : "unknown node type '" + a.type + "'" + did_you_mean(a.type, Registry::global().types())};
    if (!info->spec.trainer) throw Failure{kExitInvalid, a.type + " has no trainer"};
    if (!info->spec.trainer->input.empty())
      throw Failure{kExitInvalid, a.type + "'s trainer learns from its " + info->spec.trainer->input +
                                      " packets: give a pipeline that feeds it"};
    YAML::Node prov;
    prov["type"] = a.type;
    return train_files(info->spec, nullptr, a.out, a, prov);
  }
  GraphConfig cfg;
  if (!prepare(a.pipeline, a.sets, cfg, a.source)) return kExitInvalid;
  const int ci = pick_trainable(cfg, a);
  const NodeConfig clf = cfg.nodes[static_cast<std::size_t>(ci)];
  const NodeSpec& spec = Registry::global().find(clf.type)->spec;
  const TrainerSpec& t = *spec.trainer;
  const Params clf_params = resolve_params(clf, spec);
  const std::string out = !a.out.empty() ? a.out
                          : clf_params.has(t.artifact_param) ? clf_params.get<std::string>(t.artifact_param)
                                                             : std::string();
  YAML::Node prov;
  prov["pipeline"] = a.pipeline;
  prov["node"] = clf.id;
  if (t.input.empty()) return train_files(spec, &clf_params, out, a, prov);

  const PortBinding* in = find_binding(clf.inputs, t.input);
  if (!in) throw Failure{kExitInvalid, a.pipeline + ": node '" + clf.id + "': its trainer reads input '" + t.input + "', which is not connected"};
  const std::string input_stream = in->stream;
  std::string gesture_stream;
  for (auto& b : clf.outputs) {
    const int k = spec.output_index(b.tag);
    if (k >= 0 && spec.outputs[static_cast<std::size_t>(k)].type == PortType::Gesture) gesture_stream = b.stream;
  }
  const GraphModel model = GraphModel::build(cfg);
  const std::set<int> feat_nodes = model.upstream(model.producer_of(input_stream));
  SourcePart sp = plan_source(cfg, feat_nodes, clf.id, a);
  const NodeConfig& src = cfg.nodes[static_cast<std::size_t>(sp.index)];
  const Params opts = trainer_options(t, a, clf.type);  // before any work: a bad option costs nothing
  if (out.empty()) throw Failure{kExitInvalid, "node '" + clf.id + "' has no '" + t.artifact_param + "' to write: give --out FILE"};

  std::cout << "train: " << a.pipeline << ", node " << clf.id << " (" << clf.type << "), " << t.input << " from '"
            << input_stream << "'\n";
  if (sp.dataset)
    std::cout << "dataset: " << sp.train.root << ", classes " << join(sp.train.labels) << ", split " << sp.split_desc << "\n"
              << "  train part: " << sp.train.items.size() << " images"
              << (sp.train.groups ? " of " + std::to_string(sp.train.groups) + " persons" : std::string())
              << (sp.mirrored ? ", each also mirrored (--augment mirror)" : "")
              << (sp.evaluate ? ", test part: " + std::to_string(sp.test.items.size()) + " images" +
                                    (sp.test.groups ? " of " + std::to_string(sp.test.groups) + " persons" : std::string())
                              : std::string())
              << "\n";
  json rep;
  rep["pipeline"] = a.pipeline;
  rep["node"] = clf.id;
  rep["type"] = clf.type;
  rep["dataset"] = sp.dataset ? sp.train.root : src.id;
  rep["split"] = sp.split_desc;
  rep["augment"] = a.augment;

  // 1. The trainer's input packets on the train part (the held-out part's only if the trainer asks for them).
  const auto t_feat = std::chrono::steady_clock::now();
  const GraphConfig feat_cfg = subgraph(cfg, feat_nodes);
  auto rows = collect(feat_cfg, sp.frame_stream, input_stream, "", t.input,
                      sp.dataset ? static_cast<long long>(sp.train.items.size()) * (sp.mirrored ? 2 : 1) : 0, "no model written");
  const double feat_s = seconds_since(t_feat);
  TrainData data;
  std::size_t unlabeled = 0, lost = 0;
  data.samples = samples_of(rows, unlabeled, lost);
  if (rows.size() == unlabeled && !rows.empty())
    throw Failure{kExitRuntime, "the source '" + src.id + "' gives no labels: training needs labeled frames"};
  if (sp.dataset) {
    data.classes = sp.train.labels;
  } else {
    std::set<std::string> seen;
    for (auto& s : data.samples) seen.insert(s.label);
    data.classes.assign(seen.begin(), seen.end());
  }
  std::optional<std::vector<TrainSample>> held_out;
  if (sp.evaluate)
    data.held_out = [&]() -> const std::vector<TrainSample>& {
      if (!held_out) {
        GraphConfig held = feat_cfg;
        for (auto& n : held.nodes)
          if (n.id == src.id) to_held_out(n, sp);
        std::size_t u = 0, l = 0;
        held_out = samples_of(collect(held, sp.frame_stream, input_stream, "", t.input + " (held out)",
                                      static_cast<long long>(sp.test.items.size()), ""),
                              u, l);
      }
      return *held_out;
    };
  std::cout << t.input << ": " << rows.size() << " images in " << std::fixed << std::setprecision(1) << feat_s << " s, "
            << data.samples.size() << " labeled samples";
  if (unlabeled) std::cout << ", unlabeled " << unlabeled;
  if (lost) std::cout << ", lost before the node " << lost;
  std::cout << "\n";

  // 2. Fit (the plugin's code).
  prov["dataset"] = sp.dataset ? sp.train.root : src.id;
  prov["split"] = sp.split_desc;
  prov["images"] = rows.size();
  TrainContext ctx;
  ctx.data = &data;
  ctx.options = &opts;
  ctx.node_params = &clf_params;
  ctx.artifact = out;
  ctx.provenance = prov;
  ctx.jobs = a.jobs;
  const TrainReport r = run_fit(t, ctx, "node '" + clf.id + "' (" + clf.type + ")");
  rep["train"] = {{"images", rows.size()}, {"samples", data.samples.size()}, {"unlabeled", unlabeled}, {"features_seconds", feat_s}};
  for (auto it = r.figures.begin(); it != r.figures.end(); ++it) {
    const std::string k = it->first.Scalar();
    json v = to_json(it->second);
    if (k == "train" && v.is_object())
      for (auto& [kk, vv] : v.items()) rep["train"][kk] = vv;
    else
      rep[k] = v;
  }
  rep["classes"] = data.classes;
  rep["model"] = out;

  // 3. The pipeline with the real node reading the new artifact, on the held-out part.
  if (sp.evaluate && !gesture_stream.empty())
    rep["test"] = evaluate(cfg, sp, clf, t.artifact_param, out, input_stream, gesture_stream, data.classes);
  else if (!sp.evaluate)
    std::cout << "no held-out part to evaluate on" << (a.no_evaluate ? " (--no-evaluate)" : "") << "\n";
  const double total_s = seconds_since(t_start);
  rep["seconds"] = total_s;
  std::cout << "done in " << std::fixed << std::setprecision(1) << total_s << " s\n";
  write_report(a.report, rep);
  return kExitOk;
}

// Every flag some registered trainer declares, once: flag -> (trainer types, option name).
std::map<std::string, std::vector<std::string>> trainer_flags() {
  std::map<std::string, std::vector<std::string>> flags;
  for (auto& type : Registry::global().types()) {
    const NodeSpec& s = Registry::global().find(type)->spec;
    if (!s.trainer) continue;
    for (auto& [flag, opt] : s.trainer->flag_aliases) flags[flag].push_back(type + "." + opt);
  }
  return flags;
}

}  // namespace

int train(const TrainArgs& a) {
  return guarded([&] { return run_train(a); });
}

std::function<std::function<int()>()> add_train_commands(CLI::App& app, bool plugin_flags) {
  auto a = std::make_shared<TrainArgs>();
  auto* c = app.add_subcommand("train", "Train a pipeline's trainable node (any node type that declares a trainer)");
  c->footer(
      "A node learns from the packets on its trainer's input port: train runs the pipeline up to the node on every\n"
      "labeled frame of the dataset's train part, the node's plugin fits and writes the artifact (e.g. a model file),\n"
      "then the whole pipeline with the new artifact runs on the held-out part and its accuracy is printed.\n"
      "--dataset/--classes/--split set a dataset source's params; --opt NAME=VALUE sets a trainer option\n"
      "(gestureflow inspect TYPE lists them). A file trainer (e.g. a skin model from a pixel table) reads --data.\n"
      "Examples:\n"
      "  gestureflow train pipelines/p1_svm.yaml --dataset ../shared/data/sign-language-digits/Dataset \\\n"
      "      --classes 0,1,2,3,4,5 --split person --opt grid=coarse --out out/models/p1_svm.model\n"
      "  gestureflow train --type TYPE --data FILE --out skin.model   (a file trainer; gestureflow plugins marks them)\n"
      "See docs/models.md.");
  c->add_option("pipeline", a->pipeline, "pipeline YAML file with a trainable node");
  c->add_option("--type", a->type, "without a pipeline: the node type whose file trainer to run (with --data)");
  c->add_option("--data", a->data, "a file trainer's input file (repeatable)");
  c->add_option("--dataset", a->dataset, "dataset folder or manifest (sets the source's path)");
  c->add_option("--source", a->source,
                "swap the pipeline's frame source first, as run --source (e.g. dataset:DIR for a pipeline built on a live "
                "source); then --dataset/--classes/--split apply to it");
  c->add_option("--classes", a->classes, "dataset labels to use, comma-separated (sets the source's classes)");
  c->add_option("--split", a->split, "person (person-disjoint), seed (per image) or all (no held-out part); default: the source's split_by");
  c->add_option("--out", a->out, "artifact to write (default: the node's artifact param, e.g. model)");
  c->add_option("--node", a->node, "the node's id, when the pipeline has several trainable nodes");
  c->add_option("--set", a->sets, "override a param: node.param=value (repeatable)")->allow_extra_args(false);
  c->add_option("--opt", a->options, "a trainer option: NAME=VALUE (repeatable)")->allow_extra_args(false);
  c->add_option("--report", a->report, "write every figure as JSON to this file");
  c->add_flag("--no-evaluate", a->no_evaluate, "do not run the held-out part");
  c->add_option("--augment", a->augment,
                "mirror: the train part is also read mirrored left to right (twice the samples; the dataset source's "
                "mirror param); none (default)")
      ->check(CLI::IsMember({"none", "mirror"}));
  c->add_option("--jobs", a->jobs, "threads the trainer may use (0 = every core)")->default_val(0)->check(CLI::Range(0, 256));
  // The trainers' own flags (e.g. --folds of the SVM's), kept as aliases of --opt.
  for (auto& [flag, owners] : plugin_flags ? trainer_flags() : std::map<std::string, std::vector<std::string>>{}) {
    auto* o = c->add_option_function<std::string>("--" + flag, [a, f = flag](const std::string& v) { a->legacy[f] = v; },
                                                  "alias of --opt for " + join(owners));
    o->allow_extra_args(false);
  }
  // Trainers' command aliases: `gestureflow fit-skin TABLE` = `train --type T --data TABLE`.
  struct Alias {
    CLI::App* cmd;
    std::string type;
    std::shared_ptr<TrainArgs> args;
  };
  auto aliases = std::make_shared<std::vector<Alias>>();
  for (auto& type : plugin_flags ? Registry::global().types() : std::vector<std::string>{}) {
    const NodeSpec& s = Registry::global().find(type)->spec;
    if (!s.trainer) continue;
    for (auto& name : s.trainer->command_aliases) {
      bool taken = false;
      for (auto* sub : app.get_subcommands([](CLI::App*) { return true; })) taken = taken || sub->get_name() == name;
      if (taken) continue;
      auto args = std::make_shared<TrainArgs>();
      args->type = type;
      std::string what = s.trainer->doc.substr(0, s.trainer->doc.find_first_of(".;"));  // its first clause
      if (!what.empty()) what[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(what[0])));
      auto* ac = app.add_subcommand(name, type + "'s trainer on a file" + (what.empty() ? "" : ": " + what));
      ac->footer(s.trainer->doc + "\nFILE: " + s.trainer->data_doc + ".\nSame as: gestureflow train --type " + type +
                 " --data FILE [--out F].");
      ac->add_option("file", args->data, "input file")->required();
      ac->add_option("--out", args->out, "also write the artifact here");
      ac->add_option("--opt", args->options, "a trainer option: NAME=VALUE (repeatable)")->allow_extra_args(false);
      aliases->push_back({ac, type, args});
    }
  }
  return [a, c, aliases]() -> std::function<int()> {
    if (*c) return [a] { return train(*a); };
    for (auto& al : *aliases)
      if (*al.cmd) return [args = al.args] { return train(*args); };
    return nullptr;
  };
}

}  // namespace gf::cli
