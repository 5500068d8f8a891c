#pragma once
// A TFLite model (.tflite, a FlatBuffer) read by the project's own code and built as an OpenCV dnn network: Debian
// 12's OpenCV (4.6) has no TFLite reader, and the hand models that MediaPipe ships as an npm package are TFLite files
// with float16 weights. Only float32 graphs of these operator kinds are built: DEQUANTIZE (of a constant),
// CONV_2D, DEPTHWISE_CONV_2D, ADD, FULLY_CONNECTED, LOGISTIC, MAX_POOL_2D, AVERAGE_POOL_2D, MEAN over height and
// width, RELU, RELU6 (and the fused activations NONE, RELU, RELU6). Anything else is refused with its name and index.
// Every offset of the file is checked against its size before it is read: a truncated or foreign file is an error,
// never a read out of bounds.
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

namespace gf::robust {

struct TfliteTensorInfo {
  std::string name;
  std::vector<int> shape;  ///< as the file gives it (NHWC for images)
};

struct TfliteNet {
  cv::dnn::Net net;                      ///< input "input" takes an NCHW float blob
  TfliteTensorInfo input;                ///< the graph's one input (1 x H x W x C)
  std::vector<TfliteTensorInfo> outputs;  ///< in the file's order
  std::vector<cv::String> output_layers;  ///< the dnn layers that give them, for Net::forward
  int operators = 0;                     ///< how many operators the file's graph has
};

/// Reads `path`. On failure returns false and sets `error` to "PATH: what" (not a TFLite file, truncated, an
/// unsupported operator or tensor type, a shape it cannot build).
bool load_tflite(const std::string& path, TfliteNet& out, std::string& error);
/// The same from bytes in memory; `name` stands for the file in messages.
bool load_tflite_bytes(const std::vector<unsigned char>& bytes, const std::string& name, TfliteNet& out, std::string& error);

/// TFLite's name for a builtin operator code ("CONV_2D"; "op 123" when unknown here).
std::string tflite_op_name(int code);

}  // namespace gf::robust
