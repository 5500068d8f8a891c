add_executable(gestureflow
  gestureflow/main.cpp
  gestureflow/inspect.cpp
  gestureflow/synth_cmd.cpp
  gestureflow/soak_cmd.cpp
  gestureflow/bench_cmd.cpp
  gestureflow/bench_reference.cpp
  gestureflow/svg_plot.cpp
  gestureflow/train_cmd.cpp
  gestureflow/compare_cmd.cpp
  gestureflow/compare_report.cpp
  gestureflow/prepare.cpp
  gestureflow/run_summary.cpp
  gestureflow/new_plugin_cmd.cpp
  gestureflow/watch.cpp)
target_link_libraries(gestureflow PRIVATE gestureflow_core gestureflow_draw gestureflow_render CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(gestureflow PROPERTIES BUILD_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS gestureflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The robust pipeline's straight-line reference for `gestureflow bench` (tools/gestureflow/bench_robust_reference.hpp):
# a module the bench loads from <libdir>/gestureflow/bench when --pipelines names robust, since it links OpenCV's
# objdetect (and with it dnn, calib3d, BLAS) and libsvm, which the command does not.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc objdetect)
set(GF_BENCH_SUBDIR ${CMAKE_INSTALL_LIBDIR}/gestureflow/bench)
add_library(gf_bench_robust MODULE gestureflow/bench_robust_reference.cpp)
target_include_directories(gf_bench_robust SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${LIBSVM_INCLUDE_DIR})
target_link_libraries(gf_bench_robust PRIVATE opencv_core opencv_imgproc opencv_objdetect ${LIBSVM_LIBRARY})
set_target_properties(gf_bench_robust PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${GF_BENCH_SUBDIR})
install(TARGETS gf_bench_robust LIBRARY DESTINATION ${GF_BENCH_SUBDIR})
add_dependencies(gestureflow gf_bench_robust)
