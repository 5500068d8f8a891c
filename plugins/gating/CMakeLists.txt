gf_add_plugin(gf_gating plugin.cpp region_gate_p1_node.cpp region_gate_p2_node.cpp binary_ops.cpp)
