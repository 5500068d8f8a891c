#include "skin_adaptive_node.hpp"

#include <cstdio>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "binary_ops.hpp"
#include "gf/log.hpp"
#include "gf/trainer.hpp"
#include "hand_select.hpp"
#include "skin_model.hpp"

namespace gf::robust {

const ParamSchema<SkinAdaptiveParams>& SkinAdaptiveParams::schema() {
  static const auto s = ParamSchema<SkinAdaptiveParams>::build([](auto& d) {
    using P = SkinAdaptiveParams;
    d.field(&P::model, "model", "skin histogram model written by its trainer (empty: the classic YCbCr Gaussian as the prior)");
    d.field(&P::fit_from, "fit_from", "a labeled pixel table (B,G,R,S) to fit `model` from when that file does not exist yet");
    d.choice(&P::adapt, "adapt", {"off", "face", "hand", "skin", "face_or_hand"},
             "where the person's skin is sampled: detected faces, the colour group that makes the best hand, the core of "
             "the confident skin, faces first then the hand, or not at all");
    d.choice(&P::cast, "cast", {"off", "grey_world"},
             "the bound of max_shift also around the prior's skin as the frame's colour cast would move it (grey_world: "
             "the cast from the mean colour of the pixels the prior takes for not skin)");
    d.field(&P::max_contact, "max_contact",
            "judging the colour groups: a region meeting the image border over more than this many palm radii before "
            "the wrist cut scores 1 / (1 + excess / max_contact) as much (a hand run into a desk or a wall; 0 = off)")
        .range(0, 100);
    d.field(&P::cast_hypothesis, "cast_hypothesis",
            "with cast: grey_world, the prior moved by the frame's cast is one more hypothesis of the person's skin; it is "
            "taken when its hand scores this many times the unmoved prior's and best of all (0 = off)")
        .range(0, 100);
    d.field(&P::clusters, "clusters", "colour groups tried as the person's skin (adapt: hand)").range(1, 8);
    d.field(&P::work_width, "work_width", "compute at this width (px; the mask is scaled back up; 0 = full size)").range(0, 8192);
    d.field(&P::luma_band, "luma_band", "with a person model: luma beyond its mean +- (luma_band sd + 20) is not skin (0 = off)").range(0, 20);
    d.field(&P::lambda, "lambda", "weight of the person's Gaussian against the prior").range(0, 1);
    d.field(&P::person_radius, "person_radius", "Mahalanobis distance at which the person term is even").range(0.5, 10);
    d.field(&P::rate, "rate", "update rate per frame (1: this frame only; < 1: a running mean over the recording)").range(0.001, 1);
    d.field(&P::max_shift, "max_shift", "refuse samples whose mean is farther than this from the prior's skin (Mahalanobis)").range(0, 10);
    d.field(&P::min_var, "min_var", "smallest variance of the person's Gaussian").range(0.25, 1000);
    d.field(&P::min_samples, "min_samples", "fewest sample pixels for an update").range(10, 1000000);
    d.field(&P::low, "low", "weak skin: log-likelihood ratio at least this, when joined to strong skin").range(-8, 8);
    d.field(&P::high, "high", "strong skin: log-likelihood ratio at least this").range(-8, 8);
    d.field(&P::min_luma, "min_luma", "darker pixels (luma) are never skin: their colour cannot be told").range(0, 255);
    d.field(&P::mask_faces, "mask_faces", "blank detected faces and the neck below them");
  });
  return s;
}

namespace {

Status fit_hist(TrainContext& c, TrainReport& r) {
  if (c.data->files.size() != 1) return Status::error("give exactly one pixel table with --data");
  const std::string& path = c.data->files[0];
  std::vector<cv::Vec3b> skin, other;
  SkinHistogram h;
  try {
    read_skin_table(path, skin, other);
    h = fit_histogram(skin, other);
  } catch (const std::exception& e) {
    return Status::error(e.what());
  }
  const SkinPrior prior = SkinPrior::from_histogram(h);
  const SkinAdaptiveParams d;
  auto rate = [&](const std::vector<cv::Vec3b>& px, double at) {
    if (px.empty()) return 0.0;
    cv::Mat m(static_cast<int>(px.size()), 1, CV_8UC3, const_cast<cv::Vec3b*>(px.data())), y;
    cv::cvtColor(m, y, cv::COLOR_BGR2YCrCb);
    std::size_t on = 0;
    for (int i = 0; i < y.rows; ++i) on += prior.llr.at<float>(y.at<cv::Vec3b>(i, 0)[2], y.at<cv::Vec3b>(i, 0)[1]) >= at;
    return static_cast<double>(on) / static_cast<double>(px.size());
  };
  char b[256];
  std::snprintf(b, sizeof b, "# fitted from %s: %zu skin and %zu non-skin pixels, %d x %d (Cb, Cr) bins", path.c_str(),
                h.n_skin, h.n_other, kBins, kBins);
  r.line(b);
  r.figures["skin"]["pixels_skin"] = h.n_skin;
  r.figures["skin"]["pixels_non_skin"] = h.n_other;
  for (auto [at, name] : {std::pair<double, const char*>{d.low, "low"}, {0.0, nullptr}, {d.high, "high"}}) {
    const double tpr = rate(skin, at), fpr = rate(other, at);
    std::snprintf(b, sizeof b, "# on the same table at log-likelihood ratio >= %.1f: true positive rate %.4f, false positive rate %.4f",
                  at, tpr, fpr);
    r.line(b);
    if (name) {
      r.figures["skin"][std::string("tpr_at_") + name] = tpr;
      r.figures["skin"][std::string("fpr_at_") + name] = fpr;
    }
  }
  if (c.artifact.empty()) return Status::error("give --out FILE: the histogram model to write");
  YAML::Node t = YAML::Clone(c.provenance);
  t["table"] = path;
  try {
    write_histogram(c.artifact, h, t);
  } catch (const std::exception& e) {
    return Status::error(e.what());
  }
  r.line("model: " + c.artifact + " (skin_histogram; set SkinAdaptive's model param to it)");
  return Status::ok();
}

}  // namespace

NodeSpec SkinAdaptiveNode::spec() {
  NodeSpec s;
  s.type = "SkinAdaptive";
  s.summary = "robust skin: a learned (Cb,Cr) Bayes ratio adapted to the person in view, hysteresis mask";
  s.doc = "A per-pixel log-likelihood ratio of skin over non-skin from two (Cb, Cr) histograms fitted on labeled pixels "
          "(its trainer, or fit_from), mixed with a Gaussian of the person's skin sampled from detected faces, from the "
          "colour group whose mask holds the best hand (adapt: hand), or from the core of the frame's confident skin; "
          "the update is refused when the samples' mean leaves the prior's skin by more than max_shift (and, with "
          "cast: grey_world, the prior's skin as the frame's colour cast moves it), and rate < 1 keeps a running model "
          "over a recording (reset when the frame source changes). Mask = "
          "weak skin joined to strong skin, opened and closed; faces and necks blanked. See docs/robust.md.";
  s.input(kFrame).input(kFaces).output(kMask).output(kScore).params_from(SkinAdaptiveParams::schema());
  TrainerSpec t;
  t.input.clear();  // a file trainer: a labeled pixel table
  t.artifact_param = "model";
  t.data_doc = "CSV with header B,G,R,S (S = 1 skin, 2 non-skin), as ../shared/data/uci-skin/Skin_NonSkin.txt";
  t.command_aliases = {"fit-skin-hist"};
  t.doc = "Counts (Cb, Cr) histograms of skin and non-skin pixels from a labeled table and writes them as a skin_histogram "
          "model; prints the true/false positive rates at the node's thresholds on the same table.";
  t.fit = fit_hist;
  s.trainable(std::move(t));
  s.example =
      "- id: skin\n  type: SkinAdaptive\n  params: {model: out/models/skin_hist.model}\n"
      "  inputs: {FRAME: frames, FACES: faces}\n  outputs: {MASK: skin}";
  return s;
}

Status SkinAdaptiveNode::open(const Params& params) {
  p_ = SkinAdaptiveParams::schema().read(params);
  if (p_.low > p_.high) return Status::error("param 'low' (" + std::to_string(p_.low) + ") must not exceed 'high' (" + std::to_string(p_.high) + ")");
  if (!p_.fit_from.empty() && p_.model.empty()) return Status::error("param 'fit_from' needs 'model': the file to write the fitted histogram to");
  if (!p_.fit_from.empty() && !std::filesystem::exists(p_.model)) {
    // Fit once from the table and keep the model (what fit-skin-hist writes), so later runs just load it.
    try {
      std::vector<cv::Vec3b> skin, other;
      read_skin_table(p_.fit_from, skin, other);
      YAML::Node t;
      t["table"] = p_.fit_from;
      t["by"] = "SkinAdaptive fit_from";
      write_histogram(p_.model, fit_histogram(skin, other), t);
      log().info("SkinAdaptive: fitted {} from {}", p_.model, p_.fit_from);
    } catch (const std::exception& e) {
      return Status::error(std::string("param 'fit_from': ") + e.what());
    }
  }
  try {
    prior_ = p_.model.empty() ? SkinPrior::classic() : SkinPrior::from_histogram(read_histogram(p_.model));
  } catch (const std::exception& e) {
    std::string m = e.what();
    return Status::error("param 'model': " + m + "; fit one with: gestureflow fit-skin-hist TABLE --out " + p_.model);
  }
  ap_.lambda = p_.lambda;
  ap_.person_radius = p_.person_radius;
  ap_.rate = p_.rate;
  ap_.max_shift = p_.max_shift;
  ap_.min_var = p_.min_var;
  ap_.min_samples = p_.min_samples;
  ap_.luma_band = p_.luma_band;
  return Status::ok();
}

namespace {
// The best hand score a mask holds (0: none).
double hand_score(const cv::Mat& mask, const std::vector<cv::Rect>& faces, double max_contact, SelectScratch& scratch) {
  HandSelectParams hp;
  hp.track = false;
  hp.work_width = 160;  // a hypothesis is judged on a coarse mask
  hp.max_contact = max_contact;
  std::string why;
  const auto c = select_hands(mask, faces, hp, nullptr, why, &scratch);
  return c.empty() ? 0.0 : c.front().pose.score;
}
}  // namespace

Status SkinAdaptiveNode::process(ProcessContext& ctx) {
  const Frame& f = ctx.in(kFrame);
  if (f.source != last_source_) {
    person_.reset();
    last_source_ = f.source;
  }
  if (ap_.rate >= 1) person_.reset();
  // Work at work_width: faces scaled to it.
  const double k = p_.work_width > 0 && f.bgr.cols > p_.work_width ? static_cast<double>(p_.work_width) / f.bgr.cols : 1.0;
  // The work-size images are members, kept between frames (every pixel of each is written before it is read);
  // the two outputs come from pools.
  if (k < 1) cv::resize(f.bgr, small_, cv::Size(), k, k, cv::INTER_AREA);
  const cv::Mat& small = k < 1 ? small_ : f.bgr;
  std::vector<cv::Rect> faces, faces_full;
  if (ctx.has(kFaces))
    for (auto& b : ctx.in(kFaces).boxes) {
      faces_full.push_back(b & cv::Rect(0, 0, f.bgr.cols, f.bgr.rows));
      faces.push_back(cv::Rect(static_cast<int>(b.x * k), static_cast<int>(b.y * k), static_cast<int>(b.width * k),
                               static_cast<int>(b.height * k)) & cv::Rect(0, 0, small.cols, small.rows));
    }
  cv::Mat &ycrcb = ycrcb_, &score = score_, &mask = mask_;
  cv::cvtColor(small, ycrcb, cv::COLOR_BGR2YCrCb);
  table_cells(ycrcb, cells_);  // every score_map of this frame computes only the table entries its pixels read
  // The score and mask chosen so far: the first hypothesis's, or a colour group's (hand adaptation).
  cv::Mat* score_at = &score;
  cv::Mat* mask_at = &mask;
  const int lo = score_byte(p_.low), hi = score_byte(p_.high);
  auto blank_faces = [&](cv::Mat& m) {
    if (p_.mask_faces)
      for (auto& b : faces) m(face_and_neck(b, m.size())).setTo(0);
  };
  score_map(ycrcb, prior_, &person_, ap_, p_.min_luma, score, &scratch_, &cells_);
  ap_.cast = {0, 0};  // read only by the person model's updates: none with adapt: off
  if (p_.cast == "grey_world" && p_.adapt != "off") ap_.cast = cast_offset(small, score, lo, prior_.skin.mean);
  const bool use_face = (p_.adapt == "face" || p_.adapt == "face_or_hand") && !faces.empty();
  if (use_face) {
    cv::Mat& where = where_;
    where.create(score.size(), CV_8UC1);
    where.setTo(0);
    for (auto& b : faces)
      cv::ellipse(where, cv::Point(b.x + b.width / 2, b.y + b.height / 2 + b.height / 10),
                  cv::Size(std::max(1, b.width * 3 / 10), std::max(1, b.height * 4 / 10)), 0, 0, 360, cv::Scalar(255), cv::FILLED);
    cv::compare(score, lo, at_least_, cv::CMP_GE);  // where &= score >= lo, in a kept buffer
    cv::bitwise_and(where, at_least_, where);
    if (person_.update(sample_chroma(ycrcb, where), prior_, ap_, nullptr)) score_map(ycrcb, prior_, &person_, ap_, p_.min_luma, score, &scratch_, &cells_);
    hysteresis_mask(score, lo, hi, mask, &scratch_);
  } else if (p_.adapt == "hand" || p_.adapt == "face_or_hand") {
    // Colour hypotheses of the person's skin, each judged by the hand its mask holds.
    hysteresis_mask(score, lo, hi, mask, &scratch_);
    blank_faces(mask);
    const double prior_score = hand_score(mask, faces, p_.max_contact, select_);
    double best = prior_score;
    bool chosen = false;
    const std::vector<cv::Vec3d> px = sample_chroma(ycrcb, mask, 3000);
    if (static_cast<int>(px.size()) >= ap_.min_samples && p_.clusters > 0) {
      // (the samples in a kept buffer: up to 3000 rows, a frame's worth of bytes at 320 x 240)
      cv::Mat data = scratch_image(samples_, cv::Size(3, static_cast<int>(px.size())), CV_32F), labels, centres;
      for (int i = 0; i < data.rows; ++i) {
        data.at<float>(i, 0) = static_cast<float>(px[static_cast<std::size_t>(i)][0]);
        data.at<float>(i, 1) = static_cast<float>(px[static_cast<std::size_t>(i)][1]);
        data.at<float>(i, 2) = static_cast<float>(0.5 * px[static_cast<std::size_t>(i)][2]);
      }
      const int K = std::min(p_.clusters, data.rows);
      // Deterministic k-means++ seeding, without changing the thread's RNG for anyone else.
      const cv::RNG saved = cv::theRNG();
      cv::theRNG() = cv::RNG(12345);
      cv::kmeans(data, K, labels, cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 10, 0.5), 1,
                 cv::KMEANS_PP_CENTERS, centres);
      cv::theRNG() = saved;
      if (hyp_score_.size() < static_cast<std::size_t>(K)) hyp_score_.resize(static_cast<std::size_t>(K));
      if (hyp_mask_.size() < static_cast<std::size_t>(K)) hyp_mask_.resize(static_cast<std::size_t>(K));
      for (int c = 0; c < K; ++c) {
        std::vector<cv::Vec3d> group;
        for (int i = 0; i < data.rows; ++i)
          if (labels.at<int>(i) == c) group.push_back(px[static_cast<std::size_t>(i)]);
        if (group.size() < px.size() / 12) continue;
        PersonModel h;
        AdaptParams once = ap_;
        once.rate = 1;
        if (!h.update(group, prior_, once, nullptr)) continue;
        cv::Mat& s = hyp_score_[static_cast<std::size_t>(c)];
        cv::Mat& m = hyp_mask_[static_cast<std::size_t>(c)];
        score_map(ycrcb, prior_, &h, ap_, p_.min_luma, s, &scratch_, &cells_);
        hysteresis_mask(s, lo, hi, m, &scratch_);
        blank_faces(m);
        const double sc = hand_score(m, faces, p_.max_contact, select_);
        if (sc > best) {
          best = sc;
          chosen = true;
          score_at = &s;
          mask_at = &m;
        }
      }
    }
    // The cast hypothesis: the prior itself moved by the frame's colour cast (a hand the cast took out of the prior's
    // skin, where no colour group can start from). It must beat the unmoved prior's hand by cast_hypothesis times,
    // since the cast is estimated from the background, and then every other hypothesis.
    if (p_.cast_hypothesis > 0 && (std::abs(ap_.cast[0]) >= 2 || std::abs(ap_.cast[1]) >= 2)) {
      AdaptParams moved = ap_;
      moved.shift = ap_.cast;
      score_map(ycrcb, prior_, nullptr, moved, p_.min_luma, cast_score_, &scratch_, &cells_);
      hysteresis_mask(cast_score_, lo, hi, cast_mask_, &scratch_);
      blank_faces(cast_mask_);
      const double sc = hand_score(cast_mask_, faces, p_.max_contact, select_);
      if (sc > p_.cast_hypothesis * prior_score && sc > best) {
        best = sc;
        chosen = true;
        score_at = &cast_score_;
        mask_at = &cast_mask_;
      }
    }
    if (chosen) {
      // The running model (rate < 1) moves towards the chosen hypothesis.
      std::vector<cv::Vec3d> again = sample_chroma(ycrcb, *mask_at, 3000);
      person_.update(again, prior_, ap_, nullptr);
    }
  } else if (p_.adapt == "skin") {
    hysteresis_mask(score, lo, hi, mask, &scratch_);
    static const cv::Mat ke = cv::getStructuringElement(cv::MORPH_ELLIPSE, {9, 9});
    cv::Mat& where = where_;
    cv::erode(mask, where, ke);
    cv::compare(score, hi, at_least_, cv::CMP_GE);  // where &= score >= hi, in a kept buffer
    cv::bitwise_and(where, at_least_, where);
    if (person_.update(sample_chroma(ycrcb, where), prior_, ap_, nullptr)) score_map(ycrcb, prior_, &person_, ap_, p_.min_luma, score, &scratch_, &cells_);
    hysteresis_mask(score, lo, hi, mask, &scratch_);
  } else {
    hysteresis_mask(score, lo, hi, mask, &scratch_);
  }
  blank_faces(*mask_at);
  Mask m, sc;
  m.mask = masks_.get(f.bgr.size(), CV_8UC1);
  sc.mask = scores_.get(f.bgr.size(), CV_8UC1);
  if (k < 1) {  // every output pixel written by the threshold and the resize
    cv::resize(*mask_at, up_, f.bgr.size(), 0, 0, cv::INTER_LINEAR);
    cv::threshold(up_, m.mask, 127, 255, cv::THRESH_BINARY);
    cv::resize(*score_at, sc.mask, f.bgr.size(), 0, 0, cv::INTER_LINEAR);
  } else {
    mask_at->copyTo(m.mask);
    score_at->copyTo(sc.mask);
  }
  if (p_.mask_faces)
    for (auto& b : faces_full) m.mask(face_and_neck(b, m.mask.size())).setTo(0);
  ctx.emit(kMask, std::move(m));
  ctx.emit(kScore, std::move(sc));
  return Status::ok();
}

}  // namespace gf::robust
