add_executable(runtime_bench runtime_bench.cpp)
target_link_libraries(runtime_bench PRIVATE gestureflow_core benchmark::benchmark)
target_compile_definitions(runtime_bench PRIVATE GF_PLUGIN_DIR="${GF_PLUGIN_OUTPUT_DIR}")
add_dependencies(runtime_bench gf_basic)
# The short version runs in CI (a smoke run: figures are printed, not asserted — machines are noisy).
add_test(NAME runtime_bench_quick COMMAND runtime_bench --quick)
set_tests_properties(runtime_bench_quick PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "per-hop overhead")

add_executable(synth_bench synth_bench.cpp)
target_link_libraries(synth_bench PRIVATE gf_synth_render benchmark::benchmark)
add_test(NAME synth_bench_quick COMMAND synth_bench --quick)
set_tests_properties(synth_bench_quick PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "render medium")
