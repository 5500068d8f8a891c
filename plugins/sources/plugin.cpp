// The sources plugin: labeled image datasets. It links no OpenCV codec: images decode through gf/media.hpp, whose
// image module loads with the first file. Video files and cameras are the video plugin's (plugins/video).
#include "gf/plugin.hpp"
#include "image_folder_source_node.hpp"

static void register_nodes(gf::Registrar& r) { r.add<gf::ImageFolderSourceNode>(); }

GF_PLUGIN("sources", GF_CORE_VERSION, register_nodes)
