// gf/media.hpp against plain OpenCV calls: the modules loaded on first use give OpenCV's own bytes and frames.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "gf/media.hpp"

namespace fs = std::filesystem;
namespace media = gf::media;

namespace {
cv::Mat random_image(int w, int h, int type = CV_8UC3) {
  cv::Mat img(h, w, type);
  cv::randu(img, 0, 255);
  return img;
}
bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}
}  // namespace

TEST(Media, ImagesAreOpenCvsOwnBytesAndPixels) {
  const cv::Mat img = random_image(32, 24);
  std::vector<uchar> ours, theirs;
  ASSERT_TRUE(media::encode(".png", img, ours));
  ASSERT_TRUE(cv::imencode(".png", img, theirs));
  EXPECT_EQ(ours, theirs);
  EXPECT_TRUE(media::loaded(media::Module::kImage));
  ASSERT_TRUE(media::encode(".jpg", img, ours, {media::kJpegQuality, 72}));
  ASSERT_TRUE(cv::imencode(".jpg", img, theirs, {cv::IMWRITE_JPEG_QUALITY, 72}));
  EXPECT_EQ(ours, theirs);
  EXPECT_TRUE(same(media::decode(ours, media::kReadColor), cv::imdecode(theirs, cv::IMREAD_COLOR)));

  const std::string path = (fs::temp_directory_path() / ("gf_media_" + std::to_string(::getpid()) + ".png")).string();
  ASSERT_TRUE(media::write(path, img));
  EXPECT_TRUE(same(cv::imread(path, cv::IMREAD_COLOR), img));
  EXPECT_TRUE(same(media::read(path, media::kReadGrayscale), cv::imread(path, cv::IMREAD_GRAYSCALE)));
  EXPECT_TRUE(media::read(path + ".missing", media::kReadColor).empty());
  fs::remove(path);

  const std::string mod = media::module_path(media::Module::kImage);
  EXPECT_NE(mod.find("/gestureflow/media/gf_media_image.so"), std::string::npos) << mod;
  EXPECT_TRUE(fs::is_regular_file(mod)) << mod;
  EXPECT_FALSE(media::loaded(media::Module::kWindow));  // nothing here opened a window
}

TEST(Media, AVideoWrittenThroughTheModuleIsWhatVideoCaptureReads) {
  const std::string path = (fs::temp_directory_path() / ("gf_media_" + std::to_string(::getpid()) + ".avi")).string();
  {
    auto w = media::open_video_writer(path, media::fourcc('M', 'J', 'P', 'G'), 10, {64, 48});
    ASSERT_TRUE(w);
    EXPECT_TRUE(media::loaded(media::Module::kVideo));
    for (int i = 0; i < 5; ++i) w->write(random_image(64, 48));
    w->release();
  }
  EXPECT_EQ(media::fourcc('M', 'J', 'P', 'G'), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'));
  EXPECT_EQ(media::video_frame_count(path), 5);
  cv::VideoCapture cap(path);
  ASSERT_TRUE(cap.isOpened());
  cv::Mat f;
  int n = 0;
  while (cap.read(f)) {
    EXPECT_EQ(f.size(), cv::Size(64, 48));
    ++n;
  }
  EXPECT_EQ(n, 5);
  fs::remove(path);
  EXPECT_FALSE(media::open_video_writer((fs::temp_directory_path() / "gf_no_such_dir" / "x.avi").string(),
                                        media::fourcc('M', 'J', 'P', 'G'), 10, {64, 48}));
  EXPECT_EQ(media::video_frame_count(path + ".missing"), 0);
}
