find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# In the sanitizer builds (tools/san_configure.sh, tools/sanitize.sh --thread) the tests' own code is compiled at -O0:
# half the compile time of -O1, on the longest path of a CI run. What the sanitizers are there to check, the core,
# the plugins and the command, keeps the build's -O1. (The fuzz targets are not in this folder.)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  add_compile_options(-O0)
endif()

set(GF_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
set(GF_BROKEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/broken_plugins)

# What every suite is told: the source tree, the plugin folders and the command under test.
function(gf_test_definitions target)
  target_compile_definitions(${target} PRIVATE
    GF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GF_PLUGIN_DIR="${GF_PLUGIN_OUTPUT_DIR}"
    GF_TEST_PLUGIN_DIR="${GF_TEST_PLUGIN_DIR}"
    GF_BROKEN_DIR="${GF_BROKEN_DIR}"
    GF_CLI="$<TARGET_FILE:gestureflow>")
endfunction()

# Test-only node types, in their own folder (never on the default search path).
add_library(gf_test_nodes MODULE plugins/test_nodes_plugin.cpp)
target_link_libraries(gf_test_nodes PRIVATE gestureflow_core)
set_target_properties(gf_test_nodes PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${GF_TEST_PLUGIN_DIR})

# Deliberately broken plugins, each in its own folder so a test can load exactly one.
set(GF_BROKEN_TARGETS)
foreach(b wrong_abi wrong_build no_entry dup_type throws crashes)
  add_library(gf_broken_${b} MODULE broken_plugins/${b}.cpp)
  target_link_libraries(gf_broken_${b} PRIVATE gestureflow_core)
  set_target_properties(gf_broken_${b} PROPERTIES PREFIX "" OUTPUT_NAME gf_${b}
                        LIBRARY_OUTPUT_DIRECTORY ${GF_BROKEN_DIR}/${b})
  list(APPEND GF_BROKEN_TARGETS gf_broken_${b})
endforeach()
file(MAKE_DIRECTORY ${GF_BROKEN_DIR}/not_a_library)
file(WRITE ${GF_BROKEN_DIR}/not_a_library/gf_not_a_library.so "this is a text file, not a shared library\n")

add_executable(core_tests
  core/test_env.cpp
  core/packet_test.cpp
  core/registry_loader_test.cpp
  core/graph_config_test.cpp
  core/scheduler_test.cpp
  core/basic_nodes_test.cpp
  core/cli_test.cpp
  core/metrics_test.cpp
  core/image_pool_test.cpp)
target_link_libraries(core_tests PRIVATE gestureflow_testing GTest::gtest GTest::gtest_main)
gf_test_definitions(core_tests)
add_dependencies(core_tests gestureflow gf_basic gf_test_nodes ${GF_BROKEN_TARGETS})
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

add_subdirectory(bench)

# The bad-input catalogue (docs/reliability.md's table, run as written).
add_executable(bad_input_tests core/test_env.cpp bad_inputs/bad_inputs_test.cpp)
target_include_directories(bad_input_tests PRIVATE core)
target_link_libraries(bad_input_tests PRIVATE gestureflow_testing nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
gf_test_definitions(bad_input_tests)
add_dependencies(bad_input_tests gestureflow ${GF_BROKEN_TARGETS})
get_property(GF_ALL_PLUGINS_BI GLOBAL PROPERTY GF_PLUGINS)
add_dependencies(bad_input_tests ${GF_ALL_PLUGINS_BI})
gtest_discover_tests(bad_input_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Every gestureflow command of the README, run as written (minutes: its own ctest entry, a long timeout).
add_executable(readme_tests core/test_env.cpp readme/readme_test.cpp)
target_include_directories(readme_tests PRIVATE core)
target_link_libraries(readme_tests PRIVATE gestureflow_testing GTest::gtest GTest::gtest_main)
gf_test_definitions(readme_tests)
target_compile_definitions(readme_tests PRIVATE GF_BIN_DIR="$<TARGET_FILE_DIR:gestureflow>")
add_dependencies(readme_tests gestureflow gestureflow-nao-sweep)
get_property(GF_ALL_PLUGINS GLOBAL PROPERTY GF_PLUGINS)
add_dependencies(readme_tests ${GF_ALL_PLUGINS})
gtest_discover_tests(readme_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800)

# Sources, datasets, synth and sinks.
add_executable(io_tests
  core/test_env.cpp
  io/io_env.cpp
  io/sources_test.cpp
  io/synth_test.cpp
  io/sinks_test.cpp
  io/media_test.cpp
  io/png_decode_test.cpp)
target_include_directories(io_tests PRIVATE core)
target_link_libraries(io_tests PRIVATE gestureflow_testing gestureflow_render gestureflow_draw GTest::gtest GTest::gtest_main
  PkgConfig::LIBDEFLATE)
gf_test_definitions(io_tests)
add_dependencies(io_tests gestureflow gf_basic gf_sources gf_video gf_synth gf_sinks gf_test_nodes)
gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# RosbagSource, where ROS 1 is installed (tools/install_deps.sh --with-ros; CI installs it).
if(GF_ROS_FOUND)
  add_executable(ros_tests ros/rosbag_source_test.cpp)
  set_target_properties(ros_tests PROPERTIES CXX_STANDARD 17)
  target_link_libraries(ros_tests PRIVATE gestureflow_core gf_ros_deps GTest::gtest GTest::gtest_main)
  target_compile_definitions(ros_tests PRIVATE GF_PLUGIN_DIR="${GF_PLUGIN_OUTPUT_DIR}"
    GF_CLI="$<TARGET_FILE:gestureflow>" GF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(ros_tests gf_rosbag gestureflow gf_sources gf_video gf_synth gf_skin gf_gating gf_features gf_classifiers)
  gtest_discover_tests(ros_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
else()
  message(STATUS "ROS 1 not found: the RosbagSource tests are not built (tools/install_deps.sh --with-ros)")
endif()

# RosTwistPublisher against a roscore the test starts on a free loopback port.
if(GF_ROSCPP_FOUND)
  add_executable(ros_twist_tests ros/twist_publisher_test.cpp)
  set_target_properties(ros_twist_tests PROPERTIES CXX_STANDARD 17)
  target_link_libraries(ros_twist_tests PRIVATE gf_roscpp_deps GTest::gtest GTest::gtest_main)
  target_compile_definitions(ros_twist_tests PRIVATE GF_CLI="$<TARGET_FILE:gestureflow>"
    GF_TEST_PLUGIN_DIR="${GF_TEST_PLUGIN_DIR}" GF_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(ros_twist_tests gestureflow gf_ros gf_policy gf_test_nodes)
  gtest_discover_tests(ros_twist_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
endif()

# The paper pipelines' nodes (linked from their sources, so the tests reach the plain functions too).
add_executable(pipeline_tests
  core/test_env.cpp
  io/io_env.cpp
  pipelines/digits_eval.cpp
  pipelines/p2_test.cpp
  pipelines/p1_skin_test.cpp
  pipelines/p1_gate_test.cpp
  pipelines/p1_features_test.cpp
  pipelines/p1_classifier_test.cpp
  pipelines/steady_state_alloc_test.cpp
  ${PROJECT_SOURCE_DIR}/plugins/skin/skin_rgb_hsv_node.cpp
  ${PROJECT_SOURCE_DIR}/plugins/gating/region_gate_p2_node.cpp
  ${PROJECT_SOURCE_DIR}/plugins/gating/region_gate_p1_node.cpp
  ${PROJECT_SOURCE_DIR}/plugins/gating/binary_ops.cpp
  ${PROJECT_SOURCE_DIR}/plugins/features/pixel_transition_count_node.cpp
  ${PROJECT_SOURCE_DIR}/plugins/features/contour_hu_fingertips_node.cpp)
target_include_directories(pipeline_tests PRIVATE core io ${PROJECT_SOURCE_DIR}/plugins/skin
  ${PROJECT_SOURCE_DIR}/plugins/gating ${PROJECT_SOURCE_DIR}/plugins/features
  ${PROJECT_SOURCE_DIR}/plugins/classifiers)
target_link_libraries(pipeline_tests PRIVATE gestureflow_testing gf_skin_model gestureflow_render gf_learn
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
gf_test_definitions(pipeline_tests)
add_dependencies(pipeline_tests gestureflow gf_basic gf_sources gf_video gf_synth gf_sinks gf_skin gf_gating gf_features
  gf_classifiers gf_test_nodes)
gtest_discover_tests(pipeline_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# gestureflow compare end to end (and its HTML page in headless Chromium, where installed).
add_executable(compare_tests core/test_env.cpp io/io_env.cpp compare/compare_test.cpp compare/bench_cli_test.cpp
  compare/svg_plot_test.cpp ${PROJECT_SOURCE_DIR}/tools/gestureflow/svg_plot.cpp)
target_include_directories(compare_tests PRIVATE core io ${PROJECT_SOURCE_DIR}/tools/gestureflow)
target_link_libraries(compare_tests PRIVATE gestureflow_testing nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
gf_test_definitions(compare_tests)
# BenchRobust.* runs the robust pipeline (gf_robust; the command brings the bench's robust reference module), under
# ThreadSanitizer too, whose build has the robust plugin for robust_tests anyway.
add_dependencies(compare_tests gestureflow gf_basic gf_sources gf_video gf_synth gf_sinks gf_skin gf_gating gf_features
  gf_classifiers gf_robust)
gtest_discover_tests(compare_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Gestures to commands, and the robot backends.
add_executable(robot_tests core/test_env.cpp io/io_env.cpp robots/policy_test.cpp robots/turtlebot_test.cpp robots/nao_test.cpp
  robots/side_by_side_test.cpp robots/stop_test.cpp)
target_include_directories(robot_tests PRIVATE core io ${PROJECT_SOURCE_DIR}/robots/common)
target_link_libraries(robot_tests PRIVATE gestureflow_testing gf_diff_drive gf_nao_sim GTest::gtest GTest::gtest_main)
gf_test_definitions(robot_tests)
add_dependencies(robot_tests gestureflow gf_basic gf_policy gf_turtlebot gf_nao gf_test_nodes gf_synth gf_skin gf_gating gf_features
  gf_classifiers gf_sinks gf_sources gf_video gestureflow-nao-sweep)
gtest_discover_tests(robot_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The robust plugin: its model code directly, its nodes through the registry, its pipelines end to end.
add_executable(robust_tests core/test_env.cpp io/io_env.cpp pipelines/digits_eval.cpp robust/robust_nodes_test.cpp
  robust/robust_pipeline_test.cpp robust/landmarks_test.cpp)
target_include_directories(robust_tests PRIVATE core io pipelines ${PROJECT_SOURCE_DIR}/plugins/robust)
target_link_libraries(robust_tests PRIVATE gestureflow_testing gf_robust_model gestureflow_render nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main)
gf_test_definitions(robust_tests)
add_dependencies(robust_tests gestureflow gf_basic gf_sources gf_video gf_synth gf_sinks gf_skin gf_gating gf_features
  gf_classifiers gf_policy gf_turtlebot gf_robust)
gtest_discover_tests(robust_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# Stored expectations: every shipped pipeline's per-frame results, before and after a refactor.
add_executable(expectations_tests core/test_env.cpp io/io_env.cpp expectations/expectations_test.cpp)
target_include_directories(expectations_tests PRIVATE core io)
target_link_libraries(expectations_tests PRIVATE gestureflow_testing nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
gf_test_definitions(expectations_tests)
get_property(GF_ALL_PLUGINS GLOBAL PROPERTY GF_PLUGINS)
add_dependencies(expectations_tests gestureflow ${GF_ALL_PLUGINS})
gtest_discover_tests(expectations_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Plugin API 2 from the outside: two plugins built from core headers only (a trainable k-NN classifier with a
# packet type of its own, and a node of another plugin that reads that type), trained and compared by the
# unchanged command; and the guards that keep the command free of plugin code and node type names.
set(GF_SDK_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/sdk_plugins)
foreach(p knn neighbour_vote)
  add_library(gf_test_${p} MODULE plugins/${p}_plugin.cpp)
  target_link_libraries(gf_test_${p} PRIVATE gestureflow_core)
  set_target_properties(gf_test_${p} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${GF_SDK_PLUGIN_DIR})
endforeach()
# ... and one that reuses the name "Neighbours" for another struct (in its own folder: it must be refused).
add_library(gf_test_alias MODULE plugins/alias_plugin.cpp)
target_link_libraries(gf_test_alias PRIVATE gestureflow_core)
set_target_properties(gf_test_alias PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/alias_plugin)
get_property(GF_ALL_PLUGINS GLOBAL PROPERTY GF_PLUGINS)
set(GF_PLUGIN_LINKS "")
foreach(p ${GF_ALL_PLUGINS})
  list(APPEND GF_PLUGIN_LINKS ${p} "$<TARGET_PROPERTY:${p},LINK_LIBRARIES>")
endforeach()
add_executable(sdk_tests core/test_env.cpp io/io_env.cpp sdk/plugin_api_test.cpp)
target_include_directories(sdk_tests PRIVATE core io)
target_link_libraries(sdk_tests PRIVATE gestureflow_testing nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
gf_test_definitions(sdk_tests)
target_compile_definitions(sdk_tests PRIVATE
  GF_SDK_PLUGIN_DIR="${GF_SDK_PLUGIN_DIR}"
  GF_ALIAS_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/alias_plugin"
  GF_LINK_LISTS="${CMAKE_CURRENT_BINARY_DIR}/link_lists.txt")
# What the command links and what the plugins are and link, one line each (read by the guard test).
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/link_lists.txt CONTENT
  "$<JOIN:$<TARGET_PROPERTY:gestureflow,LINK_LIBRARIES>,,>\n$<JOIN:${GF_PLUGIN_LINKS},,>\n")
add_dependencies(sdk_tests gestureflow gf_test_knn gf_test_neighbour_vote gf_test_alias ${GF_ALL_PLUGINS})
gtest_discover_tests(sdk_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Typed ports: a wrong payload type does not compile (and the right one does, with the same flags).
get_target_property(GF_CORE_INCLUDES gestureflow_core INTERFACE_INCLUDE_DIRECTORIES)
set(GF_CHECK_FLAGS "-std=c++20")
foreach(d ${GF_CORE_INCLUDES} ${OpenCV_INCLUDE_DIRS})
  string(REGEX REPLACE "^\\$<BUILD_INTERFACE:(.*)>$" "\\1" d "${d}")
  if(NOT d MATCHES "^\\$<")
    string(APPEND GF_CHECK_FLAGS " -I${d}")
  endif()
endforeach()
add_test(NAME TypedPorts.AWrongPayloadTypeDoesNotCompile
  COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DFLAGS=${GF_CHECK_FLAGS}"
          -DGOOD=${CMAKE_CURRENT_SOURCE_DIR}/sdk/typed_ports_good.cpp -DBAD=${CMAKE_CURRENT_SOURCE_DIR}/sdk/typed_ports_bad.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk/compile_check.cmake)

# The installed SDK end to end (tests/sdk/installed_sdk_test.sh): install, the example plugin and a new-plugin
# scaffold built against the install with g++ and clang++, pkg-config, the main job from the installed tree, the .deb.
add_test(NAME InstalledSdk.ExampleScaffoldPkgConfigMainJobAndDeb
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk/installed_sdk_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(InstalledSdk.ExampleScaffoldPkgConfigMainJobAndDeb PROPERTIES TIMEOUT 900)

# Ros2TwistPublisher against a Cyclone DDS subscriber inside the test (loopback only).
if(GF_CYCLONEDDS_FOUND)
  add_executable(ros2_tests ros2/ros2_twist_test.cpp)
  target_link_libraries(ros2_tests PRIVATE gf_ros2_twist_idl CycloneDDS::ddsc GTest::gtest GTest::gtest_main)
  target_compile_definitions(ros2_tests PRIVATE GF_CLI="$<TARGET_FILE:gestureflow>"
    GF_TEST_PLUGIN_DIR="${GF_TEST_PLUGIN_DIR}" GF_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(ros2_tests gestureflow gf_ros2 gf_policy gf_test_nodes)
  gtest_discover_tests(ros2_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endif()

# Fuzzing (tools/fuzz.sh, tests/fuzz): a clang build of the fuzz targets in build/fuzz, then GF_FUZZ_SECONDS per
# target (CI: 60). `bash tools/fuzz.sh TARGET SECONDS` runs longer ones by hand.
set(GF_FUZZ_SECONDS 60 CACHE STRING "seconds per fuzz target in the test suite (0: no fuzz tests)")
find_program(GF_CLANGXX clang++)
file(GLOB GF_LIBFUZZER /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a)
if(GF_CLANGXX AND GF_LIBFUZZER AND GF_FUZZ_SECONDS GREATER 0)
  add_test(NAME fuzz_build COMMAND bash tools/fuzz.sh --build WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The sanitizer chain (fuzz_build, asan_build, then the asan_ suites) is the longest path of the run. A COST above
  # every other test's (ctest runs in descending cost; a fresh clone has no timings) runs each link as soon as the
  # one before is done: without it the asan_ suites, the longest tests, waited for every other test (by number)
  # and ran as a tail on a half-idle machine.
  set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP fuzz TIMEOUT 2400 COST 10000
    ENVIRONMENT "FUZZ_BUILD_DIR=${CMAKE_BINARY_DIR}/fuzz")
  foreach(t pipeline_yaml manifest model label_track image_decode tflite)
    add_test(NAME fuzz_${t} COMMAND bash tools/fuzz.sh ${t} ${GF_FUZZ_SECONDS} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(fuzz_${t} PROPERTIES FIXTURES_REQUIRED fuzz TIMEOUT 900
      ENVIRONMENT "FUZZ_BUILD_DIR=${CMAKE_BINARY_DIR}/fuzz" PASS_REGULAR_EXPRESSION "executions, coverage")
  endforeach()
  # ASan + UBSan over every suite (tools/sanitize.sh --quick: without the few long end-to-end tests), in the same
  # build: asan_build adds the suites, the command and the plugins to what fuzz_build compiled, then one test per suite.
  # The long ones (`tools/sanitize.sh --long`, by hand) would take the run past an hour on 2 cores (docs/reliability.md).
  add_test(NAME asan_build COMMAND bash tools/sanitize.sh --quick --build-only WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(asan_build PROPERTIES FIXTURES_REQUIRED fuzz FIXTURES_SETUP asan TIMEOUT 3000 COST 9000
    ENVIRONMENT "SANITIZE_BUILD_DIR=${CMAKE_BINARY_DIR}/fuzz;CI=true")
  foreach(s core_tests io_tests pipeline_tests robot_tests compare_tests robust_tests expectations_tests bad_input_tests
            sdk_tests ros_tests ros_twist_tests ros2_tests)
    if(TARGET ${s})
      add_test(NAME asan_${s} COMMAND bash tools/sanitize.sh --quick --no-build ${s} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      set_tests_properties(asan_${s} PROPERTIES FIXTURES_REQUIRED asan TIMEOUT 2400 COST 5000
        ENVIRONMENT "SANITIZE_BUILD_DIR=${CMAKE_BINARY_DIR}/fuzz;CI=true" PASS_REGULAR_EXPRESSION "sanitize: address: clean")
    endif()
  endforeach()
  foreach(s ros_twist_tests ros2_tests)  # paced by the wall clock, as their own suites
    if(TARGET ${s})
      set_tests_properties(asan_${s} PROPERTIES RUN_SERIAL TRUE)
    endif()
  endforeach()
else()
  message(STATUS "fuzz and ASan tests: skipped (they need clang++ with libFuzzer: apt-get install clang)")
endif()

# Soak (gestureflow soak): the side-by-side graph on endless synthetic input, 2 minutes here (30 by hand:
# `gestureflow soak --minutes 30`); alone on the machine, so its latency-drift check is not the other tests' load.
add_test(NAME soak_short COMMAND gestureflow soak --minutes 2 --sample 10 --warmup 40 --json ${CMAKE_BINARY_DIR}/soak_short.json
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(soak_short PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "soak: passed")

# ThreadSanitizer (tools/sanitize.sh --thread) over the scheduler's, the robots', compare's, decoding's, training's
# and the robust pipeline's threaded tests (the filters are in tests/tsan_suites.txt), in build/tsan: one fixture builds the three suites, the command and the
# plugins they load, then a test per suite. Started early too (COST), like the ASan chain.
add_test(NAME tsan_build COMMAND bash tools/sanitize.sh --thread --build-only WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tsan_build PROPERTIES FIXTURES_SETUP tsan TIMEOUT 3000 COST 8000
  ENVIRONMENT "SANITIZE_BUILD_DIR=${CMAKE_BINARY_DIR}/tsan;CI=true")
foreach(s scheduler:core_tests robot_tests:robot_tests compare_tests:compare_tests io_tests:io_tests
          training:pipeline_tests robust:robust_tests)
  string(REPLACE ":" ";" pair ${s})
  list(GET pair 0 name)
  list(GET pair 1 suite)
  add_test(NAME tsan_${name} COMMAND bash tools/sanitize.sh --thread --no-build ${suite} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(tsan_${name} PROPERTIES FIXTURES_REQUIRED tsan TIMEOUT 1500 COST 4000
    ENVIRONMENT "SANITIZE_BUILD_DIR=${CMAKE_BINARY_DIR}/tsan;CI=true" PASS_REGULAR_EXPRESSION "sanitize: thread: clean")
endforeach()
