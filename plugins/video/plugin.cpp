// The video plugin: video files and live cameras, through OpenCV's videoio (which brings FFmpeg and GStreamer: a
// plugin of their own, so a pipeline reading an image dataset does not load them).
#include "camera_source_node.hpp"
#include "gf/plugin.hpp"
#include "video_file_source_node.hpp"

static void register_nodes(gf::Registrar& r) {
  r.add<gf::VideoFileSourceNode>();
  r.add<gf::CameraSourceNode>();
}

GF_PLUGIN("video", GF_CORE_VERSION, register_nodes)
