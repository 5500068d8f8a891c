#include "digits_eval.hpp"

#include <gtest/gtest.h>

#include <map>
#include <mutex>

#include "io_env.hpp"

namespace gf::test {

Figures figures_on_digits(const std::string& file, const std::string& gesture_stream,
                          const std::vector<std::string>& sets) {
  load_plugins();
  Diagnostics d;
  GraphConfig cfg = parse_graph_file(std::string(GF_SOURCE_DIR) + "/pipelines/" + file, d);
  std::vector<NodeConfig> kept;  // the figures need no results files
  for (auto& n : cfg.nodes)
    if (n.type != "ResultsWriter" && n.type != "OverlayWriter") kept.push_back(n);
  cfg.nodes = kept;
  std::vector<std::string> all{"data.path='" + shared_data() + "/sign-language-digits/Dataset'"};
  all.insert(all.end(), sets.begin(), sets.end());
  apply_overrides(cfg, all, d);
  validate_graph(cfg, Registry::global(), d);
  auto g = d.empty() ? Graph::create(cfg, Registry::global(), d) : nullptr;
  EXPECT_TRUE(g) << d.str();
  if (!g) return {};
  std::mutex mu;
  std::map<std::uint64_t, std::string> truth;
  std::map<std::uint64_t, Gesture> got;
  g->observe("frames", [&](const Packet& p) {
    std::lock_guard l(mu);
    truth[p.seq()] = p.get<Frame>().label.value_or("");
  });
  EXPECT_TRUE(g->observe(gesture_stream, [&](const Packet& p) {
    std::lock_guard l(mu);
    got[p.seq()] = p.get<Gesture>();
  }));
  EXPECT_TRUE(g->run().ok);
  Figures fig;
  std::size_t correct = 0, rejected = 0;
  for (auto& [seq, t] : truth) {
    ++fig.n;
    auto it = got.find(seq);
    if (it == got.end() || it->second.rejected)
      ++rejected;
    else if (it->second.label == t)
      ++correct;
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, fig.n));
  fig.accuracy = 100.0 * static_cast<double>(correct) / n;
  fig.rejected = 100.0 * static_cast<double>(rejected) / n;
  return fig;
}

}  // namespace gf::test
