#pragma once
// Hand geometry of the robust pipeline, shared by HandSelect, HandShapeFeatures and the tests.
//
// For one skin region: the palm is the inscribed circle of the region (the maximum of its distance transform);
// the arm direction is where the region enters from the image border (the border side with the most region
// pixels: the direction from the palm to their centroid), or straight down when it touches no border; the wrist
// cut drops every pixel farther than `cut` palm radii beyond the palm centre along the arm direction and keeps the
// part connected to the palm, so a forearm entering from the border becomes a hand instead of a rejection. Then the
// palm is found again on the cut hand. Finger crossings count the runs of hand pixels along circles around the palm
// (radii in palm radii), leaving out the sector around the arm.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "gf/types.hpp"

namespace gf::robust {

struct HandPose {
  cv::Point2d palm;            ///< palm centre (image px)
  double radius = 0;           ///< palm radius (px): the inscribed circle
  cv::Point2d arm_dir{0, 1};   ///< unit vector from the palm towards the wrist/forearm
  bool from_border = false;    ///< the arm direction came from a border contact (else assumed down)
  double entry = 0;            ///< pixels left on that border side after the wrist cut, in palm radii (a cut hand: ~0)
  double aside = 0;            ///< pixels on the other three borders after the wrist cut, in palm radii (a hand: ~0)
  double contact = 0;          ///< pixels on any border before the cut, in the cut hand's palm radii (a forearm: ~2)
  bool cut = false;            ///< the wrist cut removed pixels
  double score = 0;            ///< hand score of the region (see HandSelect)
  int fingers = 0;             ///< crossings on the circle at 2 palm radii
  std::string side;            ///< "left" / "right" in the image when two hands are kept, else ""
};

struct HandPoses {
  std::vector<HandPose> hands;  ///< one per region of the matching HandRegions, same order
};

struct GeometryParams {
  double cut = 1.3;               ///< wrist line, palm radii beyond the palm centre along the arm
  double exclude_deg = 100;       ///< sector around the arm left out of the finger crossings
  double min_run_ratio = 0.12;    ///< a crossing run must be at least this many palm radii long (arc)
};

/// Buffers analyse_region() works in, kept by a caller between frames (HandSelect, SkinAdaptive's hand score,
/// HandShapeFeatures), so no frame allocates them again; grown to the largest region seen (scratch_image).
struct GeometryScratch {
  cv::Mat padded, dt, dt_temp, labels, keep;
};

/// Palm and arm direction of a region mask (CV_8UC1 0/255, image-sized or a crop at `offset` of an image of `image`
/// size), the wrist cut applied in place to `region` (its own pixels: the Mat keeps its buffer). Returns false for an
/// empty region. `scratch` may be null (buffers of its own).
bool analyse_region(cv::Mat& region, cv::Point offset, cv::Size image, const GeometryParams& p, HandPose& pose,
                    GeometryScratch* scratch = nullptr);

/// Runs of set pixels along the circle of `radius` px around `c`, leaving out `exclude_deg` around `arm_dir`;
/// runs shorter than `min_run` px of arc are not counted.
int circle_runs(const cv::Mat& mask, cv::Point2d c, double radius, cv::Point2d arm_dir, double exclude_deg, double min_run);

/// The hand normalised: rotated so the arm points down, scaled so the palm radius is `size` / 6.4 px, the palm
/// centre at (size/2, size/2 + 0.9 r) — fingers up to 4.1 radii above the palm centre and 3.2 to each side fit.
cv::Mat normalised_crop(const cv::Mat& mask, const HandPose& pose, int size, int interpolation);

}  // namespace gf::robust

GF_PACKET_TYPE(gf::robust::HandPoses, "HandPoses")
