#include "skin_ycbcr_otsu_node.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "gf/files.hpp"

namespace gf {

const ParamSchema<SkinYCbCrOtsuParams>& SkinYCbCrOtsuParams::schema() {
  static const auto s = ParamSchema<SkinYCbCrOtsuParams>::build([](auto& d) {
    using P = SkinYCbCrOtsuParams;
    d.field(&P::mean, "mean", "Gaussian mean (Cb, Cr)").size(2).range(0, 255);
    d.field(&P::cov, "cov", "covariance, row-major 2x2").size(4).range(-1e6, 1e6);
    d.field(&P::threshold, "threshold", "similarity threshold (0 = Otsu)").range(0, 255);
    d.field(&P::model, "model", "a skin model file written by its trainer (replaces mean/cov; empty = off)");
  });
  return s;
}

void write_skin_model(const std::string& path, const SkinGaussian& g, const YAML::Node& training) {
  YAML::Emitter e;
  YAML::Node n;
  n["gestureflow_model"] = 1;
  n["kind"] = "skin_gaussian";
  for (double v : g.mean) n["mean"].push_back(v);
  for (double v : g.cov) n["cov"].push_back(v);
  n["training"] = training;
  e << n;
  write_file_atomic(path, std::string(e.c_str()) + "\n");
}

SkinGaussian read_skin_model(const std::string& path) {
  YAML::Node n;
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not a skin model file (" + e.msg + ")");
  }
  if (!n.IsMap() || !n["kind"] || n["kind"].as<std::string>("") != "skin_gaussian" || !n["mean"] || !n["cov"] ||
      n["mean"].size() != 2 || n["cov"].size() != 4)
    throw std::runtime_error(path + ": not a skin model file (kind: skin_gaussian with mean[2] and cov[4])");
  SkinGaussian g;
  for (int i = 0; i < 2; ++i) g.mean[i] = n["mean"][i].as<double>();
  for (int i = 0; i < 4; ++i) g.cov[i] = n["cov"][i].as<double>();
  return g;
}

namespace {

// The trainer: fits (Cb, Cr) mean and covariance from a UCI-style labeled pixel table (what fit-skin did).
Status fit_skin(TrainContext& c, TrainReport& r) {
  if (c.data->files.size() != 1) return Status::error("give exactly one pixel table with --data");
  const std::string& path = c.data->files[0];
  SkinFit fit;
  try {
    fit = fit_skin_table(path);
  } catch (const std::exception& e) {
    return Status::error(e.what());
  }
  const auto& m = fit.model;
  char b[256];
  std::snprintf(b, sizeof b, "# fitted by gestureflow fit-skin from %s: %zu skin and %zu non-skin pixels", path.c_str(),
                fit.skin, fit.non_skin);
  r.line(b);
  std::snprintf(b, sizeof b, "# at similarity > 127: true positive rate %.4f, false positive rate %.4f", fit.tpr, fit.fpr);
  r.line(b);
  std::snprintf(b, sizeof b, "params:\n  mean: [%.4f, %.4f]\n  cov: [%.4f, %.4f, %.4f, %.4f]", m.mean[0], m.mean[1],
                m.cov[0], m.cov[1], m.cov[2], m.cov[3]);
  r.line(b);
  r.figures["skin"]["pixels_skin"] = fit.skin;
  r.figures["skin"]["pixels_non_skin"] = fit.non_skin;
  r.figures["skin"]["tpr"] = fit.tpr;
  r.figures["skin"]["fpr"] = fit.fpr;
  for (double v : m.mean) r.figures["skin"]["mean"].push_back(v);
  for (double v : m.cov) r.figures["skin"]["cov"].push_back(v);
  if (!c.artifact.empty()) {
    YAML::Node t = YAML::Clone(c.provenance);
    t["table"] = path;
    try {
      write_skin_model(c.artifact, m, t);
    } catch (const std::exception& e) {
      return Status::error(e.what());
    }
    r.line("model: " + c.artifact + " (skin_gaussian; set the node's model param to it)");
  }
  return Status::ok();
}

}  // namespace

NodeSpec SkinYCbCrOtsuNode::spec() {
  NodeSpec s;
  s.type = "SkinYCbCrOtsu";
  s.summary = "P1 skin: Gaussian (Cb,Cr) similarity via a 256x256 table, Otsu threshold";
  s.doc = "Pipeline P1's skin segmentation. p = exp(-1/2 (x-m)^T C^-1 (x-m)) on (Cb, Cr), scaled to 0-255 through a "
          "lookup table; Otsu's threshold on it (or a fixed one). Its trainer fits mean/cov from a labeled pixel "
          "table (`gestureflow fit-skin TABLE`).";
  s.input(kFrame).output(kMask).params_from(SkinYCbCrOtsuParams::schema());
  TrainerSpec t;
  t.input.clear();  // a file trainer: a labeled pixel table, not packets
  t.artifact_param = "model";
  t.artifact_optional = true;
  t.data_doc = "CSV with header B,G,R,S (S = 1 skin, 2 non-skin), as ../shared/data/uci-skin/Skin_NonSkin.txt";
  t.command_aliases = {"fit-skin"};
  t.doc = "Fits the (Cb, Cr) mean and covariance from labeled pixels; prints them as params to paste under the node "
          "with the fitted model's true/false positive rates at similarity > 127, and writes a model file with --out.";
  t.fit = fit_skin;
  s.trainable(std::move(t));
  s.example = "- id: skin\n  type: SkinYCbCrOtsu\n  inputs: {FRAME: frames}\n  outputs: {MASK: skin}";
  return s;
}

Status SkinYCbCrOtsuNode::open(const Params& p) {
  const SkinYCbCrOtsuParams cfg = SkinYCbCrOtsuParams::schema().read(p);
  SkinGaussian g;
  if (!cfg.model.empty()) {
    try {
      g = read_skin_model(cfg.model);
    } catch (const std::exception& e) {
      return Status::error(e.what());
    }
  } else {
    g.mean = {cfg.mean[0], cfg.mean[1]};
    g.cov = {cfg.cov[0], cfg.cov[1], cfg.cov[2], cfg.cov[3]};
  }
  if (auto why = check_model(g); !why.empty()) return Status::error(why);
  lut_ = similarity_lut(g);
  threshold_ = cfg.threshold;
  return Status::ok();
}

Status SkinYCbCrOtsuNode::process(ProcessContext& ctx) {
  const cv::Mat& bgr = ctx.in(kFrame).bgr;
  similarity_map(bgr, lut_, sim_, &ycrcb_);
  Mask m;
  m.mask = masks_.get(bgr.size(), CV_8UC1);  // every pixel written by the threshold
  if (threshold_ > 0)
    cv::threshold(sim_, m.mask, threshold_, 255, cv::THRESH_BINARY);
  else
    cv::threshold(sim_, m.mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  ctx.emit(kMask, std::move(m));
  return Status::ok();
}

}  // namespace gf
