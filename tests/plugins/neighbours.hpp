#pragma once
// A packet type of the test plugins' own (not one of core's): the k nearest training samples of a frame, by
// label and distance. Two plugins include this header; the name "Neighbours" is their contract.
#include <string>
#include <vector>

#include "gf/types.hpp"

namespace gf_test {
struct Neighbours {
  std::vector<std::string> labels;  ///< nearest first
  std::vector<double> distances;
};
}  // namespace gf_test

GF_PACKET_TYPE(gf_test::Neighbours, "Neighbours")
