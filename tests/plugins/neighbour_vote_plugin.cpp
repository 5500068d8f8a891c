// A second plugin that reads the Neighbours packets of test_knn: the packet type crosses plugins by its name.
#include <map>

#include "gf/plugin.hpp"
#include "neighbours.hpp"

namespace {

using namespace gf;

class NeighbourVote : public Node {
 public:
  static constexpr In<gf_test::Neighbours> kNeighbours{"NEIGHBOURS", "nearest samples"};
  static constexpr Out<Gesture> kGesture{"GESTURE", "the label of the nearest sample"};
  static NodeSpec spec() {
    NodeSpec s;
    s.type = "NeighbourVote";
    s.summary = "the nearest neighbour's label (a test plugin reading another plugin's packet type)";
    s.input(kNeighbours).output(kGesture);
    return s;
  }
  Status process(ProcessContext& ctx) override {
    const gf_test::Neighbours& n = ctx.in(kNeighbours);
    Gesture g;
    if (n.labels.empty()) g.rejected = true, g.reason = "no_neighbours";
    else g.label = n.labels.front(), g.score = 1;
    ctx.emit(kGesture, std::move(g));
    return Status::ok();
  }
};

void register_nodes(Registrar& r) { r.add<NeighbourVote>(); }

}  // namespace

GF_PLUGIN("test_neighbour_vote", "1.0.0", register_nodes)
