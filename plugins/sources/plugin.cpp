// The sources plugin: datasets, video files and live cameras.
#include "camera_source_node.hpp"
#include "gf/plugin.hpp"
#include "image_folder_source_node.hpp"
#include "video_file_source_node.hpp"

static void register_nodes(gf::Registrar& r) {
  r.add<gf::ImageFolderSourceNode>();
  r.add<gf::VideoFileSourceNode>();
  r.add<gf::CameraSourceNode>();
}

GF_PLUGIN("sources", GF_CORE_VERSION, register_nodes)
