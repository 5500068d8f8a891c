gf_add_plugin(gf_classifiers plugin.cpp finger_count_rule_node.cpp)
