#include "gf/types.hpp"

#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "gf/version.hpp"

namespace gf {

const char* core_build_id() { return GF_BUILD_ID; }

std::string build_id_mismatch(const std::string& plugin_id, const std::string& core_id) {
  // "key-value" words; a value may itself hold dashes ("compiler-gcc-12").
  auto words = [](const std::string& id) {
    std::map<std::string, std::string> m;
    std::istringstream in(id);
    std::string w;
    while (in >> w) {
      const auto dash = w.find('-');
      if (dash != std::string::npos) m[w.substr(0, dash)] = w.substr(dash + 1);
    }
    return m;
  };
  const auto p = words(plugin_id), c = words(core_id);
  auto value = [](const std::map<std::string, std::string>& m, const std::string& k) {
    auto it = m.find(k);
    return it == m.end() ? std::string("(not recorded)") : it->second;
  };
  auto major_minor = [](std::string v) {  // "3.2.0" (an older build id) -> "3.2"
    const auto a = v.find('.');
    const auto b = a == std::string::npos ? a : v.find('.', a + 1);
    return b == std::string::npos ? v : v.substr(0, b);
  };
  std::string out;
  const struct {
    const char* key;
    const char* what;
  } checked[] = {{"stdlib", "C++ standard library"}, {"cxx11abi", "libstdc++ string ABI (_GLIBCXX_USE_CXX11_ABI)"},
                 {"opencv", "OpenCV major.minor"}};
  for (const auto& k : checked) {
    std::string pv = value(p, k.key), cv = value(c, k.key);
    if (std::string(k.key) == "opencv") {
      pv = major_minor(pv);
      cv = major_minor(cv);
    }
    if (pv != cv) out += (out.empty() ? "" : "; ") + std::string(k.what) + ": plugin " + pv + ", core " + cv;
  }
  return out;
}

namespace {
struct PacketTypes {
  std::mutex mu;
  std::deque<std::string> names{"Frame", "Mask", "HandRegions", "Features", "Gesture", "Command", "RobotState"};
  struct Cpp {
    std::string type;  ///< typeid name; empty when registered by name only
    std::size_t size = 0;
  };
  std::deque<Cpp> cpp{{typeid(Frame).name(), sizeof(Frame)},         {typeid(Mask).name(), sizeof(Mask)},
                      {typeid(HandRegions).name(), sizeof(HandRegions)}, {typeid(Features).name(), sizeof(Features)},
                      {typeid(Gesture).name(), sizeof(Gesture)},     {typeid(Command).name(), sizeof(Command)},
                      {typeid(RobotState).name(), sizeof(RobotState)}};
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

PortType register_packet_type(const std::string& name, const char* cpp_type, std::size_t size) {
  auto& pt = packet_types();
  std::lock_guard<std::mutex> lk(pt.mu);
  const std::string want = cpp_type ? cpp_type : "";
  for (std::size_t i = 0; i < pt.names.size(); ++i) {
    if (pt.names[i] != name) continue;
    auto& have = pt.cpp[i];
    if (!want.empty() && !have.type.empty() && (have.type != want || have.size != size))
      throw std::logic_error("packet type '" + name + "' is already registered for C++ type " + have.type + " (" +
                             std::to_string(have.size) + " bytes); registering it again for " + want + " (" +
                             std::to_string(size) + " bytes) would alias two payloads: rename one, or share one header");
    if (have.type.empty() && !want.empty()) have = {want, size};
    return PortType(static_cast<std::uint16_t>(i));
  }
  if (name.empty()) throw std::invalid_argument("a packet type needs a name");
  if (pt.names.size() >= 65535) throw std::length_error("too many packet types");
  pt.names.push_back(name);
  pt.cpp.push_back({want, want.empty() ? 0 : size});
  return PortType(static_cast<std::uint16_t>(pt.names.size() - 1));
}

PortType register_packet_type(const std::string& name) { return register_packet_type(name, nullptr, 0); }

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
