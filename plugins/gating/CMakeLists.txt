# Binary-mask helpers (fast components with stats, the largest outer contour, scan bounds): the gates here and the
# robust plugin's HandSelect share them.
add_library(gf_binary_ops STATIC binary_ops.cpp)
target_include_directories(gf_binary_ops PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gf_binary_ops PUBLIC ${OpenCV_LIBS})
target_include_directories(gf_binary_ops SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
set_target_properties(gf_binary_ops PROPERTIES POSITION_INDEPENDENT_CODE ON)

gf_add_plugin(gf_gating plugin.cpp region_gate_p1_node.cpp region_gate_p2_node.cpp)
target_link_libraries(gf_gating PRIVATE gf_binary_ops)
