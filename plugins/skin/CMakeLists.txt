# The YCbCr skin model: the node, its trainer and the tests share it.
add_library(gf_skin_model STATIC skin_model.cpp)
target_include_directories(gf_skin_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gf_skin_model PUBLIC ${OpenCV_LIBS})
target_include_directories(gf_skin_model SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
set_target_properties(gf_skin_model PROPERTIES POSITION_INDEPENDENT_CODE ON)

gf_add_plugin(gf_skin plugin.cpp skin_rgb_hsv_node.cpp skin_ycbcr_otsu_node.cpp)
target_link_libraries(gf_skin PRIVATE gf_skin_model)
