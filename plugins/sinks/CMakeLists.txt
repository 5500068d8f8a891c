gf_add_plugin(gf_sinks
  plugin.cpp
  results_writer_node.cpp
  overlay_draw.cpp
  overlay_writer_node.cpp
  overlay_window_node.cpp)
