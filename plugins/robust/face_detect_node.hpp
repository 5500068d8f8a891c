#pragma once
// FaceDetect — faces in the frame by OpenCV's cascade detector (Debian's opencv-data ships the trained cascades:
// lbpcascade_frontalface_improved.xml under /usr/share/opencv4/lbpcascades/, the Haar ones beside), run on a copy of the frame
// scaled down to `max_width`, every `every` frames (the boxes are kept in between).
//
// Inputs:  FRAME (Frame)
// Outputs: FACES (Faces: boxes in image px)
// Params:  cascade string = "" (a cascade XML; empty: Debian's LBP frontal-face cascade, else its Haar one),
//          max_width int = 240, min_size double = 0.15 (smallest face, share of the image height), every int = 1,
//          neighbours int = 4
#include <opencv2/objdetect.hpp>

#include "faces.hpp"
#include "gf/param_schema.hpp"

namespace gf::robust {

struct FaceDetectParams {
  std::string cascade;
  int max_width = 240;
  double min_size = 0.15;
  int every = 1;
  int neighbours = 4;
  static const ParamSchema<FaceDetectParams>& schema();
};


class FaceDetectNode : public Node {
 public:
  static constexpr In<Frame> kFrame{"FRAME", "BGR frame"};
  static constexpr Out<Faces> kFaces{"FACES", "face boxes (image px)"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  FaceDetectParams p_;
  cv::CascadeClassifier cascade_;
  std::vector<cv::Rect> last_;
  long long n_ = 0;
  cv::Mat gray_, small_;  // kept between frames: no image allocated once warm
};

}  // namespace gf::robust
