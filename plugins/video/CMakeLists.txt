gf_add_plugin(gf_video
  plugin.cpp
  video_file_source_node.cpp
  camera_source_node.cpp)
