add_executable(gestureflow
  gestureflow/main.cpp
  gestureflow/inspect.cpp
  gestureflow/synth_cmd.cpp
  gestureflow/fit_skin_cmd.cpp
  gestureflow/train_cmd.cpp
  gestureflow/compare_cmd.cpp
  gestureflow/compare_report.cpp
  gestureflow/prepare.cpp)
target_link_libraries(gestureflow PRIVATE gestureflow_core CLI11::CLI11 gf_synth_render gf_skin_model gf_learn gf_overlay nlohmann_json::nlohmann_json)
set_target_properties(gestureflow PROPERTIES BUILD_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS gestureflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
