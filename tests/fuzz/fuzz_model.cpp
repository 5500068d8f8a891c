// Fuzzes the model loader: the input is a model file (YAML header + the SVM's libsvm text and scaling, or the
// template model's contours), read by SvmModel::load and TemplateModel::load. It must load or throw ModelError;
// a model that loads must answer a prediction with a finite score.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz_util.hpp"
#include "learn.hpp"
#include "svm_model.hpp"
#include "template_model.hpp"

namespace {
std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_seeds(const std::string& dir) {
  using namespace gf::learn;
  TrainSet set;
  set.layout = {"a", "b", "c"};
  set.classes = {"1", "2", "3"};
  for (int i = 0; i < 30; ++i) {
    const int c = i % 3;
    set.x.push_back({c + 0.1 * (i % 5), 1.0 - c * 0.3 + 0.05 * (i % 3), 0.5 * c});
    set.y.push_back(c);
  }
  SvmTrainOptions opt;
  opt.folds = 3;
  opt.log2c = {0, 2};
  opt.log2g = {-2, 0};
  opt.jobs = 1;
  const std::string svm = (gf::fuzz::scratch() / "seed_svm.yaml").string();
  SvmModel::train(set, opt, nullptr).save(svm);
  gf::fuzz::write_seed(dir, "svm.yaml", slurp(svm));
  TemplateTrainOptions topt;
  topt.features = set.layout;
  const std::string tpl = (gf::fuzz::scratch() / "seed_template.yaml").string();
  TemplateModel::train(set, topt, nullptr).save(tpl);
  gf::fuzz::write_seed(dir, "template.yaml", slurp(tpl));
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const std::string d = gf::fuzz::seed_dir(); !d.empty()) {
    write_seeds(d);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gf::learn;
  const std::string path = gf::fuzz::write_input("model.yaml", data, size);
  try {
    const SvmModel m = SvmModel::load(path);
    const Prediction p = m.predict(std::vector<double>(m.header().features.size(), 0.5));
    if (!std::isfinite(p.score)) __builtin_trap();
  } catch (const ModelError&) {
  }
  try {
    const TemplateModel m = TemplateModel::load(path);
    const Prediction p = m.predict(std::vector<double>(m.header().features.size(), 0.5));
    if (!std::isfinite(p.score)) __builtin_trap();
  } catch (const ModelError&) {
  }
  return 0;
}
