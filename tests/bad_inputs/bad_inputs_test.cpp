// The bad-input catalogue: every row of the table in docs/reliability.md, run as written in a folder that
// tests/bad_inputs/make_inputs.sh fills, must exit with its code, print its text, and neither hang nor die of a
// signal; every results file left behind must be valid JSON Lines. The table is the test's input, so the page and
// the test cannot disagree.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_env.hpp"

namespace fs = std::filesystem;

namespace {

struct Case {
  std::string name, command, expect;
  int exit = 0;
};

std::string unquote(std::string s) {
  while (!s.empty() && s.front() == ' ') s.erase(0, 1);
  while (!s.empty() && s.back() == ' ') s.pop_back();
  if (s.size() >= 2 && s.front() == '`' && s.back() == '`') s = s.substr(1, s.size() - 2);
  return s;
}

std::vector<Case> catalogue() {
  std::ifstream in(std::string(GF_SOURCE_DIR) + "/docs/reliability.md");
  std::vector<Case> cases;
  bool on = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find("<!-- catalogue:begin -->") != std::string::npos) on = true;
    if (line.find("<!-- catalogue:end -->") != std::string::npos) break;
    if (!on || line.rfind("| ", 0) != 0 || line.rfind("| case", 0) == 0) continue;
    std::vector<std::string> cells;
    std::size_t start = 1;
    for (std::size_t i = 1; i < line.size(); ++i)
      if (line[i] == '|') {
        cells.push_back(line.substr(start, i - start));
        start = i + 1;
      }
    if (cells.size() != 4) continue;
    cases.push_back({unquote(cells[0]), unquote(cells[1]), unquote(cells[3]), std::stoi(unquote(cells[2]))});
  }
  return cases;
}

}  // namespace

TEST(BadInputs, EveryCatalogueCaseGivesItsErrorAndExitCode) {
  const auto cases = catalogue();
  ASSERT_GE(cases.size(), 40u) << "docs/reliability.md's catalogue";
  const fs::path dir = fs::temp_directory_path() / ("gf_bad_inputs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::string out;
  ASSERT_EQ(gf::test::shell("bash " + std::string(GF_SOURCE_DIR) + "/tests/bad_inputs/make_inputs.sh " + dir.string() + " " +
                                GF_CLI + " " + GF_SOURCE_DIR + " " + GF_BROKEN_DIR + " 2>&1",
                            out),
            0)
      << out;
  const std::string bin = fs::path(GF_CLI).parent_path().string();
  std::size_t passed = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name + ": " + c.command);
    // `gestureflow` is this build's command, found first on PATH; no plugin path from the user's environment.
    const std::string cmd = "cd " + dir.string() + " && PATH=" + bin + ":$PATH timeout 30 env -u GESTUREFLOW_PLUGIN_PATH " +
                            c.command + " 2>&1";
    const int rc = gf::test::shell(cmd, out);
    EXPECT_NE(rc, 124) << "hung (30 s)\n" << out;
    EXPECT_LT(rc, 128) << "died of a signal\n" << out;
    EXPECT_EQ(rc, c.exit) << out;
    EXPECT_NE(out.find(c.expect), std::string::npos) << "expected: " << c.expect << "\n" << out;
    if (rc == c.exit && out.find(c.expect) != std::string::npos) ++passed;
  }
  // Whatever was written stays valid: every line of every results file parses.
  std::size_t files = 0, lines = 0;
  if (fs::exists(dir / "out"))
    for (auto& e : fs::directory_iterator(dir / "out")) {
      if (e.path().extension() != ".jsonl") continue;
      ++files;
      std::ifstream in(e.path());
      for (std::string line; std::getline(in, line); ++lines)
        EXPECT_TRUE(nlohmann::json::accept(line)) << e.path() << ": " << line;
    }
  // The odd images were all answered: 16-bit, grey, RGBA, 1x1 and the non-UTF-8 name among them.
  const std::string ds = gf::test::read_file((dir / "out/ds.jsonl").string());
  for (const char* name : {"sixteen_bit.png", "grey.png", "rgba.png", "one_pixel.png", "caf\xef\xbf\xbd.png"})
    EXPECT_NE(ds.find(name), std::string::npos) << name << " not in out/ds.jsonl";
  std::printf("bad-input catalogue: %zu of %zu cases as documented; %zu results files, %zu lines, all valid JSON\n", passed,
              cases.size(), files, lines);
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}
