#include "gf/results.hpp"

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace gf {

using nlohmann::json;

std::string to_json_line(const ResultRecord& r) {
  json j;
  j["frame"] = r.frame;
  j["t"] = r.t;
  j["source"] = r.source;
  j["pipeline"] = r.pipeline;
  j["truth"] = r.truth ? json(*r.truth) : json(nullptr);
  j["gesture"] = r.gesture ? json(*r.gesture) : json(nullptr);
  j["score"] = r.score;
  j["rejected"] = r.rejected;
  j["reason"] = r.reason;
  j["command"] = r.command ? json(*r.command) : json(nullptr);
  j["e2e_ms"] = r.e2e_ms;
  j["node_ms"] = r.node_ms;
  if (!r.node_cpu_ms.empty()) j["node_cpu_ms"] = r.node_cpu_ms;
  if (r.iou) {
    j["iou"] = *r.iou;
    j["pixel_precision"] = *r.pixel_precision;
    j["pixel_recall"] = *r.pixel_recall;
  }
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);  // a file name that is not UTF-8: U+FFFD, not an exception
}

static std::optional<std::string> opt_string(const json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  return it->get<std::string>();
}

ResultsFile read_results(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open results file");
  ResultsFile out;
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const bool complete = !in.eof();  // getline stopped at a newline (test before peek(), which may set eof)
    const bool last = in.peek() == std::char_traits<char>::eof();
    if (line.empty()) continue;
    json j;
    try {
      j = json::parse(line);
      ResultRecord r;
      r.frame = j.at("frame").get<std::uint64_t>();
      r.t = j.value("t", 0.0);
      r.source = j.value("source", "");
      r.pipeline = j.value("pipeline", "");
      r.truth = opt_string(j, "truth");
      r.gesture = opt_string(j, "gesture");
      r.score = j.value("score", 0.0);
      r.rejected = j.value("rejected", false);
      r.reason = j.value("reason", "");
      r.command = opt_string(j, "command");
      r.e2e_ms = j.value("e2e_ms", 0.0);
      if (j.contains("node_ms")) r.node_ms = j["node_ms"].get<std::map<std::string, double>>();
      if (j.contains("node_cpu_ms")) r.node_cpu_ms = j["node_cpu_ms"].get<std::map<std::string, double>>();
      if (j.contains("iou")) {
        r.iou = j["iou"].get<double>();
        r.pixel_precision = j.value("pixel_precision", 0.0);
        r.pixel_recall = j.value("pixel_recall", 0.0);
      }
      if (!complete) {
        // A killed writer can leave a last line that happens to parse but has no newline: keep it, say so.
        out.warnings.push_back(path + ":" + std::to_string(lineno) + ": last record has no newline (run was cut short?)");
      }
      out.records.push_back(std::move(r));
    } catch (const std::exception& e) {
      if (last || !complete) {
        out.warnings.push_back(path + ":" + std::to_string(lineno) +
                               ": truncated last record ignored (the run was cut short)");
        break;
      }
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": not a results record: " + e.what());
    }
  }
  return out;
}

MaskScores score_mask(const cv::Mat& predicted, const cv::Mat& truth) {
  CV_Assert(predicted.size() == truth.size() && predicted.type() == CV_8UC1 && truth.type() == CV_8UC1);
  cv::Mat p = predicted > 0, t = truth > 0;
  const double tp = cv::countNonZero(p & t);
  const double fp = cv::countNonZero(p & ~t);
  const double fn = cv::countNonZero(~p & t);
  MaskScores s;
  s.iou = (tp + fp + fn) > 0 ? tp / (tp + fp + fn) : 1.0;
  s.precision = (tp + fp) > 0 ? tp / (tp + fp) : (fn == 0 ? 1.0 : 0.0);
  s.recall = (tp + fn) > 0 ? tp / (tp + fn) : 1.0;
  return s;
}

}  // namespace gf
