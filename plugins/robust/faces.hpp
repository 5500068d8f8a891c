#pragma once
// The Faces packet of the robust plugin: face boxes found in a frame (FaceDetect), read by SkinAdaptive (to learn
// the person's skin and mask the face out) and HandSelect (to leave faces out of the candidates).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "gf/types.hpp"

namespace gf::robust {
struct Faces {
  std::vector<cv::Rect> boxes;  ///< image px
};
/// The face box grown by `grow` of its size each side, with `neck` of its height added below (the neck and the
/// throat are skin too), clipped to `image`.
cv::Rect face_and_neck(const cv::Rect& face, cv::Size image, double grow = 0.15, double neck = 0.6);
/// Where FaceDetect looks for its default cascade, in order (Debian's opencv-data: LBP, then Haar).
std::vector<std::string> default_cascade_paths();
}  // namespace gf::robust

GF_PACKET_TYPE(gf::robust::Faces, "Faces")
