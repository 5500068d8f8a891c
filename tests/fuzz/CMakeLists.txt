# libFuzzer targets: configured by tools/fuzz.sh in their own clang build (GF_BUILD_FUZZERS=ON, CMAKE_CXX_FLAGS with
# -fsanitize=fuzzer-no-link,address,undefined, so the project's code is instrumented and every target links
# libFuzzer's main). One target per input format the project parses.
set(GF_FUZZ_TARGETS pipeline_yaml manifest model label_track image_decode tflite)
foreach(t ${GF_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE gestureflow_core)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_model PRIVATE gf_learn)
target_link_libraries(fuzz_image_decode PRIVATE PkgConfig::LIBDEFLATE)
target_link_libraries(fuzz_tflite PRIVATE gf_robust_model)
target_include_directories(fuzz_tflite PRIVATE ${PROJECT_SOURCE_DIR}/tests/robust)
target_compile_definitions(fuzz_pipeline_yaml PRIVATE GF_FUZZ_PLUGIN_DIR="${GF_PLUGIN_OUTPUT_DIR}")
add_dependencies(fuzz_pipeline_yaml gf_basic gf_policy)
add_custom_target(fuzzers DEPENDS fuzz_pipeline_yaml fuzz_manifest fuzz_model fuzz_label_track fuzz_image_decode fuzz_tflite)
