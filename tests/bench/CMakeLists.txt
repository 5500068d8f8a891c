add_executable(runtime_bench runtime_bench.cpp)
target_link_libraries(runtime_bench PRIVATE gestureflow_core benchmark::benchmark)
target_compile_definitions(runtime_bench PRIVATE GF_PLUGIN_DIR="${GF_PLUGIN_OUTPUT_DIR}")
add_dependencies(runtime_bench gf_basic)
# The short version runs in CI (a smoke run: figures are printed, not asserted — machines are noisy).
add_test(NAME runtime_bench_quick COMMAND runtime_bench --quick)
set_tests_properties(runtime_bench_quick PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "per-hop overhead")

add_executable(synth_bench synth_bench.cpp)
target_link_libraries(synth_bench PRIVATE gestureflow_render benchmark::benchmark)
add_test(NAME synth_bench_quick COMMAND synth_bench --quick)
set_tests_properties(synth_bench_quick PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "render medium")

add_executable(p2_bench p2_bench.cpp
  ${PROJECT_SOURCE_DIR}/plugins/skin/skin_rgb_hsv_node.cpp
  ${PROJECT_SOURCE_DIR}/plugins/gating/region_gate_p2_node.cpp
  ${PROJECT_SOURCE_DIR}/plugins/gating/binary_ops.cpp
  ${PROJECT_SOURCE_DIR}/plugins/features/pixel_transition_count_node.cpp)
target_include_directories(p2_bench PRIVATE ${PROJECT_SOURCE_DIR}/plugins/skin ${PROJECT_SOURCE_DIR}/plugins/gating
  ${PROJECT_SOURCE_DIR}/plugins/features)
target_link_libraries(p2_bench PRIVATE gestureflow_core gestureflow_render benchmark::benchmark)
target_compile_definitions(p2_bench PRIVATE GF_PLUGIN_DIR="${GF_PLUGIN_OUTPUT_DIR}")
add_dependencies(p2_bench gf_skin gf_gating gf_features gf_classifiers)
add_test(NAME p2_bench_quick COMMAND p2_bench --quick)
set_tests_properties(p2_bench_quick PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "graph \\(threads: 0\\)")

add_executable(p1_bench p1_bench.cpp
  ${PROJECT_SOURCE_DIR}/plugins/gating/region_gate_p1_node.cpp
  ${PROJECT_SOURCE_DIR}/plugins/gating/binary_ops.cpp
  ${PROJECT_SOURCE_DIR}/plugins/features/contour_hu_fingertips_node.cpp)
target_include_directories(p1_bench PRIVATE ${PROJECT_SOURCE_DIR}/plugins/gating ${PROJECT_SOURCE_DIR}/plugins/features)
target_link_libraries(p1_bench PRIVATE gestureflow_core gestureflow_render gf_skin_model gf_learn benchmark::benchmark)
target_compile_definitions(p1_bench PRIVATE GF_PLUGIN_DIR="${GF_PLUGIN_OUTPUT_DIR}")
add_dependencies(p1_bench gf_skin gf_gating gf_features gf_classifiers)
add_test(NAME p1_bench_quick COMMAND p1_bench --quick)
set_tests_properties(p1_bench_quick PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "P1 training")

add_executable(robot_bench robot_bench.cpp)
target_link_libraries(robot_bench PRIVATE gestureflow_core gf_diff_drive)
target_compile_definitions(robot_bench PRIVATE GF_PLUGIN_DIR="${GF_PLUGIN_OUTPUT_DIR}")
add_dependencies(robot_bench gf_policy gf_turtlebot)
add_test(NAME robot_bench_quick COMMAND robot_bench --quick)
set_tests_properties(robot_bench_quick PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "frame -> command")

add_executable(robust_bench robust_bench.cpp)
target_include_directories(robust_bench PRIVATE ${PROJECT_SOURCE_DIR}/plugins/classifiers ${PROJECT_SOURCE_DIR}/tools/gestureflow)
target_link_libraries(robust_bench PRIVATE gestureflow_core gestureflow_render gf_robust_model gf_learn benchmark::benchmark)
target_compile_definitions(robust_bench PRIVATE GF_PLUGIN_DIR="${GF_PLUGIN_OUTPUT_DIR}")
add_dependencies(robust_bench gf_robust gf_skin gf_gating gf_features gf_classifiers)
add_test(NAME robust_bench_quick COMMAND robust_bench --quick)
set_tests_properties(robust_bench_quick PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "robust graph \\(threads: 0\\)")

add_executable(nao_bench nao_bench.cpp)
target_link_libraries(nao_bench PRIVATE gf_nao_sim)
add_test(NAME nao_bench_quick COMMAND nao_bench --quick)
set_tests_properties(nao_bench_quick PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "NaoBullet real-time factor")

add_executable(decode_bench decode_bench.cpp)
target_link_libraries(decode_bench PRIVATE gestureflow_core gestureflow_render benchmark::benchmark)
add_test(NAME decode_bench_quick COMMAND decode_bench --quick)
set_tests_properties(decode_bench_quick PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "the same pixels, checked")
