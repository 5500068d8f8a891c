#include "gf/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

namespace gf::metrics {

std::size_t Confusion::total() const {
  std::size_t n = 0;
  for (auto& r : counts)
    for (auto v : r) n += v;
  return n;
}

std::size_t Confusion::correct() const {
  std::size_t n = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) n += counts[r][r];  // rows are the first columns
  return n;
}

std::size_t Confusion::rejected() const {
  std::size_t n = 0;
  for (auto& r : counts) n += r.back();
  return n;
}

std::size_t Confusion::row_total(std::size_t r) const {
  std::size_t n = 0;
  for (auto v : counts[r]) n += v;
  return n;
}

Confusion make_confusion(const std::vector<std::string>& classes, const std::vector<Prediction>& preds) {
  Confusion c;
  c.rows = classes;
  std::set<std::string> known(classes.begin(), classes.end());
  for (auto& p : preds)
    if (known.insert(p.truth).second) c.rows.push_back(p.truth);
  c.columns = c.rows;
  std::set<std::string> extra;
  for (auto& p : preds)
    if (p.predicted && !known.count(*p.predicted)) extra.insert(*p.predicted);
  c.columns.insert(c.columns.end(), extra.begin(), extra.end());
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < c.columns.size(); ++i) col[c.columns[i]] = i;
  c.counts.assign(c.rows.size(), std::vector<std::size_t>(c.columns.size() + 1, 0));
  for (auto& p : preds) {
    const std::size_t r = col.at(p.truth);
    ++c.counts[r][p.predicted ? col.at(*p.predicted) : c.columns.size()];
  }
  return c;
}

std::vector<ClassScores> class_scores(const Confusion& c) {
  std::vector<ClassScores> out;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    ClassScores s;
    s.label = c.rows[r];
    s.support = c.row_total(r);
    for (auto& row : c.counts) s.predicted += row[r];
    const double tp = static_cast<double>(c.counts[r][r]);
    s.precision = s.predicted ? tp / static_cast<double>(s.predicted) : 0;
    s.recall = s.support ? tp / static_cast<double>(s.support) : 0;
    s.f1 = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
    out.push_back(s);
  }
  return out;
}

double macro_f1(const Confusion& c) {
  double sum = 0;
  int n = 0;
  for (auto& s : class_scores(c))
    if (s.support) sum += s.f1, ++n;
  return n ? sum / n : 0;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double h = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (h - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

Interval bootstrap(std::size_t n, const std::function<double(const std::vector<std::size_t>&)>& stat, int resamples,
                   std::uint64_t seed, double level) {
  if (n == 0 || resamples <= 0) return {};
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(resamples));
  std::vector<std::size_t> idx(n);
  for (int b = 0; b < resamples; ++b) {
    for (auto& i : idx) i = pick(rng);
    values.push_back(stat(idx));
  }
  return {quantile(values, (1 - level) / 2), quantile(values, (1 + level) / 2)};
}

Interval bootstrap_macro_f1(const std::vector<std::string>& classes, const std::vector<Prediction>& preds, int resamples,
                            std::uint64_t seed, double level) {
  // The rows of the full matrix, so every resample is scored over the same classes.
  const Confusion full = make_confusion(classes, preds);
  std::vector<Prediction> sample(preds.size());
  return bootstrap(
      preds.size(),
      [&](const std::vector<std::size_t>& idx) {
        for (std::size_t k = 0; k < idx.size(); ++k) sample[k] = preds[idx[k]];
        return macro_f1(make_confusion(full.rows, sample));
      },
      resamples, seed, level);
}

McNemar mcnemar(const std::vector<bool>& a_correct, const std::vector<bool>& b_correct) {
  McNemar m;
  m.frames = std::min(a_correct.size(), b_correct.size());
  for (std::size_t i = 0; i < m.frames; ++i) {
    if (a_correct[i] && !b_correct[i]) ++m.b;
    if (!a_correct[i] && b_correct[i]) ++m.c;
  }
  const double b = static_cast<double>(m.b), c = static_cast<double>(m.c), n = b + c;
  m.statistic = n > 0 ? std::pow(std::max(0.0, std::fabs(b - c) - 1), 2) / n : 0;
  if (m.b + m.c < 25) {
    m.method = "exact";
    // Two-sided binomial test of min(b, c) successes in b + c trials with p = 1/2, in logs to stay exact enough.
    const std::size_t k = std::min(m.b, m.c), nn = m.b + m.c;
    double tail = 0;
    for (std::size_t i = 0; i <= k; ++i)
      tail += std::exp(std::lgamma(n + 1) - std::lgamma(static_cast<double>(i) + 1) -
                       std::lgamma(static_cast<double>(nn - i) + 1) - n * std::log(2.0));
    m.p_value = std::min(1.0, 2 * tail);
  } else {
    m.method = "chi2";
    m.p_value = std::erfc(std::sqrt(m.statistic / 2));
  }
  return m;
}

std::vector<std::size_t> histogram(const std::vector<double>& v, double lo, double hi, int bins) {
  std::vector<std::size_t> h(static_cast<std::size_t>(std::max(bins, 1)), 0);
  const double w = hi > lo ? (hi - lo) / static_cast<double>(h.size()) : 1;
  for (double x : v) {
    const double k = std::floor((x - lo) / w);
    ++h[static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(h.size() - 1)))];
  }
  return h;
}

}  // namespace gf::metrics
