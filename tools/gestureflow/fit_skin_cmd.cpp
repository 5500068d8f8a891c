// gestureflow fit-skin — fits the (Cb, Cr) Gaussian of SkinYCbCrOtsu from a labeled pixel table and prints it as
// YAML for the node's params.
#include "fit_skin_cmd.hpp"

#include <cstdio>
#include <iostream>

#include "skin_model.hpp"

namespace gf::cli {

std::function<int()> add_fit_skin_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto* c = app.add_subcommand("fit-skin", "Fit SkinYCbCrOtsu's (Cb, Cr) mean and covariance from a labeled pixel table");
  c->footer("TABLE: CSV with header B,G,R,S (S = 1 skin, 2 non-skin), as ../shared/data/uci-skin/Skin_NonSkin.txt.\n"
            "Prints params to paste under the node, and the fitted model's true/false positive rates at similarity > 127.");
  c->add_option("table", *path, "labeled pixel table")->required();
  return [path]() -> int {
    SkinFit fit;
    try {
      fit = fit_skin_table(*path);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 2;
    }
    const auto& m = fit.model;
    std::printf("# fitted by gestureflow fit-skin from %s: %zu skin and %zu non-skin pixels\n", path->c_str(), fit.skin,
                fit.non_skin);
    std::printf("# at similarity > 127: true positive rate %.4f, false positive rate %.4f\n", fit.tpr, fit.fpr);
    std::printf("params:\n  mean: [%.4f, %.4f]\n  cov: [%.4f, %.4f, %.4f, %.4f]\n", m.mean[0], m.mean[1], m.cov[0],
                m.cov[1], m.cov[2], m.cov[3]);
    return 0;
  };
}

}  // namespace gf::cli
