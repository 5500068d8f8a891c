#include "gf/types.hpp"

#include <chrono>
#include <thread>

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

const std::vector<TraceEntry>& Packet::trace() const {
  static const std::vector<TraceEntry> none;
  return trace_ ? *trace_ : none;
}

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void sleep_until_steady(double t) {
  const double now = steady_seconds();
  if (now < t) std::this_thread::sleep_for(std::chrono::duration<double>(t - now));
}

void Packet::bad_get(PortType wanted) const {
  if (!data_) throw std::logic_error(std::string("empty packet read as ") + port_type_name(wanted));
  throw std::logic_error(std::string("packet of type ") + port_type_name(type_) + " read as " +
                         port_type_name(wanted));
}

}  // namespace gf
