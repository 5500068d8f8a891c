// gestureflow compare end to end, on a synthetic dataset with known labels and masks: P1 (SVM, trained by
// compare on the train persons) and P2 in one command; the terminal table against the JSON; re-reporting from the
// results file; a ResultsWriter file; the HTML page in headless Chromium; and the bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "io_env.hpp"
#include "test_env.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json read_json(const std::string& p) {
  std::ifstream f(p);
  return json::parse(f);
}

std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100 * v);
  return b;
}
std::string f3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

// The cells of the terminal table's row `label` (split on runs of spaces after the label).
std::vector<std::string> row(const std::string& table, const std::string& label) {
  std::istringstream in(table);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(label, 0) != 0 || line.size() <= label.size() || line[label.size()] != ' ') continue;
    std::istringstream cells(line.substr(label.size()));
    std::vector<std::string> v;
    std::string c;
    while (cells >> c) v.push_back(c);
    return v;
  }
  return {};
}

class CompareCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new gf::test::TempDir("compare_cli");
    std::string out;
    ASSERT_EQ(gf::test::shell(cli() + "synth --out " + dir_->str("data") +
                                  " --per-class 24 --persons 8 --width 320 --height 240 --seed 5 --difficulty easy 2>&1",
                              out),
              0)
        << out;
    rc_ = gf::test::shell(cli() + "compare --dataset " + manifest() + " --train-split person --grid coarse --retrain --models " +
                              dir_->str("models") + " " + pipe("p1_svm.yaml") + " " + pipe("p2_rules_digits.yaml") +
                              " --json " + dir_->str("report.json") + " --html " + dir_->str("report.html") + " --results " +
                              dir_->str("results.jsonl") + " --overlays " + dir_->str("overlays") + " 2>" +
                              dir_->str("stderr.txt"),
                          *(out_ = new std::string));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete out_;
    dir_ = nullptr;
  }
  static std::string cli() { return std::string(GF_CLI) + " "; }
  static std::string pipe(const std::string& f) { return std::string(GF_SOURCE_DIR) + "/pipelines/" + f; }
  static std::string manifest() { return dir_->str("data/manifest.csv"); }
  static gf::test::TempDir* dir_;
  static std::string* out_;
  static int rc_;
};
gf::test::TempDir* CompareCli::dir_ = nullptr;
std::string* CompareCli::out_ = nullptr;
int CompareCli::rc_ = -1;

TEST_F(CompareCli, P1AndP2InOneCommandAndTheJsonMatchesTheTerminal) {
  ASSERT_EQ(rc_, 0) << *out_ << gf::test::read_file(dir_->str("stderr.txt"));
  const json r = read_json(dir_->str("report.json"));
  EXPECT_EQ(r["gestureflow_compare"], 1);
  ASSERT_EQ(r["pipelines"].size(), 2u);
  const json& p1 = r["pipelines"][0];
  const json& p2 = r["pipelines"][1];
  EXPECT_EQ(p1["name"], "p1_svm");
  EXPECT_EQ(p2["name"], "p2_rules_digits");
  // The SVM had no model in --models: compare trained it on the train persons and says so.
  ASSERT_EQ(p1["models"].size(), 1u);
  EXPECT_EQ(p1["models"][0]["provenance"], "trained");
  EXPECT_TRUE(fs::exists(p1["models"][0]["model"].get<std::string>()));
  EXPECT_NE(out_->find("compare: training p1_svm:svm"), std::string::npos) << *out_;
  EXPECT_TRUE(p2["models"].empty());

  // Both saw the same frames: the test persons of the person split, every one scored.
  const std::size_t n = r["dataset"]["frames"];
  EXPECT_GT(n, 20u);
  EXPECT_LT(n, 144u);
  for (auto& p : r["pipelines"]) {
    EXPECT_EQ(p["labeled"], n);
    EXPECT_EQ(p["missing"], 0);
    EXPECT_TRUE(p["failed_frames"].empty());
    // The figures agree with their own confusion matrix.
    std::size_t total = 0, diag = 0, rej = 0;
    const auto& counts = p["confusion"]["counts"];
    for (std::size_t i = 0; i < counts.size(); ++i) {
      for (std::size_t j = 0; j < counts[i].size(); ++j) total += counts[i][j].get<std::size_t>();
      diag += counts[i][i].get<std::size_t>();
      rej += counts[i].back().get<std::size_t>();
    }
    EXPECT_EQ(total, n);
    EXPECT_EQ(diag, p["correct"].get<std::size_t>());
    EXPECT_DOUBLE_EQ(p["accuracy"].get<double>(), double(diag) / double(n));
    EXPECT_DOUBLE_EQ(p["rejection_rate"].get<double>(), double(rej) / double(n));
    const double lo = p["macro_f1_ci95"][0], hi = p["macro_f1_ci95"][1], f1 = p["macro_f1"];
    EXPECT_LE(lo, f1);
    EXPECT_GE(hi, f1);
    // Synthetic frames carry their hand masks: segmentation is scored.
    ASSERT_FALSE(p["segmentation"].is_null());
    EXPECT_EQ(p["segmentation"]["frames"], n);
    EXPECT_GT(p["segmentation"]["iou"].get<double>(), 0.3);
    EXPECT_GT(p["latency_ms"]["e2e"]["median"].get<double>(), 0.0);
    EXPECT_GE(p["latency_ms"]["e2e"]["max"].get<double>(), p["latency_ms"]["e2e"]["p99"].get<double>());
    EXPECT_GT(p["fps"].get<double>(), 0.0);
    // Every frame's CPU time was measured: the pipeline's own cost, never more than its wall time in process().
    const json& cpu = p["latency_ms"]["pipeline_cpu"];
    ASSERT_TRUE(cpu.is_object()) << p["latency_ms"].dump();
    EXPECT_EQ(cpu["count"], p["latency_ms"]["pipeline"]["count"]);
    EXPECT_GT(cpu["median"].get<double>(), 0.0);
    EXPECT_LE(cpu["median"].get<double>(), p["latency_ms"]["pipeline"]["median"].get<double>() * 1.01 + 0.01);
    EXPECT_EQ(p["latency_ms"]["nodes_cpu"].size(), p["latency_ms"]["nodes"].size());
  }
  // Easy synthetic hands: P1 separates the six counts well (measured 2026-12-14: 90%+). P2's rules know 1..5 only,
  // so "0" is never right for it.
  EXPECT_GE(p1["accuracy"].get<double>(), 0.75) << *out_;
  EXPECT_GT(p1["accuracy"].get<double>(), p2["accuracy"].get<double>());
  EXPECT_EQ(p2["per_class"][0]["label"], "0");
  EXPECT_EQ(p2["per_class"][0]["recall"], 0.0);

  // The terminal shows the same figures.
  const std::string& t = *out_;
  EXPECT_EQ(row(t, "frames scored"), (std::vector<std::string>{std::to_string(n), std::to_string(n)})) << t;
  EXPECT_EQ(row(t, "accuracy"), (std::vector<std::string>{pct(p1["accuracy"]), pct(p2["accuracy"])})) << t;
  EXPECT_EQ(row(t, "accepted accuracy"),
            (std::vector<std::string>{pct(p1["accepted_accuracy"]), pct(p2["accepted_accuracy"])}));
  EXPECT_EQ(row(t, "rejected"), (std::vector<std::string>{pct(p1["rejection_rate"]), pct(p2["rejection_rate"])}));
  EXPECT_EQ(row(t, "macro-F1"), (std::vector<std::string>{f3(p1["macro_f1"]), f3(p2["macro_f1"])}));
  EXPECT_EQ(row(t, "  95% CI"),
            (std::vector<std::string>{f3(p1["macro_f1_ci95"][0]) + "-" + f3(p1["macro_f1_ci95"][1]),
                                      f3(p2["macro_f1_ci95"][0]) + "-" + f3(p2["macro_f1_ci95"][1])}));
  EXPECT_EQ(row(t, "  F1 3"), (std::vector<std::string>{f3(p1["per_class"][3]["f1"]), f3(p2["per_class"][3]["f1"])}));
  EXPECT_EQ(row(t, "mask IoU"), (std::vector<std::string>{f3(p1["segmentation"]["iou"]), f3(p2["segmentation"]["iou"])}));
  EXPECT_EQ(row(t, "model"), (std::vector<std::string>{"trained", "-"}));
  auto ms2 = [](const json& v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v.get<double>());
    return std::string(b);
  };
  EXPECT_EQ(row(t, "pipeline cpu ms median"), (std::vector<std::string>{ms2(p1["latency_ms"]["pipeline_cpu"]["median"]),
                                                                       ms2(p2["latency_ms"]["pipeline_cpu"]["median"])}));
  EXPECT_EQ(row(t, "pipeline ms p99"), (std::vector<std::string>{ms2(p1["latency_ms"]["pipeline"]["p99"]),
                                                                ms2(p2["latency_ms"]["pipeline"]["p99"])}));
  // McNemar's test on the pair, in both.
  ASSERT_EQ(r["mcnemar"].size(), 1u);
  const json& m = r["mcnemar"][0];
  EXPECT_EQ(m["frames"], n);
  const std::string line = "p1_svm vs p2_rules_digits: " + std::to_string(n) + " frames, b " +
                           std::to_string(m["only_a_correct"].get<int>()) + ", c " + std::to_string(m["only_b_correct"].get<int>());
  EXPECT_NE(t.find(line), std::string::npos) << t;
  // Overlays of the mistakes were written, and the gallery points at them.
  ASSERT_FALSE(p1["worst"].empty());
  for (auto& w : p1["worst"]) {
    ASSERT_TRUE(w["overlay"].is_string());
    EXPECT_FALSE(cv::imread(w["overlay"].get<std::string>()).empty());
  }
}

TEST_F(CompareCli, ReReportsFromItsResultsFileWithTheSameFigures) {
  ASSERT_EQ(rc_, 0);
  std::string out;
  ASSERT_EQ(gf::test::shell(cli() + "compare " + dir_->str("results.jsonl") + " --json " + dir_->str("again.json") + " 2>&1", out), 0)
      << out;
  const json a = read_json(dir_->str("report.json")), b = read_json(dir_->str("again.json"));
  ASSERT_EQ(b["pipelines"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const json &x = a["pipelines"][i], &y = b["pipelines"][i];
    EXPECT_EQ(y["from"], "results file");
    for (const char* k : {"name", "labeled", "correct", "accuracy", "accepted_accuracy", "rejection_rate",
                          "rejected_by_reason", "macro_f1", "macro_f1_ci95", "per_class", "confusion", "segmentation"})
      EXPECT_EQ(x[k], y[k]) << k;
    EXPECT_EQ(x["latency_ms"]["e2e"], y["latency_ms"]["e2e"]);
    EXPECT_EQ(x["latency_ms"]["pipeline"], y["latency_ms"]["pipeline"]);
    EXPECT_EQ(x["latency_ms"]["pipeline_cpu"], y["latency_ms"]["pipeline_cpu"]);  // --results keeps node_cpu_ms
    EXPECT_EQ(x["latency_ms"]["nodes_cpu"], y["latency_ms"]["nodes_cpu"]);
    EXPECT_EQ(x["fps"], y["fps"]);
    EXPECT_EQ(y["fps_includes_source"], false);
  }
  EXPECT_EQ(a["mcnemar"][0]["only_a_correct"], b["mcnemar"][0]["only_a_correct"]);
  EXPECT_EQ(a["mcnemar"][0]["p_value"], b["mcnemar"][0]["p_value"]);
}

TEST_F(CompareCli, ReadsAFileWrittenByResultsWriter) {
  std::string out;
  const std::string res = dir_->str("writer.jsonl");
  ASSERT_EQ(gf::test::shell(cli() + "run " + pipe("p2_rules_digits.yaml") + " --set data.path=" + manifest() +
                                " --set data.classes=[] --set results.path=" + res + " 2>&1",
                            out),
            0)
      << out;
  ASSERT_EQ(gf::test::shell(cli() + "compare " + res + " --json " + dir_->str("writer.json") + " 2>&1", out), 0) << out;
  const json r = read_json(dir_->str("writer.json"));
  ASSERT_EQ(r["pipelines"].size(), 1u);
  EXPECT_EQ(r["pipelines"][0]["name"], "p2");
  EXPECT_EQ(r["pipelines"][0]["labeled"], 144);  // every synthetic scene
  EXPECT_EQ(r["pipelines"][0]["fps_includes_source"], true);
  EXPECT_TRUE(r["pipelines"][0]["latency_ms"]["nodes"].contains("p2_rule"));
  EXPECT_EQ(r["dataset"]["classes"], json::parse(R"(["0","1","2","3","4","5"])"));
  EXPECT_TRUE(r["mcnemar"].empty());
  // `run` measured no CPU time: no figure rather than a made-up one.
  EXPECT_TRUE(r["pipelines"][0]["latency_ms"]["pipeline_cpu"].is_null());
  EXPECT_EQ(row(out, "pipeline cpu ms median"), (std::vector<std::string>{"-"})) << out;

  // With --cpu-time every record has each node's CPU time, at most its wall time, and compare reports it.
  const std::string res_cpu = dir_->str("writer_cpu.jsonl");
  ASSERT_EQ(gf::test::shell(cli() + "run " + pipe("p2_rules_digits.yaml") + " --cpu-time --set data.path=" + manifest() +
                                " --set data.classes=[] --set results.path=" + res_cpu + " 2>&1",
                            out),
            0)
      << out;
  std::ifstream in(res_cpu);
  std::string line;
  std::size_t lines = 0;
  while (std::getline(in, line)) {
    const json j = json::parse(line);
    ASSERT_TRUE(j.contains("node_cpu_ms")) << line;
    EXPECT_EQ(j["node_cpu_ms"].size(), j["node_ms"].size()) << line;
    for (auto& [node, cpu] : j["node_cpu_ms"].items()) {
      EXPECT_GE(cpu.get<double>(), 0.0) << node;
      // + 0.25 ms: the kernel's thread CPU time can run ahead of the wall clock after a context switch (up to 67 us
      // measured; 0.05 ms failed under ThreadSanitizer in a CI run: 3.886 ms of CPU in 3.821 ms; Scheduler.CpuTime…)
      EXPECT_LE(cpu.get<double>(), j["node_ms"][node].get<double>() + 0.25) << node << " " << line;
    }
    ++lines;
  }
  EXPECT_EQ(lines, 144u);
  ASSERT_EQ(gf::test::shell(cli() + "compare " + res_cpu + " --json " + dir_->str("writer_cpu.json") + " 2>&1", out), 0) << out;
  const json rc = read_json(dir_->str("writer_cpu.json"));
  ASSERT_TRUE(rc["pipelines"][0]["latency_ms"]["pipeline_cpu"].is_object());
  EXPECT_EQ(rc["pipelines"][0]["latency_ms"]["pipeline_cpu"]["count"], 144);
}

// The page in a real browser: it draws its charts, fetches nothing, runs no script.
TEST_F(CompareCli, HtmlReportRendersInHeadlessChromium) {
  ASSERT_EQ(rc_, 0);
  const std::string html = gf::test::read_file(dir_->str("report.html"));
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  std::string which;
  if (gf::test::shell("command -v chromium", which) != 0) {
    const char* ci = std::getenv("CI");
    if (ci && std::string(ci) == "true") FAIL() << "chromium is not installed (tools/install_deps.sh --with-chromium)";
    GTEST_SKIP() << "chromium is not installed: the browser test is skipped (tools/install_deps.sh --with-chromium)";
  }
  const std::string flags = " --headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir=" + dir_->str("chrome");
  const std::string url = "file://" + dir_->str("report.html");
  std::string dom;
  ASSERT_EQ(gf::test::shell("chromium" + flags + " --dump-dom " + url + " 2>/dev/null", dom), 0);
  // What the browser parsed: the summary chart, and per pipeline a heat map, a rejection bar and a histogram.
  auto count = [&](const std::string& s) {
    std::size_t c = 0;
    for (auto p = dom.find(s); p != std::string::npos; p = dom.find(s, p + 1)) ++c;
    return c;
  };
  EXPECT_EQ(count("<svg"), 8u);  // summary, per-class F1, and per pipeline: heat map, rejections, latency
  EXPECT_EQ(count("class=\"chart heatmap\""), 2u);
  EXPECT_EQ(count("class=\"chart f1bars\""), 1u);
  EXPECT_GE(count("<rect"), 2u * 7 * 7);  // at least the confusion cells
  EXPECT_GE(count("<img"), 2u);            // the gallery's overlays
  std::string log;
  const std::string shot = dir_->str("shot.png");
  ASSERT_EQ(gf::test::shell("chromium" + flags + " --window-size=1300,3000 --screenshot=" + shot + " " + url + " 2>&1", log), 0)
      << log;
  const cv::Mat img = cv::imread(shot);
  ASSERT_FALSE(img.empty()) << log;
  EXPECT_EQ(img.cols, 1300);
  // Drawn, not blank: the heat maps' dark blue, the histograms' orange and the summary's green are on screen.
  int dark_blue = 0, orange = 0, green = 0, white = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);  // BGR
      if (p[0] > 90 && p[2] < 40 && p[1] < 80) ++dark_blue;         // #08306b
      if (p[2] > 200 && p[1] > 60 && p[1] < 110 && p[0] < 40) ++orange;  // #e6550d
      if (p[1] > 140 && p[2] < 80 && p[0] < 110 && p[0] > 60) ++green;   // #31a354
      if (p[0] > 245 && p[1] > 245 && p[2] > 245) ++white;
    }
  std::printf("screenshot %dx%d: dark blue %d, orange %d, green %d, white %d pixels\n", img.cols, img.rows, dark_blue, orange,
              green, white);
  EXPECT_GT(dark_blue, 2000) << shot;
  EXPECT_GT(orange, 1000) << shot;
  EXPECT_GT(green, 1000) << shot;
  EXPECT_GT(white, img.rows * img.cols / 4) << shot;
}

// The page as the issue asks for it: 2,004 images, 4 pipelines (three rules and a trained template), every frame
// scored; under 3 MB; per class its worst wrong answers pictured, the most frequent kind of mistake first; rejected
// frames pictured; the rule pipelines' pictures spread over the data, not the first frames in file order; checked
// in headless Chromium (the thumbnails decode, a click target opens the full-size overlay).
TEST(CompareGallery, TwoThousandImagesFourPipelinesPageUnder3MB) {
  gf::test::TempDir dir("compare_gallery");
  const std::string cli = std::string(GF_CLI) + " ", pipes = std::string(GF_SOURCE_DIR) + "/pipelines/";
  std::string out;
  ASSERT_EQ(gf::test::shell(cli + "synth -q --out " + dir.str("data") + " --per-class 334 --seed 11 --format jpg 2>&1", out), 0) << out;
  ASSERT_EQ(gf::test::shell(cli + "synth -q --out " + dir.str("train") + " --per-class 30 --seed 12 2>&1", out), 0) << out;
  ASSERT_EQ(gf::test::shell(cli + "train -q " + pipes + "p1_template.yaml --dataset " + dir.str("train/manifest.csv") +
                                " --split all --no-evaluate --out " + dir.str("tpl.model") + " 2>&1",
                            out),
            0)
      << out;
  const std::string page = dir.str("page/report.html");
  ASSERT_EQ(gf::test::shell(cli + "compare -q --dataset " + dir.str("data/manifest.csv") + " --train-split all " + pipes +
                                "p1_tips_rule_digits.yaml " + pipes + "p2_rules_digits.yaml " + pipes + "mix_ycbcr_transitions.yaml " +
                                pipes + "p1_template.yaml --set p1_template:template.model=" + dir.str("tpl.model") +
                                " --json " + dir.str("report.json") + " --results " + dir.str("r.jsonl") + " --html " + page + " 2>&1",
                            out),
            0)
      << out;
  const json r = read_json(dir.str("report.json"));
  ASSERT_EQ(r["dataset"]["frames"], 2004);
  ASSERT_EQ(r["pipelines"].size(), 4u);
  EXPECT_EQ(r["pipelines"][3]["models"][0]["provenance"], "given");
  const auto bytes = fs::file_size(page);
  std::printf("compare page: %.2f MB for %zu frames x %zu pipelines\n", bytes / 1e6, static_cast<std::size_t>(2004),
              r["pipelines"].size());
  EXPECT_LT(bytes, 3'000'000u);
  // Every record, to know each pipeline's mistakes in file order.
  std::map<std::string, std::vector<json>> recs;
  {
    std::ifstream in(dir.str("r.jsonl"));
    for (std::string line; std::getline(in, line);) {
      json j = json::parse(line);
      recs[j["pipeline"].get<std::string>()].push_back(j);
    }
  }
  std::size_t pictured = 0, rows_in_file_order = 0, rule_rows = 0;
  for (auto& p : r["pipelines"]) {
    SCOPED_TRACE(p["name"].get<std::string>());
    EXPECT_EQ(p["labeled"], 2004);
    const auto rows = p["confusion"]["rows"].get<std::vector<std::string>>();
    const auto cols = p["confusion"]["columns"].get<std::vector<std::string>>();
    const auto counts = p["confusion"]["counts"].get<std::vector<std::vector<std::size_t>>>();
    std::size_t rejected_pictured = 0;
    for (auto& w : p["worst"]) {
      ASSERT_TRUE(w.contains("row"));
      if (w["row"] == "rejected") {
        EXPECT_TRUE(w["rejected"].get<bool>());
        ++rejected_pictured;
      }
    }
    EXPECT_GE(rejected_pictured, std::min<std::size_t>(3, p["rejected_by_reason"].size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      // The most frequent wrong answer of this class (not a rejection).
      std::size_t best = 0, wrong = 0;
      std::string most;
      for (std::size_t c = 0; c < cols.size(); ++c)
        if (cols[c] != rows[i] && cols[c] != "rejected") {
          wrong += counts[i][c];
          if (counts[i][c] > best) best = counts[i][c], most = cols[c];
        }
      std::vector<json> row;
      for (auto& w : p["worst"])
        if (w["row"] == rows[i]) row.push_back(w);
      EXPECT_EQ(row.size(), std::min<std::size_t>(3, wrong)) << "class " << rows[i];
      if (row.empty()) continue;
      EXPECT_EQ(row[0]["gesture"], most) << "class " << rows[i] << ": the most frequent mistake is pictured first";
      EXPECT_EQ(row[0]["of"], best);
      // Rule pipelines answer with score 1: are the pictures just the first mistakes of that kind in file order?
      if (p["name"] != "p1_template") {
        std::vector<std::uint64_t> first;
        for (auto& x : recs[p["name"].get<std::string>()])
          if (x["truth"] == rows[i] && x["gesture"] == most && !x["rejected"].get<bool>() && first.size() < 1)
            first.push_back(x["frame"]);
        ++rule_rows;
        if (!first.empty() && row[0]["frame"] == first[0]) ++rows_in_file_order;
      }
    }
    pictured += p["worst"].size();
  }
  EXPECT_LT(rows_in_file_order, rule_rows / 2) << "the rule pipelines' galleries show the first frames in file order";
  // The page: a thumbnail per pictured frame, each full-size overlay in report_files/ beside it.
  const std::string html = gf::test::read_file(page);
  std::size_t thumbs = 0;
  for (auto at = html.find("src=\"data:image/jpeg;base64,"); at != std::string::npos; at = html.find("src=\"data:image/jpeg;base64,", at + 1))
    ++thumbs;
  EXPECT_EQ(thumbs, pictured);
  std::size_t files = 0;
  for (auto& e : fs::recursive_directory_iterator(dir.str("page/report_files")))
    if (e.is_regular_file()) {
      ++files;
      EXPECT_EQ(cv::imread(e.path().string()).cols, 640) << e.path();
    }
  EXPECT_EQ(files, pictured);
  std::string which;
  if (gf::test::shell("command -v chromium", which) != 0) {
    const char* ci = std::getenv("CI");
    if (ci && std::string(ci) == "true") FAIL() << "chromium is not installed (tools/install_deps.sh --with-chromium)";
    GTEST_SKIP() << "chromium is not installed: the browser part is skipped (tools/install_deps.sh --with-chromium)";
  }
  const std::string flags = " --headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir=" + dir.str("chrome");
  std::string dom;
  ASSERT_EQ(gf::test::shell("chromium" + flags + " --dump-dom file://" + page + " 2>/dev/null", dom), 0);
  // Four galleries, each with its rejected row pictured; the thumbnails as parsed by the browser decode to 320 px.
  std::size_t galleries = 0, rejected_rows_with_pictures = 0;
  for (auto at = dom.find("class=\"grow rejected\""); at != std::string::npos; at = dom.find("class=\"grow rejected\"", at + 1)) {
    ++galleries;
    const auto end = dom.find("class=\"grow", at + 1);
    const std::string part = dom.substr(at, end == std::string::npos ? std::string::npos : end - at);
    if (part.find("<img") != std::string::npos) ++rejected_rows_with_pictures;
  }
  EXPECT_EQ(galleries, 4u);
  EXPECT_EQ(rejected_rows_with_pictures, 4u);
  const std::string tag = "src=\"data:image/jpeg;base64,";
  const auto at = dom.find(tag);
  ASSERT_NE(at, std::string::npos);
  const std::string b64 = dom.substr(at + tag.size(), dom.find('"', at + tag.size()) - at - tag.size());
  std::vector<uchar> raw;
  {
    int val = 0, bits = -8;
    for (char c : b64) {
      const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
      const char* f = std::strchr(t, c);
      if (!f || c == 0) break;
      val = (val << 6) + static_cast<int>(f - t);
      bits += 6;
      if (bits >= 0) {
        raw.push_back(static_cast<uchar>((val >> bits) & 0xff));
        bits -= 8;
      }
    }
  }
  EXPECT_EQ(cv::imdecode(raw, cv::IMREAD_COLOR).cols, 320);
  // A click on a thumbnail goes to its :target: the page dims and the full-size overlay fills the middle.
  const std::string shot = dir.str("zoom.png");
  std::string log;
  ASSERT_EQ(gf::test::shell("chromium" + flags + " --window-size=1200,900 --screenshot=" + shot + " 'file://" + page + "#z0-0' 2>&1", log), 0)
      << log;
  const cv::Mat img = cv::imread(shot);
  ASSERT_FALSE(img.empty()) << log;
  auto mean = [&](cv::Rect r) { return cv::mean(img(r))[0] + cv::mean(img(r))[1] + cv::mean(img(r))[2]; };
  const double corner = mean({0, 0, 80, 80}), middle = mean({400, 250, 400, 300});
  std::printf("zoomed: corner %.0f, middle %.0f (sum of BGR means)\n", corner, middle);
  EXPECT_LT(corner, 3 * 60.0);  // the backdrop (the page behind is white)
  EXPECT_GT(middle, corner + 60);  // the overlay photo
}

// The gallery's candidates are held while the run goes on and only those the gallery shows are drawn at the end; with
// no memory to hold them (--gallery-memory 0) they are drawn as they come, and the page is the same. (The default,
// 128 MB, sits between: here it draws 56 for 48 shown.)
TEST(CompareGallery, DrawsOnlyWhatItShowsAndTheSameWithoutMemoryToHoldCandidates) {
  gf::test::TempDir dir("compare_drawn");
  const std::string cli = std::string(GF_CLI) + " ", pipes = std::string(GF_SOURCE_DIR) + "/pipelines/";
  std::string out;
  ASSERT_EQ(gf::test::shell(cli + "synth -q --out " + dir.str("data") + " --per-class 25 --seed 4 2>&1", out), 0) << out;
  struct Run {
    std::size_t drawn = 0, during = 0, never = 0;
    std::vector<std::string> shown;  // pipeline/frame/row of every gallery entry
    std::map<std::string, std::string> files;  // full-size overlays, by name
  };
  auto run = [&](const std::string& tag, const std::string& extra) {
    Run r;
    std::string log;
    EXPECT_EQ(gf::test::shell(cli + "-v compare --dataset " + dir.str("data/manifest.csv") + " " + pipes +
                                  "p1_tips_rule_digits.yaml " + pipes + "p2_rules_digits.yaml --bootstrap 10 --json " +
                                  dir.str(tag + ".json") + " --html " + dir.str(tag + "/page.html") + extra + " 2>&1",
                              log),
              0)
        << log;
    std::smatch m;
    const std::regex line(R"((\d+) pictures drawn \((\d+) during the run\), (\d+) gallery candidates never drawn)");
    EXPECT_TRUE(std::regex_search(log, m, line)) << log;
    if (m.size() == 4) r.drawn = std::stoul(m[1]), r.during = std::stoul(m[2]), r.never = std::stoul(m[3]);
    const json j = read_json(dir.str(tag + ".json"));
    for (auto& p : j["pipelines"])
      for (auto& w : p["worst"])
        r.shown.push_back(p["name"].get<std::string>() + "/" + std::to_string(w["frame"].get<std::uint64_t>()) + "/" +
                          w["row"].get<std::string>());
    for (auto& e : fs::recursive_directory_iterator(dir.str(tag + "/page_files")))
      if (e.is_regular_file())
        r.files[fs::relative(e.path(), dir.str(tag + "/page_files")).string()] = gf::test::read_file(e.path().string());
    return r;
  };
  const Run held = run("held", " --gallery-memory 1024");  // room for every candidate
  ASSERT_GT(held.shown.size(), 10u);
  EXPECT_EQ(held.drawn, held.shown.size()) << "a picture drawn that the gallery does not show";
  EXPECT_EQ(held.during, 0u);
  EXPECT_GT(held.never, held.drawn) << "most candidates are pushed out or not shown";
  EXPECT_EQ(held.files.size(), held.shown.size());
  const Run now = run("now", " --gallery-memory 0");
  EXPECT_EQ(now.shown, held.shown);
  EXPECT_GT(now.during, 0u);
  EXPECT_GE(now.drawn, now.shown.size());
  EXPECT_EQ(now.files.size(), held.files.size());
  for (auto& [name, bytes] : held.files) EXPECT_TRUE(now.files.count(name) && now.files.at(name) == bytes) << name;
}

TEST_F(CompareCli, ComparesOnAVideoWithItsLabelTrack) {
  std::string out;
  const std::string video = dir_->str("seq.avi");
  ASSERT_EQ(gf::test::shell(cli() + "synth --video " + video + " --sequence 5:1,2:1 --fps 10 2>&1", out), 0) << out;
  ASSERT_EQ(gf::test::shell(cli() + "compare --dataset " + video + " " + pipe("p2_rules.yaml") + " " +
                                pipe("p1_tips_rule_digits.yaml") + " --json " + dir_->str("video.json") + " 2>&1",
                            out),
            0)
      << out;
  const json r = read_json(dir_->str("video.json"));
  EXPECT_EQ(r["dataset"]["source"], "VideoFileSource");
  EXPECT_EQ(r["dataset"]["frames"], 20);
  for (auto& p : r["pipelines"]) EXPECT_EQ(p["labeled"], 20);
  EXPECT_EQ(r["dataset"]["classes"], json::parse(R"(["2","5"])"));
  // Every frame has the same source (the video): frames are matched by number too.
  EXPECT_EQ(r["mcnemar"][0]["matched_by"], "source and frame");
  EXPECT_EQ(r["mcnemar"][0]["frames"], 20);
  // A video cannot be split into persons.
  EXPECT_EQ(gf::test::shell(cli() + "compare --dataset " + video + " --train-split person " + pipe("p2_rules.yaml") + " 2>&1", out), 2);
  EXPECT_NE(out.find("only a dataset folder or manifest can be split"), std::string::npos) << out;
}

TEST_F(CompareCli, BadInputsGiveClearErrorsNamingTheFile) {
  std::string out;
  // A missing dataset.
  EXPECT_EQ(gf::test::shell(cli() + "compare --dataset /no/such/data " + pipe("p2_rules_digits.yaml") + " 2>&1", out), 2);
  EXPECT_NE(out.find("--dataset /no/such/data: no such file or folder"), std::string::npos) << out;
  // A missing pipeline.
  EXPECT_EQ(gf::test::shell(cli() + "compare --dataset " + manifest() + " /no/such.yaml 2>&1", out), 2);
  EXPECT_NE(out.find("/no/such.yaml: no such pipeline or results file"), std::string::npos) << out;
  // A class the dataset does not have.
  EXPECT_EQ(gf::test::shell(cli() + "compare --dataset " + manifest() + " --classes 0,9 " + pipe("p2_rules_digits.yaml") + " 2>&1", out), 2);
  EXPECT_NE(out.find("class '9' is not in the dataset"), std::string::npos) << out;
  // A pipeline that fails validation: every error with file:line:col, and nothing is run.
  const std::string bad = dir_->str("bad.yaml");
  gf::test::write_bytes(bad, "name: bad\nnodes:\n  - id: data\n    type: ImageFolderSource\n    params: {path: x, colour: red}\n"
                             "    outputs: {FRAME: frames}\n  - id: rule\n    type: FingerCountRule\n    inputs: {FEATURES: nowhere}\n"
                             "    outputs: {GESTURE: g}\n");
  EXPECT_EQ(gf::test::shell(cli() + "compare --dataset " + manifest() + " " + pipe("p2_rules_digits.yaml") + " " + bad + " 2>&1", out), 2);
  EXPECT_NE(out.find(bad + ":5:"), std::string::npos) << out;
  EXPECT_NE(out.find(bad + ":9:"), std::string::npos) << out;
  EXPECT_NE(out.find("nothing was run"), std::string::npos) << out;
  // A trainable classifier without a model, and no train split to train it on.
  EXPECT_EQ(gf::test::shell(cli() + "compare --dataset " + manifest() + " --train-split all --set svm.model=" + dir_->str("none.model") +
                                " " + pipe("p1_svm.yaml") + " 2>&1",
                            out),
            2);
  EXPECT_NE(out.find("needs a model"), std::string::npos) << out;
  EXPECT_NE(out.find("--train-split person|seed"), std::string::npos) << out;
  // A --set that matches no pipeline (and is not source.*).
  EXPECT_EQ(gf::test::shell(cli() + "compare --dataset " + manifest() + " --set nowhere.x=1 " + pipe("p2_rules_digits.yaml") + " 2>&1", out), 2);
  EXPECT_NE(out.find("--set nowhere.x=1: no pipeline has that node"), std::string::npos) << out;
  // A source param that does not exist is named.
  EXPECT_EQ(gf::test::shell(cli() + "compare --dataset " + manifest() + " --set source.colour=red " + pipe("p2_rules_digits.yaml") + " 2>&1", out), 2);
  EXPECT_NE(out.find("colour"), std::string::npos) << out;
  // A malformed results file: file and line.
  const std::string res = dir_->str("broken.jsonl");
  gf::test::write_bytes(res, "{\"frame\":0,\"pipeline\":\"p\",\"truth\":\"1\",\"gesture\":\"1\"}\nnot json\n{\"frame\":2}\n");
  EXPECT_EQ(gf::test::shell(cli() + "compare " + res + " 2>&1", out), 2);
  EXPECT_NE(out.find(res + ":2: not a results record"), std::string::npos) << out;
}

TEST_F(CompareCli, UnreadableFramesAreNamedAndTheRestIsReported) {
  // Six readable scenes and one file that is not an image.
  std::ifstream in(manifest());
  std::string header, line;
  std::getline(in, header);
  std::string m = header + "\n";
  for (int i = 0; i < 6 && std::getline(in, line); ++i) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    m += dir_->str("data/" + f[0]) + "," + f[1] + "," + dir_->str("data/" + f[2]) + "," + f[3] + "\n";
  }
  const std::string broken = dir_->str("broken.png");
  gf::test::write_bytes(broken, "this is not a png");
  m += broken + ",3,,person0\n";
  gf::test::write_bytes(dir_->str("unreadable.csv"), m);
  std::string out;
  EXPECT_EQ(gf::test::shell(cli() + "compare --dataset " + dir_->str("unreadable.csv") + " --classes 0,1,2,3,4,5 " + pipe("p2_rules_digits.yaml") +
                                " --json " + dir_->str("unreadable.json") + " 2>&1",
                            out),
            1);
  EXPECT_NE(out.find("1 image(s) could not be read"), std::string::npos) << out;
  EXPECT_NE(out.find(broken), std::string::npos) << out;
  const json r = read_json(dir_->str("unreadable.json"));
  EXPECT_EQ(r["dataset"]["unreadable"], json::array({broken}));
  EXPECT_EQ(r["pipelines"][0]["labeled"], 6);
}

TEST_F(CompareCli, APipelineThatFailsOnSomeFramesIsReportedWithThemAndTheOthersKept) {
  // P2 behind a stage that fails on every fourth frame (seq % 4 == 1).
  const std::string flaky = dir_->str("flaky.yaml");
  gf::test::write_bytes(flaky, "name: p2_flaky\ninclude: [" + std::string(GF_SOURCE_DIR) +
                                   "/pipelines/include/p2_core.yaml]\nnodes:\n"
                                   "  - id: data\n    type: ImageFolderSource\n    params: {path: x}\n    outputs: {FRAME: raw}\n"
                                   "  - id: flaky\n    type: Identity\n    params: {fail_every: 4, fail_offset: 1}\n"
                                   "    inputs: {IN: raw}\n    outputs: {OUT: frames}\n");
  std::string out;
  EXPECT_EQ(gf::test::shell(cli() + "compare --dataset " + manifest() + " --train-split all --classes 0,1,2,3,4,5 " +
                                pipe("p2_rules_digits.yaml") + " " + flaky + " --json " + dir_->str("flaky.json") + " --html " + dir_->str("flaky.html") + " 2>&1",
                            out),
            1);
  const json r = read_json(dir_->str("flaky.json"));
  const std::size_t n = r["dataset"]["frames"];
  EXPECT_EQ(n, 144u);
  const json& good = r["pipelines"][0];
  const json& bad = r["pipelines"][1];
  EXPECT_EQ(good["labeled"], n);
  EXPECT_TRUE(good["failed_frames"].empty());
  EXPECT_EQ(bad["failed_frames"].size(), n / 4);
  EXPECT_EQ(bad["labeled"].get<std::size_t>() + bad["failed_frames"].size(), n);
  EXPECT_EQ(bad["failed_frames"][0]["frame"], 1);
  EXPECT_EQ(bad["failed_frames"][0]["node"], "flaky");
  EXPECT_EQ(bad["failed_frames"][0]["message"], "planted failure");
  EXPECT_NE(bad["failed_frames"][0]["source"].get<std::string>().find(".png"), std::string::npos);
  EXPECT_NE(out.find("p2_flaky failed on 36 frame(s)"), std::string::npos) << out;
  // McNemar pairs only the frames both scored.
  EXPECT_EQ(r["mcnemar"][0]["frames"], n - n / 4);
  EXPECT_NE(gf::test::read_file(dir_->str("flaky.html")).find("Failed frames (36)"), std::string::npos);
}

}  // namespace

namespace {

// The real report of docs/compare.md, on the sign-language digits (../shared; skipped where it is absent).
TEST(CompareRealData, DigitsP1SvmTemplateAndP2AgreeWithTrain) {
  const std::string data = gf::test::shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: the real-data compare is skipped";
  gf::test::TempDir dir("compare_digits");
  const std::string cli = std::string(GF_CLI) + " ", pipes = std::string(GF_SOURCE_DIR) + "/pipelines/";
  const std::string ds = data + "/sign-language-digits/Dataset";
  std::string out;
  ASSERT_EQ(gf::test::shell("cd " + std::string(GF_SOURCE_DIR) + " && " + cli + "compare --dataset " + ds +
                                " --train-split person --classes 0,1,2,3,4,5 --retrain --models " + dir.str("models") + " " +
                                pipes + "p1_svm.yaml " + pipes + "p1_template.yaml " + pipes + "p2_rules_digits.yaml --json " +
                                dir.str("r.json") + " --gallery 2 2>&1",
                            out),
            0)
      << out;
  const json r = read_json(dir.str("r.json"));
  EXPECT_EQ(r["dataset"]["frames"], 400);  // the 69 held-out persons
  const json &svm = r["pipelines"][0], &tmpl = r["pipelines"][1], &p2 = r["pipelines"][2];
  // Measured 2026-12-14: SVM 95.0% (macro-F1 0.951, 0.929-0.969), template 75.8%, P2 2.2% (93% rejected: the
  // paper's gates reject most of these photos). Floors guard the path, not the figure.
  EXPECT_GE(svm["accuracy"].get<double>(), 0.92) << out;
  EXPECT_GE(tmpl["accuracy"].get<double>(), 0.72) << out;
  EXPECT_GT(p2["rejection_rate"].get<double>(), 0.5) << out;
  EXPECT_LT(r["mcnemar"][0]["p_value"].get<double>(), 1e-6);  // SVM vs template: not chance

  // `gestureflow train` scores the same held-out persons with the same model kind: the same accuracy.
  ASSERT_EQ(gf::test::shell("cd " + std::string(GF_SOURCE_DIR) + " && " + cli + "train " + pipes + "p1_svm.yaml --dataset " + ds +
                                " --split person --out " + dir.str("train.model") + " --report " + dir.str("train.json") + " 2>&1",
                            out),
            0)
      << out;
  const json t = read_json(dir.str("train.json"));
  EXPECT_EQ(t["test"]["images"], 400);
  EXPECT_DOUBLE_EQ(t["test"]["accuracy"].get<double>(), svm["accuracy"].get<double>());
}

}  // namespace
