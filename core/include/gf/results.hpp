#pragma once
/// @file results.hpp
/// The results file: JSON Lines, one record per frame and pipeline, written by ResultsWriter and read back by
/// `gestureflow compare`. Each line is complete JSON and is flushed as it is written, so a run that is killed
/// leaves a file that parses up to its last complete record.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gf/types.hpp"

namespace gf {

struct ResultRecord {
  std::uint64_t frame = 0;
  double t = 0;  ///< frame timestamp (s)
  std::string source;
  std::string pipeline;
  std::optional<std::string> truth;    ///< ground-truth label
  std::optional<std::string> gesture;  ///< recognized label (absent when no gesture was produced)
  double score = 0;
  bool rejected = false;
  std::string reason;
  std::optional<std::string> command;
  double e2e_ms = 0;                     ///< from the frame entering the graph to this record
  std::map<std::string, double> node_ms;  ///< process() time of every node on the frame's path
  std::map<std::string, double> node_cpu_ms;  ///< their CPU time, where the run measured it (RunOptions::cpu_time)
  std::optional<double> iou, pixel_precision, pixel_recall;  ///< mask vs ground truth, where both exist
};

/// One line of JSON, without the newline.
GF_API std::string to_json_line(const ResultRecord& r);

struct ResultsFile {
  std::vector<ResultRecord> records;
  std::vector<std::string> warnings;  ///< e.g. a truncated last line
};

/// Reads a results file. A truncated last line is a warning; a malformed line elsewhere throws
/// std::runtime_error naming the file and line.
GF_API ResultsFile read_results(const std::string& path);

/// IoU, precision and recall of a predicted 0/255 mask against a truth mask (same size).
struct MaskScores {
  double iou = 0, precision = 0, recall = 0;
};
GF_API MaskScores score_mask(const cv::Mat& predicted, const cv::Mat& truth);

}  // namespace gf
