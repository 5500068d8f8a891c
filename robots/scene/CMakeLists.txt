# The offscreen robot renderer and the robot video, shared by the robot backends. The video goes through the core's
# gf/media.hpp, so the backends do not link OpenCV's videoio (loaded when a robot video is first opened).
add_library(gf_scene_render STATIC scene_render.cpp robot_video.cpp)
target_include_directories(gf_scene_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(gf_scene_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(gf_scene_render PUBLIC gestureflow_core ${OpenCV_LIBS})
set_target_properties(gf_scene_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
