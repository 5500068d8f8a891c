#include "faces.hpp"

namespace gf::robust {

cv::Rect face_and_neck(const cv::Rect& f, cv::Size image, double grow, double neck) {
  const int gx = static_cast<int>(f.width * grow), gy = static_cast<int>(f.height * grow);
  cv::Rect r(f.x - gx, f.y - gy, f.width + 2 * gx, f.height + 2 * gy + static_cast<int>(f.height * neck));
  return r & cv::Rect(0, 0, image.width, image.height);
}

std::vector<std::string> default_cascade_paths() {
  return {"/usr/share/opencv4/lbpcascades/lbpcascade_frontalface_improved.xml",
          "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml",
          "/usr/share/opencv/haarcascades/haarcascade_frontalface_default.xml",
          "/usr/local/share/opencv4/haarcascades/haarcascade_frontalface_default.xml"};
}

}  // namespace gf::robust
