// Fuzzes the label-track parser (`<video>.labels.csv`: frame,label rows): LabelTrack::load on the input must
// load or throw std::runtime_error naming the file and line, and a loaded track answers any frame.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_util.hpp"
#include "gf/label_track.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const std::string d = gf::fuzz::seed_dir(); !d.empty()) {
    gf::fuzz::write_seed(d, "track.csv", "frame,label\n0,1\n30,2\n60,\n90,five\n");
    gf::fuzz::write_seed(d, "track_crlf.csv", "frame,label\r\n0,\"1\"\r\n10,3\r\n");
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gf::fuzz::write_input("track.labels.csv", data, size);
  try {
    const gf::LabelTrack t = gf::LabelTrack::load(path);
    for (long long f : {0LL, 1LL, 59LL, 1000000LL, -1LL}) (void)t.at(f);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
