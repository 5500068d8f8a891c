#include "svm_model.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <libsvm/svm.h>

namespace gf::learn {

namespace {

void quiet(const char*) {}
void silence_libsvm() {
  static std::once_flag once;
  std::call_once(once, [] { svm_set_print_string_function(&quiet); });
}

std::string fmt17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

svm_parameter rbf_param(double c, double gamma, bool probability) {
  svm_parameter p{};
  p.svm_type = C_SVC;
  p.kernel_type = RBF;
  p.degree = 3;
  p.gamma = gamma;
  p.coef0 = 0;
  p.nu = 0.5;
  p.cache_size = 100;
  p.C = c;
  p.eps = 1e-3;
  p.p = 0.1;
  p.shrinking = 1;
  p.probability = probability ? 1 : 0;
  p.nr_weight = 0;
  p.weight_label = nullptr;
  p.weight = nullptr;
  return p;
}

// Sample rows in libsvm's node format (index 1.., terminated by index -1).
std::vector<std::vector<svm_node>> to_nodes(const std::vector<std::vector<double>>& x) {
  std::vector<std::vector<svm_node>> rows(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < x[i].size(); ++j) rows[i].push_back({static_cast<int>(j + 1), x[i][j]});
    rows[i].push_back({-1, 0});
  }
  return rows;
}

// Checks a libsvm model text before libsvm reads it: libsvm trusts its input (a huge total_sv allocates without
// bound, a missing header field leaves arrays unset and crashes, NaN parameters answer every frame). Only what this
// project writes is accepted: c_svc, rbf, probability estimates; every count consistent with the lines that follow;
// every number finite. Throws ModelError naming the line (1-based within the libsvm text) and the field.
void check_libsvm_text(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  int ln = 0;
  auto fail = [&](const std::string& what) { throw ModelError("libsvm line " + std::to_string(ln) + ": " + what); };
  auto finite = [&](const std::string& tok, const std::string& field) {
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (tok.empty() || end != tok.c_str() + tok.size()) fail(field + ": '" + tok + "' is not a number");
    if (!std::isfinite(v)) fail(field + ": " + tok + " is not finite");
    if (std::abs(v) > 1e100) fail(field + ": " + tok + " is out of range");
    return v;
  };
  auto integer = [&](const std::string& tok, const std::string& field, long long lo, long long hi) {
    char* end = nullptr;
    const long long v = std::strtoll(tok.c_str(), &end, 10);
    if (tok.empty() || end != tok.c_str() + tok.size()) fail(field + ": '" + tok + "' is not an integer");
    if (v < lo || v > hi) fail(field + ": " + tok + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  };
  // Plain ASCII text only: libsvm's fscanf stops at a NUL or a control byte that this check would read past.
  for (std::size_t i = 0, l = 1; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++l;
    else if ((c < 0x20 && c != '\t' && c != '\r') || c >= 0x7f) {
      ln = static_cast<int>(l);
      fail("byte " + std::to_string(c) + " at offset " + std::to_string(i) + " (the libsvm part is plain text)");
    }
  }
  std::map<std::string, std::vector<std::string>> h;
  bool sv = false;
  while (std::getline(in, line)) {
    ++ln;
    std::istringstream ls(line);
    std::string key, tok;
    ls >> key;
    if (key.empty()) continue;
    if (key == "SV") {
      sv = true;
      break;
    }
    if (h.count(key)) fail("'" + key + "' given twice");
    std::vector<std::string> v;
    while (ls >> tok) v.push_back(tok);
    h[key] = v;
  }
  if (!sv) fail("no 'SV' line (the header is not followed by support vectors)");
  for (const char* k : {"svm_type", "kernel_type", "gamma", "nr_class", "total_sv", "rho", "label", "probA", "probB", "nr_sv"})
    if (!h.count(k)) fail(std::string("header field '") + k + "' is missing");
  auto one = [&](const char* k) {
    if (h[k].size() != 1) fail(std::string("'") + k + "' takes one value, has " + std::to_string(h[k].size()));
    return h[k][0];
  };
  if (one("svm_type") != "c_svc") fail("svm_type: '" + h["svm_type"][0] + "' (this model format is c_svc)");
  if (one("kernel_type") != "rbf") fail("kernel_type: '" + h["kernel_type"][0] + "' (this model format is rbf)");
  const double gamma = finite(one("gamma"), "gamma");
  if (gamma <= 0) fail("gamma: must be > 0");
  const long long k = integer(one("nr_class"), "nr_class", 2, 1000);
  const long long total = integer(one("total_sv"), "total_sv", 1, 10'000'000);
  const std::size_t pairs = static_cast<std::size_t>(k * (k - 1) / 2);
  for (const char* f : {"rho", "probA", "probB"}) {
    if (h[f].size() != pairs) fail(std::string(f) + ": " + std::to_string(h[f].size()) + " values for " + std::to_string(k) + " classes (needs " + std::to_string(pairs) + ")");
    for (auto& t : h[f]) finite(t, f);
  }
  for (const char* f : {"label", "nr_sv"})
    if (h[f].size() != static_cast<std::size_t>(k)) fail(std::string(f) + ": " + std::to_string(h[f].size()) + " values for " + std::to_string(k) + " classes");
  for (auto& t : h["label"]) integer(t, "label", -1'000'000, 1'000'000);
  long long sum = 0;
  for (auto& t : h["nr_sv"]) sum += integer(t, "nr_sv", 0, total);
  if (sum != total) fail("nr_sv adds up to " + std::to_string(sum) + ", total_sv is " + std::to_string(total));
  long long rows = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (++rows > total) fail("more support vectors than total_sv (" + std::to_string(total) + ")");
    std::istringstream ls(line);
    std::string tok;
    for (long long c = 0; c + 1 < k; ++c) {
      if (!(ls >> tok)) fail("a support vector needs " + std::to_string(k - 1) + " coefficients");
      finite(tok, "coefficient");
    }
    long long last = 0;
    while (ls >> tok) {
      const auto colon = tok.find(':');
      if (colon == std::string::npos) fail("'" + tok + "' is not index:value");
      const long long idx = integer(tok.substr(0, colon), "index", 1, 1'000'000);
      if (idx <= last) fail("indices must increase (" + tok + ")");
      last = idx;
      finite(tok.substr(colon + 1), "value");
    }
  }
  if (rows != total) fail("total_sv is " + std::to_string(total) + " but " + std::to_string(rows) + " support vectors follow");
}

std::string temp_path() {
  const auto dir = std::filesystem::temp_directory_path();
  std::string tmpl = (dir / "gestureflow-svm-XXXXXX").string();
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) throw ModelError("cannot create a temporary file in " + dir.string());
  close(fd);
  return tmpl;
}

// Runs fn(task) for task in [0, n) on `jobs` threads.
template <class Fn>
void parallel_for(long long n, int jobs, Fn fn) {
  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = static_cast<int>(std::min<long long>(jobs, std::max<long long>(1, n)));
  std::atomic<long long> next{0};
  auto work = [&] {
    for (long long t = next++; t < n; t = next++) fn(t);
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

// Correct predictions on fold `f` when training on the others.
int fold_correct(const std::vector<std::vector<svm_node>>& rows, const std::vector<int>& y,
                 const std::vector<int>& fold, int f, double c, double gamma) {
  std::vector<svm_node*> xs;
  std::vector<double> ys;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (fold[i] != f) {
      xs.push_back(const_cast<svm_node*>(rows[i].data()));
      ys.push_back(y[i]);
    }
  if (xs.empty()) return 0;
  svm_problem prob{static_cast<int>(xs.size()), ys.data(), xs.data()};
  const svm_parameter par = rbf_param(c, gamma, false);
  svm_model* m = svm_train(&prob, &par);
  int correct = 0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (fold[i] == f && static_cast<int>(svm_predict(m, rows[i].data())) == y[i]) ++correct;
  svm_free_and_destroy_model(&m);
  return correct;
}

}  // namespace

void Scaling::fit(const std::vector<std::vector<double>>& x) {
  const std::size_t d = x.empty() ? 0 : x[0].size();
  min.assign(d, HUGE_VAL);
  max.assign(d, -HUGE_VAL);
  for (const auto& r : x)
    for (std::size_t j = 0; j < d; ++j) {
      min[j] = std::min(min[j], r[j]);
      max[j] = std::max(max[j], r[j]);
    }
}

std::vector<double> Scaling::apply(const std::vector<double>& x) const {
  std::vector<double> o(x.size(), 0.0);
  for (std::size_t j = 0; j < x.size() && j < min.size(); ++j) {
    if (max[j] == min[j]) continue;
    if (x[j] == min[j])
      o[j] = lower;
    else if (x[j] == max[j])
      o[j] = upper;
    else
      o[j] = lower + (upper - lower) * (x[j] - min[j]) / (max[j] - min[j]);
  }
  return o;
}

std::string Scaling::range_file_text() const {
  std::string s = "x\n" + fmt17(lower) + " " + fmt17(upper) + "\n";
  for (std::size_t j = 0; j < min.size(); ++j)
    if (min[j] != max[j]) s += std::to_string(j + 1) + " " + fmt17(min[j]) + " " + fmt17(max[j]) + "\n";
  return s;
}

std::vector<double> default_log2c() {
  std::vector<double> v;
  for (int e = -5; e <= 15; e += 2) v.push_back(e);
  return v;
}
std::vector<double> default_log2g() {
  std::vector<double> v;
  for (int e = 3; e >= -15; e -= 2) v.push_back(e);
  return v;
}

SvmModel::SvmModel() = default;
SvmModel::~SvmModel() {
  if (model_) svm_free_and_destroy_model(&model_);
}
SvmModel::SvmModel(SvmModel&& o) noexcept { *this = std::move(o); }
SvmModel& SvmModel::operator=(SvmModel&& o) noexcept {
  if (this != &o) {
    if (model_) svm_free_and_destroy_model(&model_);
    header_ = std::move(o.header_);
    scale_ = std::move(o.scale_);
    c_ = o.c_;
    gamma_ = o.gamma_;
    cv_accuracy_ = o.cv_accuracy_;
    text_ = std::move(o.text_);
    model_ = o.model_;
    o.model_ = nullptr;
  }
  return *this;
}

double SvmModel::cross_validate(const std::vector<std::vector<double>>& scaled, const std::vector<int>& y,
                                int n_classes, double c, double gamma, int folds, unsigned seed, int jobs) {
  silence_libsvm();
  const auto rows = to_nodes(scaled);
  const auto fold = stratified_folds(y, n_classes, folds, seed);
  std::atomic<int> correct{0};
  parallel_for(folds, jobs, [&](long long f) { correct += fold_correct(rows, y, fold, static_cast<int>(f), c, gamma); });
  return y.empty() ? 0.0 : static_cast<double>(correct) / static_cast<double>(y.size());
}

SvmModel SvmModel::train(const TrainSet& set, const SvmTrainOptions& opt, SvmTrainReport* report) {
  silence_libsvm();
  const auto t0 = std::chrono::steady_clock::now();
  const int k = static_cast<int>(set.classes.size());
  const auto counts = set.per_class();
  const auto present = std::count_if(counts.begin(), counts.end(), [](std::size_t n) { return n > 0; });
  if (set.size() == 0) throw ModelError("no training samples (every image was rejected before the classifier?)");
  if (present < 2) throw ModelError("training samples of only one class; an SVM needs at least two");
  const int folds = std::clamp(opt.folds, 2, static_cast<int>(set.size()));

  SvmModel m;
  m.header_.kind = "svm";
  m.header_.features = set.layout;
  m.header_.classes = set.classes;
  m.scale_.fit(set.x);
  std::vector<std::vector<double>> scaled;
  scaled.reserve(set.size());
  for (const auto& r : set.x) scaled.push_back(m.scale_.apply(r));
  const auto rows = to_nodes(scaled);
  const auto fold = stratified_folds(set.y, k, folds, opt.seed);

  const auto lc = opt.log2c.empty() ? default_log2c() : opt.log2c;
  const auto lg = opt.log2g.empty() ? default_log2g() : opt.log2g;
  std::vector<GridPoint> grid;
  for (double c : lc)
    for (double g : lg) grid.push_back({c, g, 0});
  std::vector<std::atomic<int>> correct(grid.size());
  for (auto& a : correct) a = 0;
  const long long total = static_cast<long long>(grid.size()) * folds;
  std::atomic<long long> done{0};
  // Large-C points train slowest; start them first so the pool finishes together.
  parallel_for(total, opt.jobs, [&](long long t) {
    if (opt.stop && opt.stop()) return;  // the rest of the grid is skipped
    const std::size_t pi = grid.size() - 1 - static_cast<std::size_t>(t / folds);
    const int f = static_cast<int>(t % folds);
    correct[pi] += fold_correct(rows, set.y, fold, f, std::exp2(grid[pi].log2c), std::exp2(grid[pi].log2g));
    const long long d = ++done;
    if (opt.progress) opt.progress(d, total);
  });
  if (opt.stop && opt.stop()) throw TrainingStopped();
  for (std::size_t i = 0; i < grid.size(); ++i)
    grid[i].accuracy = static_cast<double>(correct[i]) / static_cast<double>(set.size());
  // Highest accuracy. On a plateau of equal accuracy (common on easy data, where even a degenerate corner such as
  // the smallest C and gamma classifies every fold right by a hair) take the tied point nearest the plateau's
  // centre in (log2 C, log2 gamma); then the smaller C.
  double top = 0;
  for (auto& g : grid) top = std::max(top, g.accuracy);
  double mc = 0, mg = 0, nt = 0;
  for (auto& g : grid)
    if (g.accuracy == top) mc += g.log2c, mg += g.log2g, ++nt;
  mc /= nt;
  mg /= nt;
  std::size_t best = grid.size();
  double best_d = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid[i].accuracy != top) continue;
    const double dd = std::hypot(grid[i].log2c - mc, grid[i].log2g - mg);
    if (best == grid.size() || dd < best_d - 1e-12 || (std::abs(dd - best_d) <= 1e-12 && grid[i].log2c < grid[best].log2c))
      best = i, best_d = dd;
  }
  m.c_ = std::exp2(grid[best].log2c);
  m.gamma_ = std::exp2(grid[best].log2g);
  m.cv_accuracy_ = grid[best].accuracy;

  // The final model, on every sample, with probability estimates (libsvm's internal CV draws from rand()).
  std::vector<svm_node*> xs;
  std::vector<double> ys;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    xs.push_back(const_cast<svm_node*>(rows[i].data()));
    ys.push_back(set.y[i]);
  }
  svm_problem prob{static_cast<int>(xs.size()), ys.data(), xs.data()};
  const svm_parameter par = rbf_param(m.c_, m.gamma_, true);
  std::srand(opt.seed);
  svm_model* trained = svm_train(&prob, &par);
  const std::string tmp = temp_path();
  const int rc = svm_save_model(tmp.c_str(), trained);
  svm_free_and_destroy_model(&trained);
  std::ifstream in(tmp, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::filesystem::remove(tmp);
  if (rc != 0) throw ModelError("libsvm could not save the trained model");
  m.set_text(ss.str());
  if (report) {
    report->c = m.c_;
    report->gamma = m.gamma_;
    report->cv_accuracy = m.cv_accuracy_;
    report->grid = grid;
    report->support_vectors = m.model_->l;
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return m;
}

void SvmModel::set_text(const std::string& text) {
  check_libsvm_text(text);
  const std::string tmp = temp_path();
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
  }
  svm_model* loaded = svm_load_model(tmp.c_str());
  std::filesystem::remove(tmp);
  if (!loaded) throw ModelError("the libsvm part does not parse");
  if (!svm_check_probability_model(loaded)) {
    svm_free_and_destroy_model(&loaded);
    throw ModelError("the libsvm part has no probability estimates (train with -b 1)");
  }
  if (model_) svm_free_and_destroy_model(&model_);
  model_ = loaded;
  text_ = text;
}

Prediction SvmModel::predict(const std::vector<double>& x) const {
  const auto s = scale_.apply(x);
  std::vector<svm_node> nodes;
  nodes.reserve(s.size() + 1);
  for (std::size_t j = 0; j < s.size(); ++j) nodes.push_back({static_cast<int>(j + 1), s[j]});
  nodes.push_back({-1, 0});
  const int k = svm_get_nr_class(model_);
  double prob[64];
  std::vector<double> heap;
  double* p = prob;
  if (k > 64) {
    heap.resize(static_cast<std::size_t>(k));
    p = heap.data();
  }
  const double label = svm_predict_probability(model_, nodes.data(), p);
  Prediction r;
  r.cls = static_cast<int>(label);
  for (int i = 0; i < k; ++i)
    if (model_->label[i] == r.cls) r.score = p[i];
  return r;
}

void SvmModel::save(const std::string& path) const {
  YAML::Node b(YAML::NodeType::Map);
  b["C"] = c_;
  b["gamma"] = gamma_;
  b["log2_C"] = std::log2(c_);
  b["log2_gamma"] = std::log2(gamma_);
  b["cv_accuracy"] = cv_accuracy_;
  YAML::Node sc(YAML::NodeType::Map);
  sc["lower"] = scale_.lower;
  sc["upper"] = scale_.upper;
  sc["min"] = scale_.min;
  sc["max"] = scale_.max;
  sc["min"].SetStyle(YAML::EmitterStyle::Flow);
  sc["max"].SetStyle(YAML::EmitterStyle::Flow);
  b["scale"] = sc;
  b["libsvm"] = text_;
  write_model_file(path, header_, b);
}

SvmModel SvmModel::load(const std::string& path) {
  SvmModel m;
  YAML::Node b = read_model_file(path, "svm", m.header_);
  try {
    m.c_ = b["C"].as<double>();
    m.gamma_ = b["gamma"].as<double>();
    m.cv_accuracy_ = b["cv_accuracy"] ? b["cv_accuracy"].as<double>() : 0;
    const YAML::Node sc = b["scale"];
    if (!sc) throw ModelError(path + ": svm: no 'scale:' ranges");
    m.scale_.lower = sc["lower"].as<double>();
    m.scale_.upper = sc["upper"].as<double>();
    m.scale_.min = sc["min"].as<std::vector<double>>();
    m.scale_.max = sc["max"].as<std::vector<double>>();
    auto finite = [&](double v, const std::string& field) {
      if (!std::isfinite(v) || std::abs(v) > 1e100) throw ModelError(path + ": svm: " + field + " is not a finite number");
    };
    finite(m.c_, "C");
    finite(m.gamma_, "gamma");
    if (m.c_ <= 0 || m.gamma_ <= 0) throw ModelError(path + ": svm: C and gamma must be > 0");
    finite(m.scale_.lower, "scale.lower");
    finite(m.scale_.upper, "scale.upper");
    if (!(m.scale_.lower < m.scale_.upper)) throw ModelError(path + ": svm: scale.lower must be below scale.upper");
    for (std::size_t j = 0; j < m.scale_.min.size(); ++j) finite(m.scale_.min[j], "scale.min[" + std::to_string(j) + "]");
    for (std::size_t j = 0; j < m.scale_.max.size(); ++j) finite(m.scale_.max[j], "scale.max[" + std::to_string(j) + "]");
    if (m.scale_.min.size() != m.header_.features.size() || m.scale_.max.size() != m.header_.features.size())
      throw ModelError(path + ": svm: scale ranges for " + std::to_string(m.scale_.min.size()) + " features, layout has " +
                       std::to_string(m.header_.features.size()));
    if (!b["libsvm"]) throw ModelError(path + ": svm: no 'libsvm:' model text");
    m.set_text(b["libsvm"].as<std::string>());
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ":" + std::to_string(e.mark.line + 1) + ": svm: " + e.msg);
  } catch (const ModelError& e) {
    const std::string w = e.what();
    if (w.rfind(path, 0) == 0) throw;
    throw ModelError(path + ": svm: " + w);
  }
  const int k = svm_get_nr_class(m.model_);
  for (int i = 0; i < k; ++i)
    if (m.model_->label[i] < 0 || static_cast<std::size_t>(m.model_->label[i]) >= m.header_.classes.size())
      throw ModelError(path + ": svm: libsvm label " + std::to_string(m.model_->label[i]) + " is not a class index");
  return m;
}

std::string to_libsvm_lines(const std::vector<std::vector<double>>& x, const std::vector<int>& y) {
  std::string s;
  for (std::size_t i = 0; i < x.size(); ++i) {
    s += std::to_string(y[i]);
    for (std::size_t j = 0; j < x[i].size(); ++j) s += " " + std::to_string(j + 1) + ":" + fmt17(x[i][j]);
    s += "\n";
  }
  return s;
}

}  // namespace gf::learn
