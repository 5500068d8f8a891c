#include "template_model.hpp"

#include <set>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace gf::learn {

ShapeMetric parse_shape_metric(const std::string& s) {
  if (s == "i1") return ShapeMetric::I1;
  if (s == "i2") return ShapeMetric::I2;
  if (s == "i3") return ShapeMetric::I3;
  throw ModelError("unknown shape distance '" + s + "' (i1, i2 or i3, as cv::matchShapes)");
}

const char* shape_metric_name(ShapeMetric m) {
  switch (m) {
    case ShapeMetric::I1: return "i1";
    case ShapeMetric::I2: return "i2";
    case ShapeMetric::I3: return "i3";
  }
  return "?";
}

double shape_distance(const std::vector<double>& a, const std::vector<double>& b, ShapeMetric m) {
  double d = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    // OpenCV skips a term when either |h| <= 1e-5, i.e. |log10|h|| >= 5 (and h = 0 is stored as 0).
    if (a[i] == 0 || b[i] == 0 || std::abs(a[i]) >= 5 || std::abs(b[i]) >= 5) continue;
    switch (m) {
      case ShapeMetric::I1: d += std::abs(1.0 / a[i] - 1.0 / b[i]); break;
      case ShapeMetric::I2: d += std::abs(a[i] - b[i]); break;
      case ShapeMetric::I3: d = std::max(d, std::abs(a[i] - b[i]) / std::abs(a[i])); break;
    }
  }
  return d;
}

namespace {

std::vector<std::size_t> positions(const std::vector<std::string>& layout, const std::vector<std::string>& names,
                                   const std::string& what) {
  std::vector<std::size_t> idx;
  for (const auto& n : names) {
    auto it = std::find(layout.begin(), layout.end(), n);
    if (it == layout.end()) throw ModelError(what + "feature '" + n + "' is not in the feature layout");
    idx.push_back(static_cast<std::size_t>(it - layout.begin()));
  }
  return idx;
}

// k-medoids of `pts` (indices into `all`): farthest-point start from the medoid, then assign/update rounds.
std::vector<std::size_t> medoids(const std::vector<std::vector<double>>& all, const std::vector<std::size_t>& pts,
                                 int k, ShapeMetric m) {
  const std::size_t n = pts.size();
  std::vector<double> d(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) d[i * n + j] = shape_distance(all[pts[i]], all[pts[j]], m);
  auto cost_of = [&](const std::vector<std::size_t>& members, std::size_t c) {
    double s = 0;
    for (std::size_t q : members) s += d[q * n + c];
    return s;
  };
  std::vector<std::size_t> everyone(n);
  for (std::size_t i = 0; i < n; ++i) everyone[i] = i;
  std::vector<std::size_t> med;
  {
    std::size_t best = 0;
    double bc = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < n; ++c)
      if (double v = cost_of(everyone, c); v < bc) bc = v, best = c;
    med.push_back(best);
  }
  const std::size_t want = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, k)), n);
  while (med.size() < want) {
    std::size_t far = 0;
    double fd = -1;
    for (std::size_t i = 0; i < n; ++i) {
      double near = std::numeric_limits<double>::infinity();
      for (std::size_t c : med) near = std::min(near, d[i * n + c]);
      if (near > fd) fd = near, far = i;
    }
    med.push_back(far);
  }
  for (int round = 0; round < 20 && med.size() > 1; ++round) {
    std::vector<std::vector<std::size_t>> groups(med.size());
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t g = 0;
      for (std::size_t c = 1; c < med.size(); ++c)
        if (d[i * n + med[c]] < d[i * n + med[g]]) g = c;
      groups[g].push_back(i);
    }
    bool changed = false;
    for (std::size_t g = 0; g < med.size(); ++g) {
      std::size_t best = med[g];
      double bc = cost_of(groups[g], best);
      for (std::size_t c : groups[g])
        if (double v = cost_of(groups[g], c); v < bc) bc = v, best = c;
      changed = changed || best != med[g];
      med[g] = best;
    }
    if (!changed) break;
  }
  std::vector<std::size_t> out;
  for (std::size_t c : med) out.push_back(pts[c]);
  return out;
}

}  // namespace

std::vector<double> TemplateModel::pick(const std::vector<double>& x) const {
  std::vector<double> v;
  v.reserve(index_.size());
  for (std::size_t i : index_) v.push_back(i < x.size() ? x[i] : 0.0);
  return v;
}

TemplateModel TemplateModel::train(const TrainSet& set, const TemplateTrainOptions& opt, TemplateTrainReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  if (set.size() == 0) throw ModelError("no training samples (every image was rejected before the classifier?)");
  {
    std::set<int> present(set.y.begin(), set.y.end());
    if (set.classes.size() < 2 || present.size() < 2)
      throw ModelError("the training samples hold " + std::to_string(present.size()) +
                       " class(es); a classifier needs at least two (a model of one class could not be loaded)");
  }
  TemplateModel m;
  m.header_.kind = "template";
  m.header_.features = set.layout;
  m.header_.classes = set.classes;
  m.metric_ = opt.metric;
  m.used_ = opt.features;
  m.index_ = positions(set.layout, opt.features, "template: ");
  std::vector<std::vector<double>> picked;
  for (const auto& r : set.x) picked.push_back(m.pick(r));
  for (int c = 0; c < static_cast<int>(set.classes.size()); ++c) {
    std::vector<std::size_t> pts;
    for (std::size_t i = 0; i < set.size(); ++i)
      if (set.y[i] == c) pts.push_back(i);
    if (pts.empty()) continue;  // a class with no accepted training image gets no template
    for (std::size_t i : medoids(picked, pts, opt.per_class, opt.metric)) m.templates_.push_back({c, picked[i]});
  }
  if (report) {
    std::size_t ok = 0;
    for (std::size_t i = 0; i < set.size(); ++i) ok += m.predict(set.x[i]).cls == set.y[i];
    report->train_accuracy = static_cast<double>(ok) / static_cast<double>(set.size());
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return m;
}

Prediction TemplateModel::predict(const std::vector<double>& x) const {
  const auto q = pick(x);
  Prediction p;
  double d1 = std::numeric_limits<double>::infinity();
  for (const auto& t : templates_)
    if (double d = shape_distance(q, t.values, metric_); d < d1) d1 = d, p.cls = t.cls;
  double d2 = std::numeric_limits<double>::infinity();
  for (const auto& t : templates_)
    if (t.cls != p.cls) d2 = std::min(d2, shape_distance(q, t.values, metric_));
  p.distance = d1;
  if (std::isinf(d2)) p.score = 1;
  else if (d2 <= 0) p.score = 0;
  else p.score = std::clamp(1.0 - d1 / d2, 0.0, 1.0);
  return p;
}

void TemplateModel::save(const std::string& path) const {
  YAML::Node b(YAML::NodeType::Map);
  b["metric"] = shape_metric_name(metric_);
  b["use"] = used_;
  b["use"].SetStyle(YAML::EmitterStyle::Flow);
  for (const auto& t : templates_) {
    YAML::Node e(YAML::NodeType::Map);
    e["class"] = header_.classes[static_cast<std::size_t>(t.cls)];
    e["values"] = t.values;
    e["values"].SetStyle(YAML::EmitterStyle::Flow);
    b["templates"].push_back(e);
  }
  write_model_file(path, header_, b);
}

TemplateModel TemplateModel::load(const std::string& path) {
  TemplateModel m;
  YAML::Node b = read_model_file(path, "template", m.header_);
  try {
    m.metric_ = parse_shape_metric(b["metric"].as<std::string>());
    m.used_ = b["use"].as<std::vector<std::string>>();
    m.index_ = positions(m.header_.features, m.used_, "template: ");
    if (!b["templates"] || !b["templates"].IsSequence() || b["templates"].size() == 0)
      throw ModelError("no templates");
    for (const auto& e : b["templates"]) {
      const auto label = e["class"].as<std::string>();
      auto it = std::find(m.header_.classes.begin(), m.header_.classes.end(), label);
      if (it == m.header_.classes.end()) throw ModelError("template of class '" + label + "', which is not in 'classes'");
      Template t{static_cast<int>(it - m.header_.classes.begin()), e["values"].as<std::vector<double>>()};
      if (t.values.size() != m.used_.size())
        throw ModelError("a template of class '" + label + "' has " + std::to_string(t.values.size()) + " values, 'use' names " +
                         std::to_string(m.used_.size()));
      m.templates_.push_back(std::move(t));
    }
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ":" + std::to_string(e.mark.line + 1) + ": template: " + e.msg);
  } catch (const ModelError& e) {
    const std::string w = e.what();
    if (w.rfind(path, 0) == 0) throw;
    throw ModelError(path + ": template: " + w);
  }
  return m;
}

}  // namespace gf::learn
