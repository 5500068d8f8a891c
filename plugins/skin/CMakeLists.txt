gf_add_plugin(gf_skin plugin.cpp skin_rgb_hsv_node.cpp)
