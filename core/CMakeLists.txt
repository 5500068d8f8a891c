add_library(gestureflow_core SHARED
  src/types.cpp
  src/node.cpp
  src/registry.cpp
  src/plugin_loader.cpp
  src/log.cpp
  src/diagnostics.cpp
  src/graph_config.cpp
  src/graph.cpp
  src/graph_model.cpp
  src/results.cpp
  src/metrics.cpp
  src/dataset.cpp
  src/label_track.cpp
)
target_include_directories(gestureflow_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(gestureflow_core
  PUBLIC ${OpenCV_LIBS} yaml-cpp spdlog::spdlog Threads::Threads
  PRIVATE ${CMAKE_DL_LIBS} nlohmann_json::nlohmann_json)
target_include_directories(gestureflow_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
set_target_properties(gestureflow_core PROPERTIES OUTPUT_NAME gestureflow_core VERSION ${PROJECT_VERSION} SOVERSION 0)
install(TARGETS gestureflow_core LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/gf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The one-node test harness: linked into tests only.
add_library(gestureflow_testing STATIC testing/node_runner.cpp)
target_include_directories(gestureflow_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing)
target_link_libraries(gestureflow_testing PUBLIC gestureflow_core)
set_target_properties(gestureflow_testing PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Companion libraries beside the runtime, shared by plugins and the command (which links no plugin code):
# drawing (overlays: OverlayWriter, OverlayWindow, compare's gallery) and the synthetic hand renderer
# (SynthSource, `gestureflow synth`).
add_library(gestureflow_draw STATIC draw/overlay_draw.cpp)
target_include_directories(gestureflow_draw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/draw)
target_link_libraries(gestureflow_draw PUBLIC gestureflow_core)
set_target_properties(gestureflow_draw PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(gestureflow_render STATIC render/hand_renderer.cpp)
target_include_directories(gestureflow_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render)
target_link_libraries(gestureflow_render PUBLIC ${OpenCV_LIBS} PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(gestureflow_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
set_target_properties(gestureflow_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
