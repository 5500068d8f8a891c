gf_add_plugin(gf_synth plugin.cpp synth_source_node.cpp)
target_link_libraries(gf_synth PRIVATE gestureflow_render)
