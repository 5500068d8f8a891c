gf_add_plugin(gf_basic
  plugin.cpp
  synthetic_source_node.cpp
  identity_node.cpp
  blend_node.cpp
  threshold_node.cpp
  frame_counter_node.cpp)
