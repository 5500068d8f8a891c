gf_add_plugin(gf_sources
  plugin.cpp
  image_folder_source_node.cpp)
