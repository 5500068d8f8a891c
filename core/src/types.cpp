#include "gf/types.hpp"

#include <chrono>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "gf/version.hpp"

namespace gf {

const char* core_build_id() { return GF_BUILD_ID; }

namespace {
struct PacketTypes {
  std::mutex mu;
  std::deque<std::string> names{"Frame", "Mask", "HandRegions", "Features", "Gesture", "Command", "RobotState"};
};
PacketTypes& packet_types() {
  static PacketTypes* t = new PacketTypes;  // never destroyed: names outlive every plugin's static destructors
  return *t;
}
}  // namespace

const char* port_type_name(PortType t) {
  auto& pt = packet_types();
  std::lock_guard<std::mutex> lk(pt.mu);
  return t.id() < pt.names.size() ? pt.names[t.id()].c_str() : "?";
}

PortType register_packet_type(const std::string& name) {
  auto& pt = packet_types();
  std::lock_guard<std::mutex> lk(pt.mu);
  for (std::size_t i = 0; i < pt.names.size(); ++i)
    if (pt.names[i] == name) return PortType(static_cast<std::uint16_t>(i));
  if (name.empty()) throw std::invalid_argument("a packet type needs a name");
  if (pt.names.size() >= 65535) throw std::length_error("too many packet types");
  pt.names.push_back(name);
  return PortType(static_cast<std::uint16_t>(pt.names.size() - 1));
}

std::vector<std::string> packet_type_names() {
  auto& pt = packet_types();
  std::lock_guard<std::mutex> lk(pt.mu);
  return {pt.names.begin(), pt.names.end()};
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
