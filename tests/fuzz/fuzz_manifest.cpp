// Fuzzes the dataset manifest parser: the input is written as a CSV manifest (or YAML, when it starts with '#y')
// in a scratch folder and read with load_dataset. It must end in a Dataset or a DatasetError naming the file.
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "gf/dataset.hpp"
#include "gf/log.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  gf::set_log_level("off");
  if (const std::string d = gf::fuzz::seed_dir(); !d.empty()) {
    gf::fuzz::write_seed(d, "manifest.csv", "path,label,person\na/1.png,1,p1\nb/2.png,2,p2\n\"c,d/3.png\",3,p3\n");
    gf::fuzz::write_seed(d, "manifest_mask.csv", "path,label,mask\nx.png,five,x.mask.png\n../up.png,1,\n");
    gf::fuzz::write_seed(d, "manifest.yaml", "#y\n- {path: a.png, label: 1}\n- {path: b.png, label: 2, person: p}\n");
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool yaml = size >= 2 && data[0] == '#' && data[1] == 'y';
  const std::string path = gf::fuzz::write_input(yaml ? "manifest.yaml" : "manifest.csv", data, size);
  for (const char* split : {"all", "train"}) {
    gf::DatasetOptions opt;
    opt.split = split;
    try {
      const gf::Dataset ds = gf::load_dataset(path, opt);
      (void)ds.items.size();
    } catch (const gf::DatasetError&) {
    }
  }
  return 0;
}
