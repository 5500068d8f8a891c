find_package(Bullet REQUIRED)
# The simulation is a static library, shared with the tests and the benchmark.
add_library(gf_diff_drive STATIC diff_drive_sim.cpp)
target_include_directories(gf_diff_drive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(gf_diff_drive SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(gf_diff_drive PUBLIC gf_scene_render ${BULLET_LIBRARIES} ${OpenCV_LIBS})
set_target_properties(gf_diff_drive PROPERTIES POSITION_INDEPENDENT_CODE ON)

gf_add_plugin(gf_turtlebot plugin.cpp turtlebot_bullet_node.cpp)
target_link_libraries(gf_turtlebot PRIVATE gf_diff_drive)
target_include_directories(gf_turtlebot PRIVATE ${PROJECT_SOURCE_DIR}/robots/common)
