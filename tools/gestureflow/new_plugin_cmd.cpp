#include "new_plugin_cmd.hpp"

#include <filesystem>
#include <iostream>
#include <regex>

#include "gf/files.hpp"

namespace fs = std::filesystem;

namespace gf::cli {
namespace {

std::string fill(std::string text, const std::string& name, const std::string& type) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"@NAME@", name}, {"@TYPE@", type}})
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
      text.replace(at, key.size(), value);
  return text;
}

std::string camel(const std::string& name) {
  std::string out;
  bool up = true;
  for (char c : name) {
    if (c == '_') {
      up = true;
      continue;
    }
    out += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    up = false;
  }
  return out;
}

constexpr const char* kCMake = R"TPL(# @NAME@: a gestureflow plugin (scaffolded by `gestureflow new-plugin @NAME@`).
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<gestureflow prefix> && cmake --build build && ctest --test-dir build
#   GESTUREFLOW_PLUGIN_PATH=build gestureflow inspect @TYPE@
cmake_minimum_required(VERSION 3.25)
project(@NAME@ LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(gestureflow 0.1 REQUIRED)
gestureflow_add_plugin(@NAME@ @NAME@.cpp)

find_package(GTest REQUIRED)
enable_testing()
add_executable(@NAME@_test @NAME@_test.cpp @NAME@.cpp)
target_link_libraries(@NAME@_test PRIVATE gestureflow::testing GTest::gtest GTest::gtest_main)
add_test(NAME @NAME@_test COMMAND @NAME@_test)
)TPL";

constexpr const char* kHeader = R"TPL(#pragma once
// @TYPE@ — a mask of the frame's bright pixels: MASK = 255 where grey(FRAME) > threshold. Replace process() with
// your own step; declare its ports and params as below (docs/plugins.md of gestureflow).
//
// Inputs:  FRAME (Frame)
// Outputs: MASK (Mask)
// Params:  threshold int [0, 255] = 128
#include "gf/param_schema.hpp"
#include "gf/port.hpp"

namespace @NAME@ {

struct Params {
  int threshold = 128;
  static const gf::ParamSchema<Params>& schema();
};

class @TYPE@ : public gf::Node {
 public:
  static constexpr gf::In<gf::Frame> kFrame{"FRAME", "the camera frame"};
  static constexpr gf::Out<gf::Mask> kMask{"MASK", "255 where the frame is brighter than threshold"};
  static gf::NodeSpec spec();
  gf::Status open(const gf::Params& p) override;
  gf::Status process(gf::ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace @NAME@
)TPL";

constexpr const char* kSource = R"TPL(#include "@NAME@.hpp"

#include <opencv2/imgproc.hpp>

#include "gf/plugin.hpp"

namespace @NAME@ {

const gf::ParamSchema<Params>& Params::schema() {
  static const auto s = gf::ParamSchema<Params>::build([](auto& d) {
    d.field(&Params::threshold, "threshold", "grey level above which a pixel is on").range(0, 255);
  });
  return s;
}

gf::NodeSpec @TYPE@::spec() {
  gf::NodeSpec s;
  s.type = "@TYPE@";
  s.summary = "Mask of the frame's bright pixels (scaffolded by gestureflow new-plugin)";
  s.input(kFrame).output(kMask).params_from(Params::schema());
  s.example = "- id: bright\n  type: @TYPE@\n  params: {threshold: 128}\n  inputs: {FRAME: frames}\n  outputs: {MASK: mask}";
  return s;
}

gf::Status @TYPE@::open(const gf::Params& p) {
  p_ = Params::schema().read(p);
  return gf::Status::ok();
}

gf::Status @TYPE@::process(gf::ProcessContext& ctx) {
  const gf::Frame& f = ctx.in(kFrame);
  cv::Mat grey;
  cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
  gf::Mask m;
  cv::threshold(grey, m.mask, p_.threshold, 255, cv::THRESH_BINARY);
  ctx.emit(kMask, std::move(m));
  return gf::Status::ok();
}

}  // namespace @NAME@

static void register_nodes(gf::Registrar& r) { r.add<@NAME@::@TYPE@>(); }
GF_PLUGIN("@NAME@", "0.1.0", register_nodes)
)TPL";

constexpr const char* kTest = R"TPL(// @TYPE@ against plain OpenCV, on the one-node harness (gestureflow::testing).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "@NAME@.hpp"
#include "node_runner.hpp"

namespace {
std::unique_ptr<gf::Node> make() { return std::make_unique<@NAME@::@TYPE@>(); }
}  // namespace

TEST(@TYPE@, MatchesCvThreshold) {
  cv::Mat img(48, 64, CV_8UC3);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));
  gf::testing::NodeRunner r(@NAME@::@TYPE@::spec(), make, "{threshold: 100}");
  ASSERT_TRUE(r.ok()) << r.error();
  r.push("FRAME", gf::Frame{img, "test", std::nullopt, {}});
  ASSERT_TRUE(r.run().is_ok());
  cv::Mat grey, expect;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, expect, 100, 255, cv::THRESH_BINARY);
  EXPECT_EQ(cv::norm(r.last<gf::Mask>("MASK").mask, expect, cv::NORM_INF), 0);
}

TEST(@TYPE@, RefusesAThresholdOutOfRange) {
  gf::testing::NodeRunner r(@NAME@::@TYPE@::spec(), make, "{threshold: 300}");
  EXPECT_FALSE(r.ok());
}
)TPL";

constexpr const char* kReadme = R"TPL(# @NAME@

A gestureflow plugin with one node type, `@TYPE@`, scaffolded by `gestureflow new-plugin @NAME@`.

```sh
cmake -S . -B build -DCMAKE_PREFIX_PATH=<where gestureflow is installed>
cmake --build build && ctest --test-dir build --output-on-failure
GESTUREFLOW_PLUGIN_PATH=build gestureflow inspect @TYPE@
cmake --install build --prefix <where gestureflow is installed>   # into the plugin folder gestureflow searches
```
)TPL";

}  // namespace

std::vector<std::pair<std::string, std::string>> scaffold_files(const std::string& name, const std::string& type) {
  return {{"CMakeLists.txt", fill(kCMake, name, type)},
          {name + ".hpp", fill(kHeader, name, type)},
          {name + ".cpp", fill(kSource, name, type)},
          {name + "_test.cpp", fill(kTest, name, type)},
          {"README.md", fill(kReadme, name, type)}};
}

std::function<int()> add_new_plugin_command(CLI::App& app) {
  struct Args {
    std::string name, dir, type;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("new-plugin",
                               "Write a plugin folder (CMake project, one node type, its test) that builds against the "
                               "installed gestureflow (find_package(gestureflow)) and passes its own test");
  c->add_option("name", a->name, "plugin name: lower case letters, digits and '_' (the folder, the .so, the namespace)")
      ->required();
  c->add_option("--dir", a->dir, "folder to create it in (default: the current folder)");
  c->add_option("--type", a->type, "node type name (PascalCase; default: the name in PascalCase)");
  c->add_flag("--force", a->force, "write into an existing non-empty folder");
  return [a]() -> int {
    if (!std::regex_match(a->name, std::regex("[a-z][a-z0-9_]*"))) {
      std::cerr << "error: new-plugin: '" << a->name
                << "' is not a plugin name (lower case letters, digits and '_', starting with a letter)\n";
      return 2;
    }
    const std::string type = a->type.empty() ? camel(a->name) : a->type;
    if (!std::regex_match(type, std::regex("[A-Z][A-Za-z0-9]*"))) {
      std::cerr << "error: new-plugin: --type '" << type << "' is not a PascalCase node type name\n";
      return 2;
    }
    if (type == a->name) {
      std::cerr << "error: new-plugin: the node type must differ from the plugin name (it is its namespace)\n";
      return 2;
    }
    const fs::path root = fs::path(a->dir.empty() ? "." : a->dir) / a->name;
    std::error_code ec;
    if (fs::exists(root, ec) && !fs::is_empty(root, ec) && !a->force) {
      std::cerr << "error: new-plugin: " << root.string() << " exists and is not empty; choose another name or --dir, or pass --force\n";
      return 2;
    }
    fs::create_directories(root, ec);
    if (ec) {
      std::cerr << "error: new-plugin: cannot create " << root.string() << ": " << ec.message() << "\n";
      return 1;
    }
    for (const auto& [file, text] : scaffold_files(a->name, type)) {
      try {
        write_file_atomic((root / file).string(), text);
      } catch (const std::exception& e) {
        std::cerr << "error: new-plugin: " << e.what() << "\n";
        return 1;
      }
      std::cout << "wrote " << (root / file).string() << "\n";
    }
    std::cout << "plugin " << a->name << " (node type " << type << ") in " << root.string() << "; build and test it:\n"
              << "  cmake -S " << root.string() << " -B " << (root / "build").string()
              << " -DCMAKE_PREFIX_PATH=<gestureflow prefix> && cmake --build " << (root / "build").string()
              << " && ctest --test-dir " << (root / "build").string() << "\n";
    return 0;
  };
}

}  // namespace gf::cli
