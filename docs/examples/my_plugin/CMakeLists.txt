# An outside plugin for gestureflow, built against an installed gestureflow with nothing but find_package:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<gestureflow prefix> && cmake --build build && ctest --test-dir build
#   GESTUREFLOW_PLUGIN_PATH=build gestureflow inspect ConvexityFingerCount
cmake_minimum_required(VERSION 3.25)
project(my_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(gestureflow 0.1 REQUIRED)

# The plugin: my_plugin.so, one node type (ConvexityFingerCount).
gestureflow_add_plugin(my_plugin convexity_count.cpp)

# Its test, on the installed one-node harness (gestureflow::testing) and GoogleTest.
find_package(GTest REQUIRED)
enable_testing()
add_executable(my_plugin_test convexity_count_test.cpp convexity_count.cpp)
target_link_libraries(my_plugin_test PRIVATE gestureflow::testing GTest::gtest GTest::gtest_main)
add_test(NAME my_plugin_test COMMAND my_plugin_test)
