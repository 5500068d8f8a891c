cmake_minimum_required(VERSION 3.25)
project(gestureflow VERSION 0.1.0 LANGUAGES CXX C)  # C: the DDS type code idlc generates (robots/ros2)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Hidden visibility by default: a plugin exports only its entry point, core only its API.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
add_compile_options(-Wall -Wextra)
# Only the libraries a binary uses become its dependencies (Debian's gcc does this by default, clang does not): the
# core and the command then do not load OpenCV's codec, video and GUI modules (gf/media.hpp loads them on use).
add_link_options(LINKER:--as-needed)
option(GF_WERROR "Treat warnings as errors" OFF)
if(GF_WERROR)
  add_compile_options(-Werror)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/core/cmake)  # FindROS1.cmake
# The build tree mirrors the install tree: bin/gestureflow finds its plugins in ../lib/gestureflow/plugins
# in both, so one search rule serves a build and an install.
set(GF_PLUGIN_SUBDIR ${CMAKE_INSTALL_LIBDIR}/gestureflow/plugins)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(GF_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/${GF_PLUGIN_SUBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# libdeflate: the PNG fast path's inflate (gf/png_decode.hpp), Debian's libdeflate-dev.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)

# gf_add_plugin(NAME [COMPONENT C] SOURCES...): one shared library per plugin folder, loaded at run time. COMPONENT
# is the install component, hence the .deb it ships in: `main` (gestureflow) unless given (`ros`: gestureflow-ros).
function(gf_add_plugin name)
  cmake_parse_arguments(GFP "" "COMPONENT" "" ${ARGN})
  if(NOT GFP_COMPONENT)
    set(GFP_COMPONENT main)
  endif()
  add_library(${name} MODULE ${GFP_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE gestureflow_core)
  set_target_properties(${name} PROPERTIES PREFIX "" OUTPUT_NAME ${name}
                        LIBRARY_OUTPUT_DIRECTORY ${GF_PLUGIN_OUTPUT_DIR})
  install(TARGETS ${name} LIBRARY DESTINATION ${GF_PLUGIN_SUBDIR} COMPONENT ${GFP_COMPONENT})
  set_property(GLOBAL APPEND PROPERTY GF_PLUGINS ${name})
  set_property(GLOBAL APPEND PROPERTY GF_COMPONENTS ${GFP_COMPONENT})
endfunction()
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME main)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(robots)
add_subdirectory(tools)
# Every plugin at once (tools/sanitize.sh builds them beside its suites).
get_property(GF_ALL_PLUGINS GLOBAL PROPERTY GF_PLUGINS)
add_custom_target(gf_plugins_all DEPENDS ${GF_ALL_PLUGINS})

option(GF_BUILD_TESTS "Build the test suites and benchmarks" ON)
if(GF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets (tests/fuzz): built by tools/fuzz.sh in a clang build of their own.
option(GF_BUILD_FUZZERS "Build the libFuzzer targets (clang, with -fsanitize=fuzzer-no-link in CMAKE_CXX_FLAGS)" OFF)
if(GF_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

install(DIRECTORY pipelines/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gestureflow/pipelines)
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/examples DESTINATION ${CMAKE_INSTALL_DOCDIR})

# Packaging: `cpack -G DEB` (in the build folder) makes gestureflow_<version>_<arch>.deb (the command, core, the
# SDK, every plugin that needs no ROS, the pipelines) and, where the ROS bridges were built, gestureflow-ros_...deb
# (RosTwistPublisher, RosbagSource, Ros2TwistPublisher), so the main package does not pull in ROS 1's libraries.
# Their dependencies are the Debian library packages the binaries link, found by dpkg-shlibdeps; the SDK's -dev
# packages are recommended.
set(CPACK_PACKAGE_NAME gestureflow)
set(CPACK_PACKAGE_VENDOR "the gestureflow authors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "camera hand gestures to robot motion: YAML pipelines of plugins, two papers reproduced")
set(CPACK_PACKAGE_CONTACT "gestureflow developers <gestureflow@localhost>")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
get_property(GF_ALL_COMPONENTS GLOBAL PROPERTY GF_COMPONENTS)
list(APPEND GF_ALL_COMPONENTS main)
list(REMOVE_DUPLICATES GF_ALL_COMPONENTS)
set(CPACK_COMPONENTS_ALL ${GF_ALL_COMPONENTS})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_MAIN_PACKAGE_NAME gestureflow)
set(CPACK_DEBIAN_MAIN_PACKAGE_RECOMMENDS "libopencv-dev, libyaml-cpp-dev, libspdlog-dev, cmake, opencv-data")
set(CPACK_DEBIAN_MAIN_DESCRIPTION "gestureflow turns a camera's view of a hand into robot motion.\n Pipelines are YAML graphs of shared-library plugins; ships P1 (skin + SVM, NAO) and P2\n (rules, TurtleBot), simulated robots, compare reports, and the SDK to build plugins\n (find_package(gestureflow), pkg-config gestureflow).")
set(CPACK_COMPONENT_MAIN_DESCRIPTION "${CPACK_DEBIAN_MAIN_DESCRIPTION}")
set(CPACK_DEBIAN_ROS_PACKAGE_NAME gestureflow-ros)
set(CPACK_DEBIAN_ROS_PACKAGE_DEPENDS "gestureflow (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_ROS_DESCRIPTION "gestureflow's ROS bridges.\n RosTwistPublisher and RosbagSource (ROS 1) and Ros2TwistPublisher (ROS 2 over Cyclone DDS) plugins\n for gestureflow.")
# The ROS plugins link libgestureflow_core from the main package: dpkg-shlibdeps finds it in the staging tree.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${CMAKE_BINARY_DIR}/lib)
include(CPack)
