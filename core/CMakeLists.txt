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
  src/image_decode.cpp
  src/png_decode.cpp
  src/crash.cpp
  src/image_pool.cpp
  src/media.cpp
)
target_include_directories(gestureflow_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(gestureflow_core
  PUBLIC ${OpenCV_LIBS} yaml-cpp spdlog::spdlog Threads::Threads
  PRIVATE ${CMAKE_DL_LIBS} nlohmann_json::nlohmann_json PkgConfig::LIBDEFLATE)
target_include_directories(gestureflow_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
set_target_properties(gestureflow_core PROPERTIES OUTPUT_NAME gestureflow_core VERSION ${PROJECT_VERSION} SOVERSION 0
                      EXPORT_NAME core)
# Consumers of the installed SDK get C++20 with the target (the in-tree ROS 1 plugins build as C++17).
target_compile_features(gestureflow_core INTERFACE $<INSTALL_INTERFACE:cxx_std_20>)
add_library(gestureflow::core ALIAS gestureflow_core)

# The media modules (gf/media.hpp): OpenCV's imgcodecs, videoio and highgui, each behind a module the core loads
# on first use from <libdir>/gestureflow/media, so neither the core nor the command links them (start-up and
# resident memory: docs/benchmarks.md). They link OpenCV only, not the core; the core depends on them being built.
set(GF_MEDIA_SUBDIR ${CMAKE_INSTALL_LIBDIR}/gestureflow/media)
foreach(part image:imgcodecs video:videoio window:highgui)
  string(REPLACE ":" ";" pair ${part})
  list(GET pair 0 kind)
  list(GET pair 1 cvmod)
  add_library(gf_media_${kind} MODULE media/media_${kind}.cpp)
  target_include_directories(gf_media_${kind} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_include_directories(gf_media_${kind} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(gf_media_${kind} PRIVATE opencv_core opencv_${cvmod})
  set_target_properties(gf_media_${kind} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${GF_MEDIA_SUBDIR})
  install(TARGETS gf_media_${kind} LIBRARY DESTINATION ${GF_MEDIA_SUBDIR})
  add_dependencies(gestureflow_core gf_media_${kind})
endforeach()
install(TARGETS gestureflow_core EXPORT gestureflowTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/gf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The one-node test harness: the project's tests and, installed, a plugin's own tests (gestureflow::testing).
add_library(gestureflow_testing STATIC testing/node_runner.cpp)
target_include_directories(gestureflow_testing PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/testing> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/gf/testing>)
target_link_libraries(gestureflow_testing PUBLIC gestureflow_core)
set_target_properties(gestureflow_testing PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME testing)
add_library(gestureflow::testing ALIAS gestureflow_testing)
install(TARGETS gestureflow_testing EXPORT gestureflowTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES testing/node_runner.hpp testing/image_counter.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gf/testing)

# The SDK: a CMake package (find_package(gestureflow)) and a pkg-config file (pkg-config gestureflow).
include(CMakePackageConfigHelpers)
set(GF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gestureflow)
install(EXPORT gestureflowTargets NAMESPACE gestureflow:: DESTINATION ${GF_CMAKE_DIR})
configure_package_config_file(cmake/gestureflowConfig.cmake.in ${PROJECT_BINARY_DIR}/gestureflowConfig.cmake
  INSTALL_DESTINATION ${GF_CMAKE_DIR} PATH_VARS GF_PLUGIN_SUBDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gestureflowConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gestureflowConfig.cmake ${PROJECT_BINARY_DIR}/gestureflowConfigVersion.cmake
  DESTINATION ${GF_CMAKE_DIR})
# The .pc file finds its prefix from where it lies (pkg-config's pcfiledir), so `cmake --install --prefix P` works.
string(REGEX REPLACE "[^/]+" ".." GF_PC_UP "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
configure_file(cmake/gestureflow.pc.in ${PROJECT_BINARY_DIR}/gestureflow.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/gestureflow.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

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
