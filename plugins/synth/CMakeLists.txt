# The renderer is a static library: the SynthSource plugin, `gestureflow synth` and the tests share it.
add_library(gf_synth_render STATIC hand_renderer.cpp)
target_include_directories(gf_synth_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gf_synth_render PUBLIC ${OpenCV_LIBS} PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(gf_synth_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
set_target_properties(gf_synth_render PROPERTIES POSITION_INDEPENDENT_CODE ON)

gf_add_plugin(gf_synth plugin.cpp synth_source_node.cpp)
target_link_libraries(gf_synth PRIVATE gf_synth_render)
