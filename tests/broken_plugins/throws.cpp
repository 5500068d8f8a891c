// A plugin whose registration function throws: the exception must not cross the entry point.
#include <stdexcept>

#include "gf/plugin.hpp"
static void register_nodes(gf::Registrar&) { throw std::runtime_error("boom while registering"); }
GF_PLUGIN("throws", "1", register_nodes)
