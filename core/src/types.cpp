#include "gf/types.hpp"

#include "gf/version.hpp"

namespace gf {

const char* core_build_id() { return GF_BUILD_ID; }

const char* port_type_name(PortType t) {
  switch (t) {
    case PortType::Frame: return "Frame";
    case PortType::Mask: return "Mask";
    case PortType::HandRegions: return "HandRegions";
    case PortType::Features: return "Features";
    case PortType::Gesture: return "Gesture";
    case PortType::Command: return "Command";
    case PortType::RobotState: return "RobotState";
  }
  return "?";
}

void Packet::bad_get(PortType wanted) const {
  if (!data_) throw std::logic_error(std::string("empty packet read as ") + port_type_name(wanted));
  throw std::logic_error(std::string("packet of type ") + port_type_name(type_) + " read as " +
                         port_type_name(wanted));
}

}  // namespace gf
