# The overlay drawing is shared with `gestureflow compare` (its gallery of misclassified frames).
add_library(gf_overlay STATIC overlay_draw.cpp)
target_include_directories(gf_overlay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gf_overlay PUBLIC gestureflow_core)
set_target_properties(gf_overlay PROPERTIES POSITION_INDEPENDENT_CODE ON)

gf_add_plugin(gf_sinks
  plugin.cpp
  results_writer_node.cpp
  overlay_writer_node.cpp
  overlay_window_node.cpp)
target_link_libraries(gf_sinks PRIVATE gf_overlay)
