gf_add_plugin(gf_sinks
  plugin.cpp
  results_writer_node.cpp
  overlay_writer_node.cpp
  overlay_window_node.cpp
  overlay_image_node.cpp)
target_link_libraries(gf_sinks PRIVATE gestureflow_draw)
