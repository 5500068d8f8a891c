// Fuzzes the TFLite reader (plugins/robust/tflite_net.cpp, what HandLandmarks loads its network with): the input is
// a .tflite file. It must build a network or return an error naming the file, never read out of bounds; a network
// it builds with a small input runs once on zeros (OpenCV may refuse shapes that do not fit: cv::Exception).
// Seeds: small graphs written by tests/robust/tflite_writer.hpp (a convolution, with float32 weights and with
// float16 ones behind a DEQUANTIZE, SAME and VALID, a fused RELU6).
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "tflite_net.hpp"
#include "tflite_writer.hpp"

namespace {
void write_seeds(const std::string& dir) {
  cv::RNG rng(1);
  const int sz[] = {2, 3, 3, 3};
  cv::Mat w(4, sz, CV_32F), b(1, 2, CV_32F);
  rng.fill(w, cv::RNG::UNIFORM, -1, 1);
  rng.fill(b, cv::RNG::UNIFORM, -1, 1);
  int k = 0;
  for (bool fp16 : {false, true})
    for (int padding : {0, 1}) {
      const auto bytes = gf::test::tflite::conv_model(6, 5, 3, w, b, 1 + padding, padding, 3 * padding, fp16);
      gf::fuzz::write_seed(dir, "conv" + std::to_string(k++) + ".tflite", std::string(bytes.begin(), bytes.end()));
    }
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::setNumThreads(0);  // the network on the calling thread
  if (const std::string d = gf::fuzz::seed_dir(); !d.empty()) {
    write_seeds(d);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  gf::robust::TfliteNet net;
  std::string error;
  if (!gf::robust::load_tflite_bytes(bytes, "fuzz.tflite", net, error)) {
    if (error.rfind("fuzz.tflite: ", 0) != 0) __builtin_trap();  // every error names the file
    return 0;
  }
  const auto& s = net.input.shape;
  if (s.size() == 4 && 1LL * s[1] * s[2] * s[3] <= 4096) {  // (the reader bounds each dimension to 1..2^24)
    try {
      const int shape[] = {1, s[3], s[1], s[2]};
      net.net.setInput(cv::Mat(4, shape, CV_32F, cv::Scalar(0)));
      std::vector<cv::Mat> out;
      net.net.forward(out, net.output_layers);
    } catch (const cv::Exception&) {
    }
  }
  return 0;
}
