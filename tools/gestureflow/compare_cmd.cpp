// gestureflow compare — several pipelines on one recorded dataset, in one process, from one source (fan-out):
// accuracy, rejections, per-class figures, confusion, macro-F1 with a bootstrap interval, latency, segmentation
// and McNemar's test between every pair; a terminal table, --json, --html, --results. See docs/compare.md.
#include "compare_cmd.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "gf/dataset.hpp"
#include "gf/text.hpp"
#include "gf/files.hpp"
#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "gf/media.hpp"
#include "gf/metrics.hpp"
#include "gf/results.hpp"
#include "gf/graph_model.hpp"
#include "overlay_draw.hpp"
#include "prepare.hpp"
#include "progress.hpp"
#include "train_cmd.hpp"

namespace gf::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
constexpr int kOk = kExitOk, kRuntime = kExitRuntime, kInvalid = kExitInvalid;
const char* const kSourceId = "source";
const char* const kFrames = "frames";

struct CompareArgs {
  std::vector<std::string> inputs, sets;
  std::string dataset, classes, labels_map, train_split, json_out, html_out, overlays, results_out;
  std::string models = "out/compare/models", grid = "full", augment = "none";
  int bootstrap = 1000, gallery = 3, gallery_memory = 128, threads = -1, in_flight = 1;
  unsigned seed = 1;
  bool retrain = false;
};

struct FailedFrame {
  std::uint64_t frame = 0;
  std::string source, node, message;
};

constexpr int kThumbWidth = 320;  // the gallery's thumbnails, inline in the page

struct Worst {
  ResultRecord rec;
  double rank = 0;
  std::string jpeg, thumb, file;  // the overlay (full size, JPEG), its thumbnail (JPEG), the --overlays file
  std::uint64_t tie = 0;    // spreads equal ranks over the data (rule pipelines all answer with score 1)
  std::string row;          // in the gallery: the truth class, or "rejected"
  std::size_t of = 0;       // frames like it: the same truth and answer (or reason)
};

// The gallery's candidates: per kind of mistake (truth and answer, or reason and truth for a rejection) how many
// there were and the worst few, drawn as they come (bounded: at most --gallery per kind).
struct Bucket {
  std::size_t count = 0;
  std::vector<Worst> best;
};
using Buckets = std::map<std::pair<std::string, std::string>, Bucket>;

struct Model {
  std::string node, type, path, provenance, trained_on;
};

// One pipeline being compared: from a YAML file (run here) or from a results file (records only).
struct Entry {
  std::string name, file;
  bool live = false;
  std::vector<std::string> sets;  // the --set overrides that apply to it
  GraphConfig cfg;
  int src = -1, clf = -1;
  std::string frame_stream, gesture_stream, mask_stream, regions_stream, features_stream;
  std::set<int> nodes;
  std::vector<Model> models;
  std::vector<ResultRecord> records;
  std::vector<FailedFrame> failed;
  Buckets buckets;
};


bool is_results_file(const std::string& p) {
  const std::string e = lower_ext(p);
  if (e == ".jsonl" || e == ".json") return true;
  if (e == ".yaml" || e == ".yml") return false;
  std::ifstream in(p);
  char c = 0;
  while (in.get(c) && std::isspace(static_cast<unsigned char>(c))) {
  }
  return c == '{';
}

std::string flow(const YAML::Node& v) {
  YAML::Emitter e;
  e << YAML::Flow << v;
  return e.c_str();
}

PortType out_type(const NodeConfig& n, const std::string& tag) {
  const NodeSpec& s = Registry::global().find(n.type)->spec;
  return s.outputs[static_cast<std::size_t>(s.output_index(tag))].type;
}

// The streams and nodes of a pipeline that compare runs: everything upstream of its gesture (and mask).
void analyse(Entry& e) {
  const GraphConfig& cfg = e.cfg;
  const std::string& f = e.file;
  const NodeConfig* writer = nullptr;
  for (auto& n : cfg.nodes)  // a results sink's Gesture input is the pipeline's answer
    if (Registry::global().find(n.type)->spec.results_sink && find_binding(n.inputs, "GESTURE")) writer = writer ? writer : &n;
  std::vector<std::string> gestures;
  for (auto& n : cfg.nodes)
    for (auto& b : n.outputs)
      if (out_type(n, b.tag) == PortType::Gesture) gestures.push_back(b.stream);
  if (writer) {
    e.gesture_stream = find_binding(writer->inputs, "GESTURE")->stream;
    if (auto* m = find_binding(writer->inputs, "MASK")) e.mask_stream = m->stream;
  } else if (gestures.size() == 1) {
    e.gesture_stream = gestures[0];
  } else {
    throw Failure{kInvalid, f + ": " + (gestures.empty() ? std::string("no node produces a gesture")
                                                         : "several gesture streams (" + join(gestures) +
                                                               "); add a results sink (a node that records results) on the one to compare")};
  }
  const GraphModel model = GraphModel::build(cfg);
  e.clf = model.producer_of(e.gesture_stream);
  std::set<int> up = model.upstream(e.clf);
  const auto& order = model.order;
  if (e.mask_stream.empty())
    for (int i : order) {
      if (!up.count(i)) continue;
      for (auto& b : cfg.nodes[static_cast<std::size_t>(i)].outputs)
        if (e.mask_stream.empty() && out_type(cfg.nodes[static_cast<std::size_t>(i)], b.tag) == PortType::Mask)
          e.mask_stream = b.stream;
    }
  if (!e.mask_stream.empty())
    for (int i : model.upstream(model.producer_of(e.mask_stream))) up.insert(i);
  for (int i : order) {
    if (!up.count(i)) continue;
    for (auto& b : cfg.nodes[static_cast<std::size_t>(i)].outputs)
      if (e.regions_stream.empty() && out_type(cfg.nodes[static_cast<std::size_t>(i)], b.tag) == PortType::HandRegions)
        e.regions_stream = b.stream;
  }
  const NodeConfig& clf = cfg.nodes[static_cast<std::size_t>(e.clf)];
  const NodeSpec& cs = Registry::global().find(clf.type)->spec;
  for (auto& b : clf.inputs)
    for (auto& p : cs.inputs)
      if (p.tag == b.tag && p.type == PortType::Features && e.features_stream.empty()) e.features_stream = b.stream;
  const std::vector<int> sources = model.sources(cfg, up);
  if (sources.size() != 1)
    throw Failure{kInvalid, f + ": the gesture '" + e.gesture_stream + "' must come from exactly one frame source, it has " +
                                std::to_string(sources.size())};
  e.src = sources[0];
  for (auto& b : cfg.nodes[static_cast<std::size_t>(e.src)].outputs)
    if (out_type(cfg.nodes[static_cast<std::size_t>(e.src)], b.tag) == PortType::Frame) e.frame_stream = b.stream;
  if (e.frame_stream.empty())
    throw Failure{kInvalid, f + ": source '" + cfg.nodes[static_cast<std::size_t>(e.src)].id + "' has no Frame output"};
  up.erase(e.src);
  e.nodes = up;
}

// The one source every pipeline reads: --dataset (a folder or manifest, a video, a bag) or the first pipeline's.
struct SourcePlan {
  NodeConfig node;
  std::string path, kind, part = "every frame";
  Dataset ds;  // folder datasets: what the source will read
  bool folder = false;
  std::map<std::string, std::string> post_aliases;  // videos and bags: --labels-map applied here
  std::vector<std::string> post_classes;
};

SourcePlan plan_source(const CompareArgs& a, const Entry* first) {
  SourcePlan s;
  std::string kind;  // the source type that opens --dataset (by the extensions and folders sources declare)
  if (!a.dataset.empty()) {
    std::error_code ec;
    if (!fs::exists(a.dataset, ec)) throw Failure{kInvalid, "--dataset " + a.dataset + ": no such file or folder"};
    std::string arg, why;
    const NodeTypeInfo* info = source_for(a.dataset, arg, why);
    if (!info) throw Failure{kInvalid, "--dataset " + a.dataset + ": no loaded source plugin opens it (" + why + ")"};
    kind = info->spec.type;
  }
  if (first && (kind.empty() || first->cfg.nodes[static_cast<std::size_t>(first->src)].type == kind)) {
    s.node = first->cfg.nodes[static_cast<std::size_t>(first->src)];
  } else if (!kind.empty()) {
    s.node.type = kind;
  } else {
    throw Failure{kInvalid, "give --dataset, or a pipeline whose source compare can use"};
  }
  s.node.id = kSourceId;
  s.node.inputs.clear();
  const NodeSpec& sspec = Registry::global().find(s.node.type)->spec;
  s.node.outputs.clear();  // its Frame output, and only that, is the shared `frames` stream
  for (auto& port : sspec.outputs)
    if (port.type == PortType::Frame && s.node.outputs.empty()) s.node.outputs = {PortBinding{port.tag, kFrames, {}, {}}};
  s.node.on_error = ErrorPolicy::Stop;
  s.folder = sspec.source_uri && sspec.source_uri->dataset;
  const std::string path_param = sspec.source_uri ? sspec.source_uri->arg_param : "path";
  if (!a.dataset.empty()) set_param(s.node, path_param, YAML::Node(a.dataset));
  if (s.folder) {
    if (!a.classes.empty()) set_param(s.node, "classes", YAML::Node(split_list(a.classes)));
    if (!a.labels_map.empty()) set_param(s.node, "aliases", YAML::Node(split_list(a.labels_map)));
    if (a.train_split == "person" || a.train_split == "seed") {
      set_param(s.node, "split_by", YAML::Node(a.train_split == "person" ? "group" : "seed"));
      set_param(s.node, "split", YAML::Node("test"));
    } else if (a.train_split == "all") {
      set_param(s.node, "split", YAML::Node("all"));
    }
  } else {
    if (!a.train_split.empty() && a.train_split != "all")
      throw Failure{kInvalid, "--train-split " + a.train_split + ": only a dataset folder or manifest can be split (the source is a " +
                                  s.node.type + ")"};
    if (!a.classes.empty()) s.post_classes = split_list(a.classes);
    try {
      if (!a.labels_map.empty()) s.post_aliases = parse_aliases(a.labels_map);
    } catch (const DatasetError& e) {
      throw Failure{kInvalid, std::string("--labels-map: ") + e.what()};
    }
  }
  for (auto& kv : a.sets)  // --set source.PARAM=VALUE: the compare source itself
    if (kv.rfind("source.", 0) == 0 && kv.find('=') != std::string::npos) {
      const auto eq = kv.find('=');
      try {
        set_param(s.node, kv.substr(7, eq - 7), YAML::Load(kv.substr(eq + 1)));
      } catch (const YAML::Exception& e) {
        throw Failure{kInvalid, "--set " + kv + ": the value is not YAML: " + e.msg};
      }
    }
  const NodeSpec& spec = Registry::global().find(s.node.type)->spec;
  Diagnostics diag;
  check_node_params(s.node, spec, diag);
  if (!diag.empty()) {  // the source has no file: drop the empty location of each line
    std::string d = "\n" + diag.str();
    for (std::size_t i = 0; (i = d.find("\n: ", i)) != std::string::npos;) d.replace(i, 3, "\n  ");
    while (!d.empty() && d.back() == '\n') d.pop_back();
    throw Failure{kInvalid, "the compare source (--dataset, --classes, --labels-map, --set source.*):" + d};
  }
  const Params p = resolve_params(s.node, spec);
  s.path = p.has(path_param) ? p.get<std::string>(path_param) : s.node.type;
  s.kind = s.node.type;
  if (s.folder) {
    try {
      DatasetOptions o = dataset_options(p);
      s.ds = load_dataset(s.path, o);
      if (o.split != "all") {
        char b[200];
        std::snprintf(b, sizeof b, "%s part (%s, test_fraction %.2f, seed %llu)", o.split.c_str(),
                      o.split_by == "group" ? "person-disjoint" : "seeded per image", o.test_fraction,
                      static_cast<unsigned long long>(o.seed));
        s.part = b;
      }
    } catch (const DatasetError& e) {
      throw Failure{kInvalid, std::string(e.what())};
    }
    if (s.ds.items.empty()) throw Failure{kInvalid, s.path + ": no images in its " + s.part};
    for (auto& l : s.ds.labels)
      if (!s.ds.per_label.count(l) || s.ds.per_label.at(l) == 0)
        throw Failure{kInvalid, s.path + ": class '" + l + "' has no images in its " + s.part};
  } else if (p.has(path_param)) {
    std::error_code ec;
    if (!fs::exists(s.path, ec)) throw Failure{kInvalid, s.path + ": no such file (the compare source's path)"};
  }
  return s;
}

// What an artifact file says it was trained on (its `training:` map), or "".
std::string trained_on(const std::string& path) {
  try {
    YAML::Node n = YAML::LoadFile(path);
    if (!n.IsMap() || !n["training"] || !n["training"].IsMap()) return "";
    auto str = [&](const char* k) { return n["training"][k] ? n["training"][k].as<std::string>() : std::string("?"); };
    return str("dataset") + ", split " + str("split");
  } catch (const std::exception&) {
    return "";
  }
}

// Trains (or finds) the artifact of every trainable node (a node type that declares a trainer) of a pipeline.
void provide_models(Entry& e, const CompareArgs& a, const SourcePlan& sp) {
  for (int i : e.nodes) {
    NodeConfig& n = e.cfg.nodes[static_cast<std::size_t>(i)];
    const NodeSpec& spec = Registry::global().find(n.type)->spec;
    if (!spec.trainer || spec.trainer->input.empty()) continue;  // file trainers need their own data
    const std::string& artifact = spec.trainer->artifact_param;
    const Params np = resolve_params(n, spec);
    Model m{n.id, n.type, np.has(artifact) ? np.get<std::string>(artifact) : "", "given", ""};
    std::error_code ec;
    if (!a.retrain && !m.path.empty() && fs::exists(m.path, ec)) {
      m.trained_on = trained_on(m.path);
      e.models.push_back(m);
      continue;
    }
    const Params p = resolve_params(sp.node, Registry::global().find(sp.node.type)->spec);
    if (!sp.folder || p.get<std::string>("split") != "test")
      throw Failure{kInvalid, e.file + ": node '" + n.id + "' needs a " + artifact + " and " +
                                  (a.retrain ? std::string("--retrain was given") : (m.path.empty() ? "none is set" : m.path + " does not exist")) +
                                  "; give one (--set " + e.name + ":" + n.id + "." + artifact + "=FILE) or compare on a dataset "
                                  "folder or manifest with --train-split person|seed to train it on the train part"};
    TrainArgs t;
    t.pipeline = e.file;
    t.node = n.id;
    fs::create_directories(a.models, ec);
    t.out = (fs::path(a.models) / (e.name + "." + n.id + ".model")).string();
    t.no_evaluate = true;
    t.augment = a.augment;
    for (auto& [flag, opt] : spec.trainer->flag_aliases)
      if (flag == "grid") t.legacy["grid"] = a.grid;  // compare's --grid, for the trainers that take one
    t.split = p.get<std::string>("split_by") == "group" ? "person" : "seed";
    const NodeConfig& own = e.cfg.nodes[static_cast<std::size_t>(e.src)];
    const NodeSpec& own_spec = Registry::global().find(own.type)->spec;
    if (!(own_spec.source_uri && own_spec.source_uri->dataset)) t.source = "dataset:" + sp.path;
    t.sets = e.sets;
    for (auto& [k, v] : sp.node.params)  // the compare source's dataset, classes, aliases and split parameters
      if (k != "split" && k != "split_by") t.sets.push_back(own.id + "." + k + "=" + flow(v.value));
    std::cout << "compare: training " << e.name << ":" << n.id << " (" << n.type << ") on the train part -> " << t.out << "\n";
    const int rc = train(t);
    if (rc != 0) throw Failure{rc, e.file + ": training node '" + n.id + "' failed (above)"};
    std::cout << "\n";
    m.path = t.out;
    m.provenance = "trained";
    m.trained_on = "the train part of " + sp.path + " (the same split)" + (a.augment == "mirror" ? ", each image also mirrored" : "");
    set_param(n, artifact, YAML::Node(m.path));
    e.models.push_back(m);
  }
}

// Everyone's nodes behind one source.
GraphConfig merge(const SourcePlan& sp, const std::vector<Entry*>& live, int threads) {
  GraphConfig g;
  g.name = "compare";
  g.file = "compare";
  g.threads = threads;
  g.nodes.push_back(sp.node);
  auto block = [&](const std::string& s) {
    StreamConfig sc;
    sc.name = s;
    sc.policy = QueuePolicy::Block;
    g.streams.push_back(sc);
  };
  block(kFrames);
  for (Entry* e : live) {  // each pipeline under its name, as `include: {as: NAME}` does, reading the shared frames
    GraphConfig part = subgraph(e->cfg, e->nodes);
    part.streams.clear();
    apply_namespace(part, e->name, {e->frame_stream});  // its own streams under its name, even one named `frames`
    for (auto& n : part.nodes)
      for (auto& b : n.inputs)
        if (b.stream == e->frame_stream) b.stream = kFrames;
    std::set<std::string> streams;
    for (auto& n : part.nodes) {
      n.on_error = ErrorPolicy::Skip;  // a failing frame of one pipeline costs the others nothing
      for (auto* v : {&n.inputs, &n.outputs})
        for (auto& b : *v)
          if (b.stream != kFrames) streams.insert(b.stream);
      g.nodes.push_back(n);
    }
    for (auto& s : streams) block(s);
  }
  return g;
}

double rank_of(const ResultRecord& r) { return r.rejected ? 0.5 * r.score : 1.0 + r.score; }
bool worse(const Worst& x, const Worst& y) {
  if (x.rank != y.rank) return x.rank > y.rank;
  if (x.tie != y.tie) return x.tie > y.tie;
  return x.rec.frame < y.rec.frame;
}
// A fixed scramble of the frame number (splitmix64): among equal ranks, the frames shown are spread over the data
// rather than the first ones in file order, and the same for the same data.
std::uint64_t tie_of(std::uint64_t frame) {
  std::uint64_t z = frame + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::string truth_of(const ResultRecord& r) { return r.truth.value_or(""); }
bool correct(const ResultRecord& r) { return r.truth && !r.rejected && r.gesture && *r.gesture == *r.truth; }
bool rejection(const ResultRecord& r) { return r.rejected || !r.gesture; }
std::string reason_of(const ResultRecord& r) { return r.rejected ? (r.reason.empty() ? "rejected" : r.reason) : "no_gesture"; }
// The kind of mistake a wrong record is: (truth, answer) or, for a rejection, ("rejected:" reason, truth).
std::pair<std::string, std::string> bucket_of(const ResultRecord& r) {
  if (rejection(r)) return {"rejected:" + reason_of(r), truth_of(r)};
  return {truth_of(r), *r.gesture};
}
// Counts a wrong record; true when it is among the worst `keep` of its kind so far (then it should be drawn).
bool admits(Buckets& b, const Worst& w, int keep) {
  Bucket& k = b[bucket_of(w.rec)];
  ++k.count;
  return keep > 0 && (static_cast<int>(k.best.size()) < keep || worse(w, k.best.back()));
}
void insert(Buckets& b, Worst w, int keep) {
  auto& v = b[bucket_of(w.rec)].best;
  v.insert(std::upper_bound(v.begin(), v.end(), w, worse), std::move(w));
  if (static_cast<int>(v.size()) > keep) v.pop_back();
}

// One picture of the gallery: its kind of mistake, its place in that kind's worst few, and its row.
struct Pick {
  const Bucket* kind;
  std::size_t i;
  std::string row;
};
// What the gallery shows, in the page's order: per truth class (in `classes` order) up to n of its wrong answers, the
// most frequent kinds of mistake first (one of each kind in turn, the worst of each first); then per rejection reason
// up to n rejected frames, one truth class after the other.
std::vector<Pick> gallery_picks(const Buckets& b, const std::vector<std::string>& classes, int n) {
  std::vector<Pick> out;
  auto round_robin = [&](std::vector<const Bucket*> ks, const std::string& row) {
    std::stable_sort(ks.begin(), ks.end(), [](auto* x, auto* y) { return x->count > y->count; });
    int taken = 0;
    for (std::size_t i = 0; taken < n; ++i) {
      bool any = false;
      for (auto* k : ks)
        if (i < k->best.size() && taken < n) {
          out.push_back({k, i, row});
          ++taken;
          any = true;
        }
      if (!any) break;
    }
  };
  std::vector<std::string> rows = classes;
  for (auto& [key, k] : b)
    if (key.first.rfind("rejected:", 0) != 0 && std::find(rows.begin(), rows.end(), key.first) == rows.end()) rows.push_back(key.first);
  for (auto& row : rows) {
    std::vector<const Bucket*> ks;
    for (auto& [key, k] : b)
      if (key.first == row) ks.push_back(&k);
    round_robin(ks, row);
  }
  std::vector<std::string> reasons;
  for (auto& [key, k] : b)
    if (key.first.rfind("rejected:", 0) == 0 && std::find(reasons.begin(), reasons.end(), key.first) == reasons.end())
      reasons.push_back(key.first);
  for (auto& reason : reasons) {
    std::vector<const Bucket*> ks;
    for (auto& [key, k] : b)
      if (key.first == reason) ks.push_back(&k);
    round_robin(ks, "rejected");
  }
  return out;
}

// The gallery's pictures themselves (gallery_picks' order), each with its row and its kind's count.
std::vector<Worst> pick_gallery(const Buckets& b, const std::vector<std::string>& classes, int n) {
  std::vector<Worst> out;
  for (const Pick& p : gallery_picks(b, classes, n)) {
    Worst w = p.kind->best[p.i];
    w.row = p.row;
    w.of = p.kind->count;
    out.push_back(std::move(w));
  }
  return out;
}

struct RunOutcome {
  std::size_t frames = 0;
  double wall_s = 0;
  LatencySummary source_ms;
  std::vector<std::string> unreadable, errors;
  bool stopped = false;
  int signal = 0;  // SIGINT/SIGTERM cut the run short
};

// A pipeline's gesture packet as a results record (the frame's own fields come later).
ResultRecord record_of(const Packet& p, const std::string& pipeline) {
  const std::string pre = pipeline + "/";
  const Gesture& gs = p.get<Gesture>();
  ResultRecord r;
  r.frame = p.seq();
  r.t = p.timestamp();
  r.pipeline = pipeline;
  if (p.origin() > 0) r.e2e_ms = (steady_seconds() - p.origin()) * 1000.0;
  for (const auto& t : p.trace()) {
    const std::string node = t.node.rfind(pre, 0) == 0 ? t.node.substr(pre.size()) : t.node;
    r.node_ms[node] = t.process_us / 1000.0;
    if (t.cpu_us >= 0) r.node_cpu_ms[node] = t.cpu_us / 1000.0;
  }
  if (!gs.label.empty()) r.gesture = gs.label;
  r.score = gs.score;
  r.rejected = gs.rejected;
  r.reason = gs.reason;
  return r;
}

// The packets of a frame a pipeline made on its way to the gesture (for the mask scores and the overlays).
struct Partial {
  Packet mask, regions, features;
};

// The frame's overlay as JPEG bytes in w.jpeg and its thumbnail in w.thumb (when `jpeg`), also written to --overlays
// DIR/PIPELINE/ when asked.
void draw_worst(Worst& w, const Frame& frame, const Gesture& gs, const Partial& part, const std::string& overlays,
                const std::string& pipeline, bool jpeg = true) {
  OverlayInputs oi;
  oi.frame = &frame;
  oi.gesture = &gs;
  if (!part.mask.empty()) oi.mask = &part.mask.get<Mask>();
  if (!part.regions.empty()) oi.regions = &part.regions.get<HandRegions>();
  if (!part.features.empty()) oi.features = &part.features.get<Features>();
  cv::Mat img = draw_overlay(oi);
  std::vector<uchar> buf;
  if (jpeg) {
    media::encode(".jpg", img, buf, {media::kJpegQuality, 90});
    w.jpeg.assign(buf.begin(), buf.end());
    cv::Mat small;
    const int tw = std::min(img.cols, kThumbWidth);
    cv::resize(img, small, {tw, std::max(1, img.rows * tw / std::max(1, img.cols))}, 0, 0, cv::INTER_AREA);
    media::encode(".jpg", small, buf, {media::kJpegQuality, 72});
    w.thumb.assign(buf.begin(), buf.end());
  }
  if (overlays.empty()) return;
  media::encode(".png", img, buf);
  const ResultRecord& r = w.rec;
  char name[96];
  std::snprintf(name, sizeof name, "%06llu_%s_as_%s.png", static_cast<unsigned long long>(r.frame), truth_of(r).c_str(),
                r.rejected ? ("rejected-" + r.reason).c_str() : r.gesture.value_or("none").c_str());
  const fs::path file = fs::path(overlays) / pipeline / name;
  std::ofstream o(file, std::ios::binary);
  o.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  if (o.flush()) w.file = file.string();
  else log().warn("{}: cannot write the overlay", file.string());
}

// Node failures of the run, to the pipeline they belong to (by the namespace of the node id), or the source's.
void collect_failures(const RunResult& rr, const SourcePlan& sp, std::vector<Entry*>& live,
                      const std::map<std::uint64_t, std::string>& sources, RunOutcome& out) {
  for (auto& ne : rr.node_errors) {
    const auto slash = ne.node.find('/');
    if (slash == std::string::npos) {
      out.errors.push_back("source (" + sp.kind + ") failed on frame " + std::to_string(ne.frame) + ": " + ne.message);
      continue;
    }
    for (Entry* e : live)
      if (e->name == ne.node.substr(0, slash)) {
        auto it = sources.find(ne.frame);
        e->failed.push_back({ne.frame, it == sources.end() ? "" : it->second, ne.node.substr(slash + 1), ne.message});
      }
  }
  if (rr.stalled || (!rr.ok && out.errors.empty())) out.errors.push_back(rr.stop_reason);
  out.signal = StopOnSignal::received();
  out.stopped = !rr.ok || out.signal != 0;
  if (out.signal)
    out.errors.push_back("interrupted by " + StopOnSignal::name(out.signal) + " after " + std::to_string(out.frames) +
                         " frames: the figures are of those frames only, the rest of the input was not read");
  if (sp.folder)
    for (std::size_t i = 0; i < sp.ds.items.size(); ++i)
      if (!sources.count(i) && !out.stopped) out.unreadable.push_back(sp.ds.items[i].path);
  for (Entry* e : live) {
    std::sort(e->records.begin(), e->records.end(), [](auto& x, auto& y) { return x.frame < y.frame; });
    std::sort(e->failed.begin(), e->failed.end(), [](auto& x, auto& y) { return x.frame < y.frame; });
  }
}

// Draws and encodes the gallery's and --overlays' pictures on a thread of its own, so drawing is not on the graph's
// threads (the pipelines' measured path). A gallery candidate is in its pipeline's buckets already (they keep the
// worst few of each kind of mistake whatever order they come in), and most are pushed out by worse ones later or are
// not among those the gallery shows: so a candidate is held, not drawn, and dropped when it is pushed out. At the
// end, the held candidates the gallery shows are drawn (on the calling thread too: the graph is done). While the held
// candidates keep more than --gallery-memory of images, the oldest are drawn during the run. With --overlays every
// mistake is drawn as it comes (its file is written; its gallery picture too while it is still a candidate). At most
// `kMaxQueued` pictures wait to be drawn (each holds its frame); past that the observer waits for the drawer.
class Drawer {
 public:
  struct Job {
    Worst w;
    Frame frame;
    Gesture gs;
    Partial part;
    Buckets* buckets = nullptr;  // the candidate's buckets (nullptr: --overlays only)
    std::string pipeline;
    const Bucket* kind = nullptr;  // its kind of mistake's bucket, while held (std::map's nodes do not move)
    PackedMask truth_bits, mask_bits;  // while held: its truth and skin masks as bits (an eighth of their bytes)
  };
  struct Counts {
    std::size_t drawn = 0, early = 0, dropped = 0;  // pictures drawn, of them during the run; candidates never drawn
  };
  Drawer(std::mutex& buckets_mu, const std::string& overlays, std::size_t held_bytes)
      : buckets_mu_(buckets_mu), overlays_(overlays), budget_(held_bytes), thread_([this] { loop(); }) {}
  ~Drawer() { finish(0); }
  // Call without buckets_mu_ held.
  void add(Job j) {
    if (!j.buckets || !overlays_.empty()) return enqueue(std::move(j));
    compact(j);
    std::vector<Job> spill;
    {
      std::lock_guard blk(buckets_mu_);
      // Only the new candidate's own kind of mistake can have pushed one out.
      j.kind = &j.buckets->at(bucket_of(j.w.rec));
      for (auto it = held_.begin(); it != held_.end();)
        if (it->kind == j.kind && !member(*it->buckets, it->w)) {
          count(*it, -1);
          it = held_.erase(it);
          ++counts_.dropped;
        } else {
          ++it;
        }
      count(j, +1);
      held_.push_back(std::move(j));
      while (held_bytes_ > budget_ && !held_.empty()) {
        count(held_.front(), -1);
        spill.push_back(std::move(held_.front()));
        held_.pop_front();
      }
    }
    for (auto& x : spill) enqueue(std::move(x));
  }
  /// Once the run is over: draws the candidates the gallery of `n` a row shows that are still held or queued (on this
  /// thread and the drawer's), then stops the drawer's thread.
  void finish(int n) {
    std::deque<Job> last;
    {
      std::scoped_lock both(buckets_mu_, mu_);
      // What each pipeline's gallery shows: the rows' order (the classes) does not change which frames those are.
      std::set<const Buckets*> seen;
      for (auto* q : {&held_, &q_})
        for (const Job& j : *q)
          if (j.buckets && seen.insert(j.buckets).second)
            for (const Pick& p : gallery_picks(*j.buckets, {}, n)) shown_.insert({j.buckets, p.kind->best[p.i].rec.frame});
      final_ = true;
      for (Job& j : held_)
        if (shown_.count({j.buckets, j.w.rec.frame})) last.push_back(std::move(j));
        else ++counts_.dropped;
      held_.clear();
      held_bytes_ = 0;
      refs_.clear();
    }
    {
      std::lock_guard lk(mu_);
      for (auto& x : last) q_.push_back(std::move(x));  // past kMaxQueued: they are in memory already
      done_ = true;
    }
    cv_.notify_all();
    loop();
    if (thread_.joinable()) thread_.join();
  }
  /// After finish().
  Counts counts() const { return counts_; }

 private:
  static constexpr std::size_t kMaxQueued = 64;
  // A held candidate keeps its masks as bits: the overlay draws only which of their pixels are on, and a 640x480
  // frame's candidates from 4 pipelines held 2.5 MB with their masks as bytes, 1.2 MB as bits, so twice as many fit
  // in --gallery-memory and fewer are drawn during the run only to be pushed out later. pack_mask costs about a read
  // of the mask (25-60 us at 640x480, measured on a busy machine), as score_mask's pass over it does just before.
  // Its skin mask's packet goes back to the node's pool.
  static void compact(Job& j) {
    if (!j.frame.truth_mask.empty() && j.frame.truth_mask.type() == CV_8UC1) {
      j.truth_bits = pack_mask(j.frame.truth_mask);
      j.frame.truth_mask.release();
    }
    if (!j.part.mask.empty() && j.part.mask.get<Mask>().mask.type() == CV_8UC1) {
      j.mask_bits = pack_mask(j.part.mask.get<Mask>().mask);
      j.part.mask = Packet();
    }
  }
  static void restore(Job& j) {
    if (!j.truth_bits.bits.empty()) j.frame.truth_mask = unpack_mask(j.truth_bits);
    if (!j.mask_bits.bits.empty()) j.part.mask = Packet::make(Mask{unpack_mask(j.mask_bits)}, j.w.rec.frame, 0.0);
    j.truth_bits = {};
    j.mask_bits = {};
  }
  // The images a held candidate keeps, counted once however many candidates share them (the pipelines of one
  // frame share its image and truth mask). Call with buckets_mu_ held.
  void count(const Job& j, int d) {
    auto one = [&](const cv::Mat& m) {
      if (m.empty()) return;
      int& n = refs_[m.datastart];
      if ((d > 0 && n++ == 0) || (d < 0 && --n == 0)) {
        const std::size_t b = static_cast<std::size_t>(m.dataend - m.datastart);
        held_bytes_ = d > 0 ? held_bytes_ + b : held_bytes_ - b;
      }
      if (n == 0) refs_.erase(m.datastart);
    };
    one(j.frame.bgr);
    one(j.frame.truth_mask);
    if (!j.part.mask.empty()) one(j.part.mask.get<Mask>().mask);
    one(j.truth_bits.bits);
    one(j.mask_bits.bits);
  }
  void enqueue(Job j) {
    std::unique_lock lk(mu_);
    room_.wait(lk, [&] { return q_.size() < kMaxQueued; });
    q_.push_back(std::move(j));
    cv_.notify_one();
  }
  // The candidate's entry in its bucket, if it is still one of the worst few (call with buckets_mu_ held).
  static Worst* member(Buckets& b, const Worst& w) {
    auto it = b.find(bucket_of(w.rec));
    if (it == b.end()) return nullptr;
    for (Worst& x : it->second.best)
      if (x.rec.frame == w.rec.frame) return &x;
    return nullptr;
  }
  void loop() {
    std::unique_lock lk(mu_);
    for (;;) {
      cv_.wait(lk, [&] { return done_ || !q_.empty(); });
      if (q_.empty()) return;  // done, and nothing left
      Job j = std::move(q_.front());
      q_.pop_front();
      room_.notify_one();
      lk.unlock();
      bool in_gallery = false, draw = false;
      {
        std::lock_guard blk(buckets_mu_);
        if (j.buckets)
          in_gallery = member(*j.buckets, j.w) != nullptr && (!final_ || shown_.count({j.buckets, j.w.rec.frame}));
        draw = in_gallery || !overlays_.empty();  // a job without buckets comes from --overlays
        if (draw) ++counts_.drawn, counts_.early += !final_;
        else ++counts_.dropped;
      }
      if (draw) {
        restore(j);
        draw_worst(j.w, j.frame, j.gs, j.part, overlays_, j.pipeline, in_gallery);
      }
      if (in_gallery) {
        std::lock_guard blk(buckets_mu_);
        if (Worst* m = member(*j.buckets, j.w)) {
          m->jpeg = std::move(j.w.jpeg);
          m->thumb = std::move(j.w.thumb);
          m->file = j.w.file;
        }
      }
      lk.lock();
    }
  }
  std::mutex& buckets_mu_;
  std::string overlays_;
  std::size_t budget_;
  std::mutex mu_;
  std::condition_variable cv_, room_;
  std::deque<Job> q_;
  std::deque<Job> held_;  // guarded by buckets_mu_
  std::size_t held_bytes_ = 0;  // the images they keep
  std::unordered_map<const uchar*, int> refs_;
  Counts counts_;  // guarded by buckets_mu_
  bool final_ = false;  // the run is over: only what the galleries show is drawn (guarded by buckets_mu_)
  std::set<std::pair<const Buckets*, std::uint64_t>> shown_;
  bool done_ = false;
  std::thread thread_;
};

// Runs the merged graph, turning every pipeline's gesture into a ResultRecord (a results file's fields).
RunOutcome run_live(const SourcePlan& sp, std::vector<Entry*>& live, const CompareArgs& a) {
  RunOutcome out;
  GraphConfig g = merge(sp, live, a.threads);
  share_cores_with_opencv(a.threads);
  Diagnostics diag;
  validate_graph(g, Registry::global(), diag);
  if (!diag.empty()) throw Failure{kRuntime, "the combined graph is invalid (a bug in compare):\n" + diag.str()};
  auto graph = Graph::create(g, Registry::global(), diag);
  if (!graph) throw Failure{kRuntime, diag.str()};

  struct FrameInfo {
    std::string source;
    std::optional<std::string> label;
    cv::Mat bgr, truth;
    std::size_t pending = 0;
  };
  std::mutex mu;
  std::map<std::uint64_t, FrameInfo> frames;
  std::map<std::uint64_t, std::string> sources;
  std::vector<std::map<std::uint64_t, Partial>> partial(live.size());
  std::size_t records = 0;
  const long long total = sp.folder ? static_cast<long long>(sp.ds.items.size()) : [&]() -> long long {
    std::error_code ec;  // a video file: its frame count, where OpenCV can tell
    if (!fs::is_regular_file(sp.path, ec) || lower_ext(sp.path) == ".bag") return 0;
    return media::video_frame_count(sp.path);
  }();
  Progress bar("compare", total);
  const bool gallery_pictures = a.gallery > 0 && !a.html_out.empty();  // the gallery is in the page
  const bool want_images = gallery_pictures || !a.overlays.empty();
  std::optional<Drawer> drawer;
  if (want_images) drawer.emplace(mu, a.overlays, static_cast<std::size_t>(a.gallery_memory) << 20);

  graph->observe(kFrames, [&](const Packet& p) {
    const Frame& f = p.get<Frame>();
    std::lock_guard<std::mutex> lk(mu);
    FrameInfo& fi = frames[p.seq()];
    fi.source = f.source;
    fi.label = f.label;
    if (fi.label && !sp.post_aliases.empty())
      if (auto it = sp.post_aliases.find(*fi.label); it != sp.post_aliases.end()) fi.label = it->second;
    fi.truth = f.truth_mask;
    if (want_images) fi.bgr = f.bgr;
    fi.pending = live.size();
    sources[p.seq()] = f.source;
    ++out.frames;
  });
  for (std::size_t k = 0; k < live.size(); ++k) {
    Entry& e = *live[k];
    const std::string pre = e.name + "/";
    auto keep = [&, k](const std::string& stream, Packet Partial::*slot) {
      if (stream.empty()) return;
      graph->observe(pre + stream, [&, k, slot](const Packet& p) {
        std::lock_guard<std::mutex> lk(mu);
        partial[k][p.seq()].*slot = p;
      });
    };
    keep(e.mask_stream, &Partial::mask);
    if (want_images) {
      keep(e.regions_stream, &Partial::regions);
      keep(e.features_stream, &Partial::features);
    }
    graph->observe(pre + e.gesture_stream, [&, k](const Packet& p) {
      Entry& en = *live[k];
      const Gesture& gs = p.get<Gesture>();
      ResultRecord r = record_of(p, en.name);
      Frame frame;
      Partial part;
      {
        std::lock_guard<std::mutex> lk(mu);
        auto pit = partial[k].find(p.seq());
        if (pit != partial[k].end()) {
          part = std::move(pit->second);
          partial[k].erase(pit);
        }
        auto fit = frames.find(p.seq());
        if (fit != frames.end()) {
          FrameInfo& fi = fit->second;
          r.source = fi.source;
          r.truth = fi.label;
          frame.bgr = fi.bgr;
          frame.truth_mask = fi.truth;
          frame.source = fi.source;
          frame.label = fi.label;
          if (--fi.pending == 0) frames.erase(fit);
        }
      }
      if (!part.mask.empty() && !frame.truth_mask.empty()) {
        const Mask& m = part.mask.get<Mask>();
        if (m.mask.size() == frame.truth_mask.size()) {
          const MaskScores s = score_mask(m.mask, frame.truth_mask);
          r.iou = s.iou, r.pixel_precision = s.precision, r.pixel_recall = s.recall;
        }
      }
      const bool wrong = r.truth && !correct(r);
      Worst w;
      w.rec = r;
      w.rank = rank_of(r);
      w.tie = tie_of(r.frame);
      bool draw = false, keep = false;
      if (wrong) {
        std::lock_guard<std::mutex> lk(mu);
        keep = admits(en.buckets, w, a.gallery);
        draw = !frame.bgr.empty() && (keep || !a.overlays.empty());
      }
      {
        std::lock_guard<std::mutex> lk(mu);
        if (keep) insert(en.buckets, w, a.gallery);  // its picture comes from the drawer
        en.records.push_back(std::move(r));
        bar.update(static_cast<long long>(++records / live.size()));
      }
      if (draw)
        drawer->add({std::move(w), std::move(frame), gs, std::move(part),
                     keep && gallery_pictures ? &en.buckets : nullptr, en.name, nullptr, {}, {}});
    });
  }
  if (!a.overlays.empty()) {
    std::error_code ec;
    for (Entry* e : live) fs::create_directories(fs::path(a.overlays) / e->name, ec);
  }
  RunOptions ro_opts;
  ro_opts.cpu_time = true;  // each pipeline's own cost (`pipeline cpu ms`), whatever else shares the cores
  if (a.in_flight > 0) ro_opts.max_in_flight = a.in_flight;  // lockstep (Graph's source gate)
  RunResult rr;
  {
    StopOnSignal on_signal(graph.get());
    rr = graph->run(ro_opts);
  }
  if (drawer) {
    const double t = steady_seconds();
    drawer->finish(a.gallery);  // the held candidates and the pictures still queued that the galleries show
    const auto c = drawer->counts();
    log().debug("compare: {} pictures drawn ({} during the run), {} gallery candidates never drawn; {:.2f} s to finish",
                c.drawn, c.early, c.dropped, steady_seconds() - t);
  }
  bar.done();
  const GraphStats st = graph->stats();
  out.wall_s = st.wall_s;
  for (auto& n : st.nodes)
    if (n.id == kSourceId) out.source_ms = n.latency;
  collect_failures(rr, sp, live, sources, out);
  return out;
}

// A pipeline's gallery: from the buckets filled during the run, or (a results file) from its records, unpictured.
std::vector<Worst> gallery_of(const Entry& e, const std::vector<std::string>& classes, int n) {
  if (e.live) return pick_gallery(e.buckets, classes, n);
  Buckets b;
  for (auto& r : e.records) {
    if (!r.truth || correct(r)) continue;
    Worst w;
    w.rec = r;
    w.rank = rank_of(r);
    w.tie = tie_of(r.frame);
    if (admits(b, w, n)) insert(b, std::move(w), n);
  }
  return pick_gallery(b, classes, n);
}

json latency_json(const LatencySummary& s) {
  return {{"count", s.count}, {"median", s.median_us / 1000}, {"p95", s.p95_us / 1000}, {"p99", s.p99_us / 1000},
          {"max", s.max_us / 1000}, {"mean", s.mean_us / 1000}};
}

LatencySummary summary_ms(const std::vector<double>& ms) {
  std::vector<float> us;
  us.reserve(ms.size());
  for (double v : ms) us.push_back(static_cast<float>(v * 1000));
  return summarize_latency(std::move(us));
}

// Every figure of one pipeline, from its records.
json figures(const Entry& e, const std::vector<std::string>& classes, const CompareArgs& a, const SourcePlan* sp,
             std::size_t frames_seen) {
  json j;
  j["name"] = e.name;
  j["file"] = e.file.empty() ? json(nullptr) : json(e.file);
  j["from"] = e.live ? "run" : "results file";
  json models = json::array();
  for (auto& m : e.models)
    models.push_back({{"node", m.node}, {"type", m.type}, {"model", m.path}, {"provenance", m.provenance},
                      {"trained_on", m.trained_on}});
  j["models"] = models;
  std::vector<metrics::Prediction> preds;
  std::map<std::string, std::size_t> reasons;
  std::size_t unlabeled = 0, outside = 0;
  std::vector<double> e2e, pipe_ms, pipe_cpu_ms;
  std::map<std::string, std::vector<double>> node_ms, node_cpu_ms;
  bool has_source = false;
  double iou = 0, pp = 0, pr = 0;
  std::size_t masks = 0;
  std::set<std::string> keep(classes.begin(), classes.end());
  for (auto& r : e.records) {
    e2e.push_back(r.e2e_ms);
    double sum = 0;
    for (auto& [n, v] : r.node_ms) {
      node_ms[n].push_back(v);
      if (n != kSourceId) sum += v;  // compare's shared source (in its own runs and --results files)
      else has_source = true;
    }
    pipe_ms.push_back(sum);
    if (!r.node_cpu_ms.empty()) {
      double cpu = 0;
      for (auto& [n, v] : r.node_cpu_ms) {
        node_cpu_ms[n].push_back(v);
        if (n != kSourceId) cpu += v;
      }
      pipe_cpu_ms.push_back(cpu);
    }
    if (r.iou) iou += *r.iou, pp += *r.pixel_precision, pr += *r.pixel_recall, ++masks;
    if (!r.truth) {
      ++unlabeled;
      continue;
    }
    if (sp && !sp->post_classes.empty() && !keep.count(*r.truth)) {
      ++outside;
      continue;
    }
    const bool rej = r.rejected || !r.gesture;
    if (rej) ++reasons[r.reason.empty() ? "no_gesture" : r.reason];
    preds.push_back({*r.truth, rej ? std::nullopt : r.gesture});
  }
  const metrics::Confusion c = metrics::make_confusion(classes, preds);
  const std::size_t n = c.total(), ok = c.correct(), rej = c.rejected();
  j["frames"] = e.records.size();
  j["labeled"] = n;
  j["unlabeled"] = unlabeled;
  if (outside) j["outside_classes"] = outside;
  j["missing"] = e.live && frames_seen > e.records.size() ? frames_seen - e.records.size() : 0;
  j["correct"] = ok;
  j["accuracy"] = n ? double(ok) / double(n) : 0.0;
  j["accepted_accuracy"] = n > rej ? double(ok) / double(n - rej) : 0.0;
  j["rejection_rate"] = n ? double(rej) / double(n) : 0.0;
  json jr = json::object();
  for (auto& [k, v] : reasons) jr[k] = {{"count", v}, {"rate", n ? double(v) / double(n) : 0.0}};
  j["rejected_by_reason"] = jr;
  j["macro_f1"] = metrics::macro_f1(c);
  const metrics::Interval ci = metrics::bootstrap_macro_f1(classes, preds, a.bootstrap, a.seed);
  j["macro_f1_ci95"] = {ci.lo, ci.hi};
  json pc = json::array();
  for (auto& s : metrics::class_scores(c))
    pc.push_back({{"label", s.label}, {"support", s.support}, {"predicted", s.predicted}, {"precision", s.precision},
                  {"recall", s.recall}, {"f1", s.f1}});
  j["per_class"] = pc;
  std::vector<std::string> cols = c.columns;
  cols.push_back("rejected");
  j["confusion"] = {{"rows", c.rows}, {"columns", cols}, {"counts", c.counts}};
  json lat;
  lat["e2e"] = latency_json(summary_ms(e2e));
  lat["pipeline"] = latency_json(summary_ms(pipe_ms));
  json nodes = json::object();
  for (auto& [nn, v] : node_ms) nodes[nn] = latency_json(summary_ms(v));
  lat["nodes"] = nodes;
  // CPU time: only where every record has it (compare's own runs; `run --cpu-time`'s results files)
  const bool cpu = !pipe_cpu_ms.empty() && pipe_cpu_ms.size() == e.records.size();
  lat["pipeline_cpu"] = cpu ? latency_json(summary_ms(pipe_cpu_ms)) : json(nullptr);
  json nodes_cpu = json::object();
  if (cpu)
    for (auto& [nn, v] : node_cpu_ms) nodes_cpu[nn] = latency_json(summary_ms(v));
  lat["nodes_cpu"] = cpu ? nodes_cpu : json(nullptr);
  j["latency_ms"] = lat;
  double mean_pipe = 0;  // from the CPU time where measured: what one core of its own would give
  const std::vector<double>& own = cpu ? pipe_cpu_ms : pipe_ms;
  for (double v : own) mean_pipe += v;
  mean_pipe = own.empty() ? 0 : mean_pipe / double(own.size());
  j["fps"] = mean_pipe > 0 ? 1000.0 / mean_pipe : 0.0;
  j["fps_includes_source"] = !e.live && !has_source;  // a results file's records do not say which node is the source
  if (masks)
    j["segmentation"] = {{"frames", masks}, {"iou", iou / double(masks)}, {"pixel_precision", pp / double(masks)},
                         {"pixel_recall", pr / double(masks)}};
  else
    j["segmentation"] = nullptr;
  json failed = json::array();
  for (auto& f : e.failed) failed.push_back({{"frame", f.frame}, {"source", f.source}, {"node", f.node}, {"message", f.message}});
  j["failed_frames"] = failed;
  json worst = json::array();
  for (auto& x : gallery_of(e, classes, a.gallery))
    worst.push_back({{"frame", x.rec.frame}, {"source", x.rec.source}, {"truth", truth_of(x.rec)},
                     {"gesture", x.rec.gesture ? json(*x.rec.gesture) : json(nullptr)}, {"score", x.rec.score},
                     {"rejected", x.rec.rejected}, {"reason", x.rec.reason}, {"row", x.row}, {"of", x.of},
                     {"overlay", x.file.empty() ? json(nullptr) : json(x.file)}});
  j["worst"] = worst;
  // For the histogram (bins added once every pipeline is known).
  j["_e2e"] = e2e;
  return j;
}

// Frames two pipelines both scored, matched by source file (or by frame number when sources repeat).
json mcnemar_pair(const Entry& x, const Entry& y) {
  auto unique_sources = [](const Entry& e) {
    std::set<std::string> s;
    for (auto& r : e.records)
      if (r.source.empty() || !s.insert(r.source).second) return false;
    return true;
  };
  const bool by_source = unique_sources(x) && unique_sources(y);
  auto key = [&](const ResultRecord& r) { return by_source ? r.source : r.source + "#" + std::to_string(r.frame); };
  std::map<std::string, bool> xs;
  for (auto& r : x.records)
    if (r.truth) xs[key(r)] = correct(r);
  std::vector<bool> a, b;
  for (auto& r : y.records)
    if (r.truth)
      if (auto it = xs.find(key(r)); it != xs.end()) a.push_back(it->second), b.push_back(correct(r));
  const metrics::McNemar m = metrics::mcnemar(a, b);
  return {{"a", x.name}, {"b", y.name}, {"frames", m.frames}, {"only_a_correct", m.b}, {"only_b_correct", m.c},
          {"statistic", m.statistic}, {"p_value", m.p_value}, {"method", m.method},
          {"matched_by", by_source ? "source" : "source and frame"}};
}

// Through a fresh file and a rename (gf/files.hpp): a reader never sees half a report.
void write_file(const std::string& path, const std::string& text, const char* what) {
  try {
    write_file_atomic(path, text, std::string("the ") + what);
  } catch (const std::runtime_error& e) {
    throw Failure{kRuntime, e.what()};
  }
}

std::string now_iso() {
  std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

// Unique display names for the pipelines being compared.
struct Names {
  std::set<std::string> used;
  std::string unique(std::string n) {
    if (n.empty()) n = "pipeline";
    std::string u = n;
    for (int k = 2; used.count(u); ++k) u = n + "-" + std::to_string(k);
    used.insert(u);
    return u;
  }
};

// The pipeline inputs (validated, every error listed, with the --set flags that apply to each) and the names of
// the results files. Returns the count of rejected inputs.
int read_pipelines(const CompareArgs& a, Names& names, std::vector<Entry>& entries, std::vector<std::string>& results_files) {
  int bad = 0;
  std::set<std::size_t> set_used;
  for (auto& in : a.inputs) {
    std::error_code ec;
    if (!fs::exists(in, ec)) {
      std::cerr << "error: " << in << ": no such pipeline or results file\n";
      ++bad;
      continue;
    }
    if (is_results_file(in)) {
      results_files.push_back(in);
      continue;
    }
    Entry e;
    e.file = in;
    e.live = true;
    // A first read for the name and node ids the --set flags refer to; prepare() reads it again with them.
    GraphConfig probe;
    {
      Diagnostics d;
      probe = parse_graph_file(in, d);
    }
    e.name = names.unique(probe.name.empty() ? fs::path(in).stem().string() : probe.name);
    // --set node.param=value goes to every pipeline with that node; NAME:node.param=value to one.
    for (std::size_t k = 0; k < a.sets.size(); ++k) {
      const std::string& s = a.sets[k];
      const auto colon = s.find(':'), eq = s.find('='), dot = s.find('.');
      if (colon != std::string::npos && colon < eq && colon < dot) {
        if (s.substr(0, colon) == e.name) e.sets.push_back(s.substr(colon + 1)), set_used.insert(k);
      } else if (s.rfind("source.", 0) == 0) {
        set_used.insert(k);  // the compare source's (plan_source)
      } else if (dot != std::string::npos && probe.find_node(s.substr(0, dot))) {
        e.sets.push_back(s);
        set_used.insert(k);
      }
    }
    if (!prepare(in, e.sets, e.cfg)) {
      ++bad;
      continue;
    }
    try {
      analyse(e);
    } catch (const Failure& f) {
      std::cerr << "error: " << f.message << "\n";
      ++bad;
      continue;
    }
    entries.push_back(std::move(e));
  }
  for (std::size_t k = 0; k < a.sets.size() && !bad; ++k)
    if (!set_used.count(k)) {
      std::cerr << "error: --set " << a.sets[k] << ": no pipeline has that node (or that NAME:)\n";
      ++bad;
    }
  return bad;
}

// One Entry per pipeline named in each results file, in the order the file names them.
void read_results_files(const std::vector<std::string>& files, Names& names, std::vector<Entry>& entries,
                        std::vector<std::string>& warnings) {
  for (auto& in : files) {
    ResultsFile rf;
    try {
      rf = read_results(in);
    } catch (const std::exception& ex) {
      throw Failure{kInvalid, ex.what()};
    }
    for (auto& w : rf.warnings) warnings.push_back(w);
    std::vector<std::pair<std::string, std::vector<ResultRecord>>> by;
    for (auto& r : rf.records) {
      auto it = std::find_if(by.begin(), by.end(), [&](auto& x) { return x.first == r.pipeline; });
      if (it == by.end()) it = by.insert(by.end(), {r.pipeline, {}});
      it->second.push_back(r);
    }
    if (by.empty()) throw Failure{kInvalid, in + ": no records"};
    for (auto& [p, recs] : by) {
      Entry e;
      e.name = names.unique(p);
      e.file = in;
      e.records = std::move(recs);
      entries.push_back(std::move(e));
    }
  }
}

// Classes: the dataset's, else every truth label seen.
std::vector<std::string> classes_of(const CompareArgs& a, const std::optional<SourcePlan>& sp, const std::vector<Entry>& entries) {
  if (sp && sp->folder) return sp->ds.labels;
  if (sp && !sp->post_classes.empty()) return sp->post_classes;
  if (!a.classes.empty()) return split_list(a.classes);
  std::set<std::string> seen;
  for (auto& e : entries)
    for (auto& r : e.records)
      if (r.truth) seen.insert(*r.truth);
  return {seen.begin(), seen.end()};
}

// The whole report (the --json document).
json build_report(const CompareArgs& a, const std::optional<SourcePlan>& sp, const RunOutcome& ro,
                  std::vector<Entry>& entries, const std::vector<std::string>& classes,
                  const std::vector<std::string>& warnings, std::chrono::steady_clock::time_point t0) {
  json rep;
  rep["gestureflow_compare"] = 1;
  rep["created"] = now_iso();
  json ds;
  ds["path"] = sp ? json(sp->path) : json(nullptr);
  ds["source"] = sp ? json(sp->kind) : json("results file");
  ds["part"] = sp ? json(sp->part) : json(nullptr);
  ds["frames"] = sp ? ro.frames : 0;
  ds["classes"] = classes;
  ds["labels_map"] = a.labels_map.empty() ? json(nullptr) : json(a.labels_map);
  ds["unreadable"] = ro.unreadable;
  rep["dataset"] = ds;
  rep["run"] = {{"wall_s", ro.wall_s},
                {"fps", ro.wall_s > 0 ? double(ro.frames) / ro.wall_s : 0.0},
                {"source_ms", latency_json(ro.source_ms)},
                {"in_flight", a.in_flight},
                {"threads", a.threads},
                {"bootstrap_resamples", a.bootstrap},
                {"seed", a.seed},
                {"interrupted", ro.signal != 0},
                {"errors", ro.errors}};
  json pj = json::array();
  for (auto& e : entries) pj.push_back(figures(e, classes, a, sp ? &*sp : nullptr, ro.frames));
  // One latency histogram range for everyone, so the charts compare.
  double hi = 0;
  for (auto& p : pj) hi = std::max(hi, p["latency_ms"]["e2e"]["p99"].get<double>());
  hi = hi > 0 ? hi * 1.25 : 1;
  for (auto& p : pj) {
    const std::vector<double> v = p["_e2e"].get<std::vector<double>>();
    p.erase("_e2e");
    p["latency_ms"]["e2e_histogram"] = {{"lo", 0.0}, {"hi", hi}, {"counts", metrics::histogram(v, 0, hi, 30)}};
  }
  rep["pipelines"] = pj;
  json mc = json::array();
  for (std::size_t i = 0; i < entries.size(); ++i)
    for (std::size_t k = i + 1; k < entries.size(); ++k) mc.push_back(mcnemar_pair(entries[i], entries[k]));
  rep["mcnemar"] = mc;
  // A class a pipeline never answers, though the data has it (P2's rule has no "0"; a model trained on 1..5 has none).
  std::vector<std::string> all = warnings;
  for (auto& p : rep["pipelines"])
    for (auto& c : p["per_class"])
      if (c["support"].get<long long>() >= 5 && c["predicted"].get<long long>() == 0)
        all.push_back(p["name"].get<std::string>() + " never answered '" + c["label"].get<std::string>() + "' (" +
                      std::to_string(c["support"].get<long long>()) + " frames are '" + c["label"].get<std::string>() +
                      "'): check that its classifier can give that label");
  rep["warnings"] = all;
  rep["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

// The table on the terminal, then --results, --json and --html.
void write_outputs(const CompareArgs& a, const json& rep, const std::vector<Entry>& entries, bool any_live) {
  std::cout << render_compare_table(rep);
  if (!a.results_out.empty()) {
    std::string text;
    for (auto& e : entries)
      for (auto& r : e.records) text += to_json_line(r) + "\n";
    write_file(a.results_out, text, "results file");
    std::cout << "results: " << a.results_out << "\n";
  }
  if (!a.json_out.empty()) {
    write_file(a.json_out, rep.dump(2, ' ', false, json::error_handler_t::replace) + "\n", "JSON report");
    std::cout << "json: " << a.json_out << "\n";
  }
  if (!a.html_out.empty()) {
    // The gallery's pictures: a small JPEG inline in the page, the full-size overlay in a folder beside it.
    const fs::path page(a.html_out);
    const std::string folder = page.stem().string() + "_files";
    const auto classes = rep["dataset"]["classes"].get<std::vector<std::string>>();
    std::map<std::string, std::vector<GalleryImage>> images;
    std::size_t written = 0;
    for (auto& e : entries) {
      std::string safe = e.name;
      for (char& c : safe)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
      for (Worst& w : gallery_of(e, classes, a.gallery)) {
        GalleryImage gi;
        if (!w.jpeg.empty()) {
          gi.thumb = std::move(w.thumb);
          const ResultRecord& r = w.rec;
          char name[160];
          std::snprintf(name, sizeof name, "%06llu_%s_as_%s.jpg", static_cast<unsigned long long>(r.frame), truth_of(r).c_str(),
                        rejection(r) ? ("rejected-" + reason_of(r)).c_str() : r.gesture->c_str());
          gi.href = folder + "/" + safe + "/" + name;
          write_file((page.parent_path() / gi.href).string(), w.jpeg, "gallery image");
          ++written;
        }
        images[e.name].push_back(std::move(gi));
      }
    }
    write_file(a.html_out, render_compare_html(rep, images), "HTML report");
    std::cout << "html: " << a.html_out;
    if (written) std::cout << " (its " << written << " full-size gallery images in " << (page.parent_path() / folder).string() << "/)";
    std::cout << "\n";
  }
  if (!a.overlays.empty() && any_live) std::cout << "overlays: " << a.overlays << "/<pipeline>/\n";
}

// Failed frames, unreadable images and run errors: printed, and the exit code they make.
int report_failures(const std::vector<Entry>& entries, const RunOutcome& ro) {
  int rc = kOk;
  for (auto& e : entries)
    if (!e.failed.empty()) {
      std::cerr << "error: " << e.name << " failed on " << e.failed.size() << " frame(s); its figures leave them out:\n";
      for (std::size_t i = 0; i < e.failed.size() && i < 10; ++i)
        std::cerr << "  frame " << e.failed[i].frame << " (" << e.failed[i].source << "): node '" << e.failed[i].node
                  << "': " << e.failed[i].message << "\n";
      if (e.failed.size() > 10) std::cerr << "  ... (every one in the JSON report)\n";
      rc = kRuntime;
    }
  if (!ro.unreadable.empty()) {
    std::cerr << "error: " << ro.unreadable.size() << " image(s) could not be read and were left out:\n";
    for (std::size_t i = 0; i < ro.unreadable.size() && i < 10; ++i) std::cerr << "  " << ro.unreadable[i] << "\n";
    rc = kRuntime;
  }
  for (auto& m : ro.errors) {
    std::cerr << "error: " << m << "\n";
    rc = kRuntime;
  }
  if (ro.stopped) std::cerr << "compare: the run stopped early; the reports hold the frames done so far\n";
  if (ro.signal) return exit_for_signal(ro.signal);
  return rc;
}

int run_compare(const CompareArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Entry> entries;
  entries.reserve(a.inputs.size() * 2);
  std::vector<std::string> warnings, results_files;
  Names names;
  // Pipelines first (validated, every error listed), then results files.
  if (const int bad = read_pipelines(a, names, entries, results_files)) {
    std::cerr << "compare: " << bad << " input(s) rejected (above); nothing was run\n";
    return kInvalid;
  }
  read_results_files(results_files, names, entries, warnings);
  if (entries.empty()) throw Failure{kInvalid, "nothing to compare: give pipeline YAML files and/or results files"};
  std::vector<Entry*> live;
  for (auto& e : entries)
    if (e.live) live.push_back(&e);
  std::optional<SourcePlan> sp;
  RunOutcome ro;
  if (!live.empty()) {
    sp = plan_source(a, live[0]);
    for (Entry* e : live) provide_models(*e, a, *sp);
    std::cout << "compare: " << live.size() << " pipeline(s) on "
              << (sp->path == sp->kind ? sp->kind : sp->path + " (" + sp->kind)
              << (sp->folder ? ", " + std::to_string(sp->ds.items.size()) + " images, " + sp->part : std::string())
              << (sp->path == sp->kind ? "" : ")") << "\n";
    if (!a.overlays.empty()) {
      std::error_code ec;
      fs::create_directories(a.overlays, ec);
    }
    ro = run_live(*sp, live, a);
  } else if (!a.dataset.empty()) {
    warnings.push_back("--dataset is ignored: every input is a results file");
  }
  const json rep = build_report(a, sp, ro, entries, classes_of(a, sp, entries), warnings, t0);
  write_outputs(a, rep, entries, !live.empty());
  for (auto& w : rep["warnings"]) std::cerr << "warning: " << w.get<std::string>() << "\n";
  return report_failures(entries, ro);
}

}  // namespace

std::function<int()> add_compare_command(CLI::App& app, std::function<bool()> load_plugins) {
  auto a = std::make_shared<CompareArgs>();
  auto* c = app.add_subcommand("compare", "Run pipelines side by side on one dataset and report every figure");
  c->footer(
      "Every pipeline sees the same frames from one source, in one process. Inputs are pipeline YAML files and/or\n"
      "results files written earlier by a results sink or by --results (re-reported without re-running).\n"
      "A pipeline's trainable node (one whose type declares a trainer) uses its artifact when it exists; otherwise (or with\n"
      "--retrain) it is trained on the train part of --train-split first, and the report says which.\n"
      "Example:\n"
      "  gestureflow compare --dataset ../shared/data/sign-language-digits/Dataset --train-split person \\\n"
      "      pipelines/p1_svm.yaml pipelines/p1_template.yaml pipelines/p2_rules_digits.yaml \\\n"
      "      --json out/compare/report.json --html out/compare/report.html\n"
      "See docs/compare.md for the figures and the JSON schema.");
  c->add_option("inputs", a->inputs, "pipeline YAML files and/or results files (.jsonl)")->required();
  c->add_option("--dataset", a->dataset,
                "DIR|MANIFEST, VIDEO or BAG: whichever loaded source opens it (by extension or folder); default: the first "
                "pipeline's source");
  c->add_option("--classes", a->classes, "dataset labels to use, comma-separated");
  c->add_option("--labels-map", a->labels_map, "rename dataset labels to the pipelines' names: 'a=b,c=d'");
  c->add_option("--train-split", a->train_split,
                "person (person-disjoint) or seed (per image): evaluate on the test part, train missing models on the "
                "train part; all: every frame; default: the source's split")
      ->check(CLI::IsMember({"person", "seed", "all"}));
  c->add_option("--json", a->json_out, "write every figure here (schema: docs/compare.md)");
  c->add_option("--html", a->html_out,
                 "write the HTML report here (one page; the gallery's full-size overlays go to <name>_files/ beside it)");
  c->add_option("--overlays", a->overlays, "write the overlay of every misclassified or rejected frame to DIR/<pipeline>/");
  c->add_option("--results", a->results_out, "write every pipeline's per-frame records (results-file format) here");
  c->add_option("--models", a->models, "where models trained by compare go")->default_val("out/compare/models");
  c->add_flag("--retrain", a->retrain, "train every trainable classifier even when its model file exists");
  c->add_option("--grid", a->grid, "SVM training grid: full or coarse")->default_val("full")->check(CLI::IsMember({"full", "coarse"}));
  c->add_option("--augment", a->augment, "models trained here: mirror also reads the train part mirrored left to right "
                                         "(train --augment); none (default)")
      ->default_val("none")
      ->check(CLI::IsMember({"none", "mirror"}));
  c->add_option("--set", a->sets, "override a param: node.param=value (every pipeline with that node), NAME:node.param=value (one "
                "pipeline), source.param=value (the shared source)")
      ->allow_extra_args(false);
  c->add_option("--bootstrap", a->bootstrap, "bootstrap resamples for the macro-F1 interval")->default_val(1000)->check(CLI::Range(1, 1000000));
  c->add_option("--seed", a->seed, "bootstrap seed")->default_val(1);
  c->add_option("--gallery", a->gallery,
                 "frames the HTML gallery pictures per pipeline: N per class (its worst wrong answers, the most frequent "
                 "kinds of mistake first) and N per rejection reason")
      ->default_val(3)
      ->check(CLI::Range(0, 1000));
  c->add_option("--gallery-memory", a->gallery_memory,
                 "MB of images the gallery's candidates may hold until the run ends, when only those the gallery shows "
                 "are drawn; past it the oldest are drawn during the run")
      ->default_val(128)
      ->check(CLI::Range(0, 1 << 20));
  c->add_option("--in-flight", a->in_flight,
                "frames in the pipelines at once: 1 times each frame alone (end-to-end = response time); 0 = free-running")
      ->default_val(1)
      ->check(CLI::Range(0, 1000));
  c->add_option("--threads", a->threads, "worker threads (-1 = one per core, 0 = the calling thread)")->default_val(-1)->check(CLI::Range(-1, 256));
  return [a, load_plugins]() -> int {
    if (!load_plugins()) {
      std::cerr << "error: plugins were rejected (above); nothing was started\n";
      return kInvalid;
    }
    return guarded([&] { return run_compare(*a); });
  };
}

}  // namespace gf::cli
