gf_add_plugin(gf_policy plugin.cpp command_policy_node.cpp)
