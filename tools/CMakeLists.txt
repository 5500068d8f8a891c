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
