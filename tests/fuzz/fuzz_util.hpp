#pragma once
// Shared by the libFuzzer targets (tools/fuzz.sh): a private scratch folder for targets whose code under test reads
// files, and seed writing. A target's seeds come from the repository (tools/fuzz.sh copies pipelines/ and the
// catalogue's inputs) and from the target itself: run with GF_FUZZ_WRITE_SEEDS=DIR it writes valid inputs of its
// format into DIR (a trained model, encoded images) and exits, so no binary seed is checked in.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace gf::fuzz {

/// A folder of this process's own (removed at exit), for files the code under test reads.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    auto base = std::filesystem::temp_directory_path() / ("gf_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(base);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("gf_fuzz_" + std::to_string(::getpid())), ec);
    });
    return base;
  }();
  return dir;
}

/// Writes the input to scratch()/name and returns the path.
inline std::string write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const auto p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

/// The folder GF_FUZZ_WRITE_SEEDS names, or empty.
inline std::string seed_dir() {
  const char* d = std::getenv("GF_FUZZ_WRITE_SEEDS");
  return d ? d : "";
}

inline void write_seed(const std::string& dir, const std::string& name, const std::string& bytes) {
  std::filesystem::create_directories(dir);
  std::ofstream(std::filesystem::path(dir) / name, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace gf::fuzz
