#pragma once
/// @file media.hpp
/// Image files, video files and windows through OpenCV's imgcodecs, videoio and highgui, loaded on first use.
///
/// On Debian those three modules pull in GDAL, FFmpeg, GStreamer and a GUI toolkit: linked, they cost a process
/// ~0.2 s and ~70 MB before it does anything. The core and the command therefore do not link them; each group
/// below lives in a small module of its own beside the core (`<libdir>/gestureflow/media/gf_media_image.so`,
/// `gf_media_video.so`, `gf_media_window.so`) that the first call of the group loads. A pipeline that decodes
/// nothing, writes no video and opens no window never maps them. The calls behave as the OpenCV functions named
/// beside them; a module that cannot be loaded throws MediaUnavailable naming the file and the loader's reason.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "gf/types.hpp"

namespace gf::media {

/// A media module could not be loaded (missing or broken install): the message names the file.
class GF_API MediaUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Module { kImage, kVideo, kWindow };
/// Whether a module is loaded in this process (tests, diagnostics). Never loads it.
GF_API bool loaded(Module m);
/// The file a module loads from (for messages and docs).
GF_API std::string module_path(Module m);

// ---- images (imgcodecs) -----------------------------------------------------------------------------------------
/// cv::imdecode. Throws cv::Exception as it does.
GF_API cv::Mat decode(const std::vector<unsigned char>& bytes, int flags);
/// cv::imencode of `img` to the format of `ext` (".png", ".jpg"), with cv::imwrite's params (e.g. JPEG quality).
GF_API bool encode(const std::string& ext, const cv::Mat& img, std::vector<unsigned char>& out,
                   const std::vector<int>& params = {});
/// cv::imwrite.
GF_API bool write(const std::string& path, const cv::Mat& img, const std::vector<int>& params = {});
/// cv::imread.
GF_API cv::Mat read(const std::string& path, int flags);
/// Loads the image module and lets OpenCV build its list of codecs on the calling thread, before that thread starts
/// decoding threads: OpenCV builds the list on first use behind a function-local static, and ThreadSanitizer cannot
/// see the uninstrumented library's check of that static, so a first use racing on two threads is reported (seen in
/// a CI run of `gestureflow train`). Never throws: a module that cannot load says so on the first decode.
GF_API void prepare_image_codecs();
/// cv::IMWRITE_JPEG_QUALITY and cv::IMREAD_* without including imgcodecs.hpp.
inline constexpr int kJpegQuality = 1;
inline constexpr int kReadColor = 1, kReadGrayscale = 0;

// ---- video files (videoio) --------------------------------------------------------------------------------------
/// cv::VideoWriter::fourcc.
constexpr int fourcc(char c1, char c2, char c3, char c4) {
  return (c1 & 255) + ((c2 & 255) << 8) + ((c3 & 255) << 16) + ((c4 & 255) << 24);
}
class GF_API VideoWriter {
 public:
  virtual ~VideoWriter() = default;
  virtual void write(const cv::Mat& frame) = 0;
  virtual void release() = 0;
};
/// cv::VideoWriter(path, fourcc, fps, size): nullptr when it does not open.
GF_API std::unique_ptr<VideoWriter> open_video_writer(const std::string& path, int fourcc, double fps, cv::Size size);
/// cv::VideoCapture(path).get(CAP_PROP_FRAME_COUNT): 0 when it does not open or cannot tell.
GF_API long long video_frame_count(const std::string& path);

// ---- windows (highgui) ------------------------------------------------------------------------------------------
/// cv::imshow then cv::waitKey(wait_ms): the key pressed, -1 for none. Throws cv::Exception as they do.
GF_API int show(const std::string& title, const cv::Mat& img, int wait_ms);

}  // namespace gf::media
