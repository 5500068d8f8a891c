#include "gf/media.hpp"

#include <dlfcn.h>

#include <atomic>
#include <filesystem>
#include <mutex>

#include "../media/media_api.hpp"

namespace fs = std::filesystem;

namespace gf::media {
namespace {

struct ModuleInfo {
  const char* file;
  const char* entry;
  const char* what;
};
constexpr ModuleInfo kModules[] = {
    {"gf_media_image.so", "gf_media_image_api", "image files (OpenCV imgcodecs)"},
    {"gf_media_video.so", "gf_media_video_api", "video files (OpenCV videoio)"},
    {"gf_media_window.so", "gf_media_window_api", "windows (OpenCV highgui)"},
};

// A module's table once it is loaded (what loaded() reports); null before, and for good if it cannot be.
std::atomic<const void*> g_table[3];

// <the folder this library is in>/gestureflow/media: build/lib/gestureflow/media in a build tree,
// <libdir>/gestureflow/media installed (as plugins are in .../gestureflow/plugins).
std::string folder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&folder), &info) && info.dli_fname) {
    std::error_code ec;
    const fs::path self = fs::weakly_canonical(info.dli_fname, ec);
    if (!self.empty()) return (self.parent_path() / "gestureflow" / "media").string();
  }
  return {};
}

const void* load(Module m) {
  static std::once_flag once[3];
  static std::string error[3];
  const auto i = static_cast<std::size_t>(m);
  std::call_once(once[i], [&] {
    const std::string path = module_path(m);
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char* e = dlerror();
      error[i] = "cannot load " + path + ", needed for " + kModules[i].what + ": " + (e ? e : "unknown error") +
                 " (is the install complete?)";
      return;
    }
    using Entry = const void* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(h, kModules[i].entry));
    const void* t = entry ? entry() : nullptr;
    // Every table starts with its version.
    if (!t || *static_cast<const int*>(t) != detail::kApiVersion) {
      error[i] = path + " is not a gestureflow media module of this version (entry point " +
                 kModules[i].entry + ")";
      return;
    }
    g_table[i] = t;
  });
  const void* t = g_table[i].load();
  if (!t) throw MediaUnavailable(error[i]);
  return t;
}

const detail::ImageApi& image() { return *static_cast<const detail::ImageApi*>(load(Module::kImage)); }
const detail::VideoApi& video() { return *static_cast<const detail::VideoApi*>(load(Module::kVideo)); }
const detail::WindowApi& window() { return *static_cast<const detail::WindowApi*>(load(Module::kWindow)); }

}  // namespace

bool loaded(Module m) { return g_table[static_cast<std::size_t>(m)].load() != nullptr; }

std::string module_path(Module m) {
  if (const char* env = std::getenv("GESTUREFLOW_MEDIA_DIR"); env && *env)
    return (fs::path(env) / kModules[static_cast<std::size_t>(m)].file).string();
  return (fs::path(folder()) / kModules[static_cast<std::size_t>(m)].file).string();
}

cv::Mat decode(const std::vector<unsigned char>& bytes, int flags) { return image().decode(bytes, flags); }
bool encode(const std::string& ext, const cv::Mat& img, std::vector<unsigned char>& out,
            const std::vector<int>& params) {
  return image().encode(ext, img, out, params);
}
bool write(const std::string& path, const cv::Mat& img, const std::vector<int>& params) {
  return image().write(path, img, params);
}
cv::Mat read(const std::string& path, int flags) { return image().read(path, flags); }
void prepare_image_codecs() {
  try {
    std::vector<unsigned char> out;
    image().encode(".png", cv::Mat(1, 1, CV_8UC1, cv::Scalar(0)), out, {});
  } catch (...) {
  }
}

std::unique_ptr<VideoWriter> open_video_writer(const std::string& path, int fourcc, double fps, cv::Size size) {
  return video().open_writer(path, fourcc, fps, size);
}
long long video_frame_count(const std::string& path) { return video().frame_count(path); }

int show(const std::string& title, const cv::Mat& img, int wait_ms) { return window().show(title, img, wait_ms); }

}  // namespace gf::media
