#include "skin_bayes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "gf/files.hpp"

namespace gf::robust {

namespace {

cv::Mat chroma(const std::vector<cv::Vec3b>& px) {
  cv::Mat m(static_cast<int>(px.size()), 1, CV_8UC3, const_cast<cv::Vec3b*>(px.data())), out;
  if (!px.empty()) cv::cvtColor(m, out, cv::COLOR_BGR2YCrCb);
  return out;
}

void count(const std::vector<cv::Vec3b>& px, cv::Mat& h) {
  h = cv::Mat::zeros(kBins, kBins, CV_64FC1);
  const cv::Mat c = chroma(px);
  for (int i = 0; i < c.rows; ++i) {
    const cv::Vec3b v = c.at<cv::Vec3b>(i, 0);  // Y, Cr, Cb
    h.at<double>(v[2] / kBinWidth, v[1] / kBinWidth) += 1;
  }
}

// A log-density per bin: `pseudo` added to every bin, a Gaussian of one bin, normalised.
cv::Mat log_density(const cv::Mat& counts, double pseudo) {
  cv::Mat d = counts + pseudo;
  cv::GaussianBlur(d, d, cv::Size(5, 5), 1.0, 1.0, cv::BORDER_REPLICATE);
  d /= cv::sum(d)[0];
  cv::log(d, d);
  return d;
}

}  // namespace

SkinHistogram fit_histogram(const std::vector<cv::Vec3b>& skin, const std::vector<cv::Vec3b>& other) {
  if (skin.size() < 100 || other.size() < 100)
    throw std::runtime_error("need at least 100 skin and 100 non-skin pixels (got " + std::to_string(skin.size()) + " and " +
                             std::to_string(other.size()) + ")");
  SkinHistogram h;
  count(skin, h.skin);
  count(other, h.other);
  h.n_skin = skin.size();
  h.n_other = other.size();
  return h;
}

void write_histogram(const std::string& path, const SkinHistogram& h, const YAML::Node& training) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "gestureflow_model" << YAML::Value << 1 << YAML::Key << "kind" << YAML::Value
    << "skin_histogram" << YAML::Key << "space" << YAML::Value << "cb_cr" << YAML::Key << "bins" << YAML::Value << kBins;
  for (auto [name, m] : {std::pair<const char*, const cv::Mat*>{"skin", &h.skin}, {"other", &h.other}}) {
    e << YAML::Key << name << YAML::Value << YAML::BeginSeq;
    for (int r = 0; r < kBins; ++r) {
      e << YAML::Flow << YAML::BeginSeq;
      for (int c = 0; c < kBins; ++c) e << static_cast<long long>(m->at<double>(r, c));
      e << YAML::EndSeq;
    }
    e << YAML::EndSeq;
  }
  e << YAML::Key << "training" << YAML::Value << training << YAML::EndMap;
  write_file_atomic(path, std::string(e.c_str()) + "\n");
}

SkinHistogram read_histogram(const std::string& path) {
  YAML::Node n;
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not a skin histogram model (" + e.msg + ")");
  }
  const std::string want = "kind: skin_histogram, bins: " + std::to_string(kBins) + ", skin and other as " +
                           std::to_string(kBins) + " rows of " + std::to_string(kBins) + " counts";
  if (!n.IsMap() || n["kind"].as<std::string>("") != "skin_histogram")
    throw std::runtime_error(path + ": not a skin histogram model (expected " + want + ")");
  if (n["bins"].as<int>(0) != kBins) throw std::runtime_error(path + ": field 'bins': expected " + std::to_string(kBins));
  SkinHistogram h;
  for (auto [name, m, total] : {std::tuple<const char*, cv::Mat*, std::size_t*>{"skin", &h.skin, &h.n_skin},
                                {"other", &h.other, &h.n_other}}) {
    const YAML::Node rows = n[name];
    if (!rows.IsSequence() || rows.size() != kBins)
      throw std::runtime_error(path + ": field '" + name + "': expected " + std::to_string(kBins) + " rows");
    *m = cv::Mat::zeros(kBins, kBins, CV_64FC1);
    double sum = 0;
    for (int r = 0; r < kBins; ++r) {
      if (!rows[r].IsSequence() || rows[r].size() != kBins)
        throw std::runtime_error(path + ": field '" + name + "' row " + std::to_string(r + 1) + ": expected " +
                                 std::to_string(kBins) + " counts");
      for (int c = 0; c < kBins; ++c) {
        double v = -1;
        try {
          v = rows[r][c].as<double>();
        } catch (const YAML::Exception&) {
        }
        if (!(v >= 0 && v < 1e12))
          throw std::runtime_error(path + ": field '" + name + "' row " + std::to_string(r + 1) + ": counts must be >= 0");
        m->at<double>(r, c) = v;
        sum += v;
      }
    }
    if (sum < 100) throw std::runtime_error(path + ": field '" + name + "': fewer than 100 pixels counted");
    *total = static_cast<std::size_t>(sum);
  }
  return h;
}

SkinPrior SkinPrior::from_histogram(const SkinHistogram& h) {
  SkinPrior p;
  // Skin's chrominance fills a few dozen of the 4,096 bins and the non-skin pixels of a table like UCI's leave most
  // of the rest empty too. With the same add-one count on both sides an empty bin's ratio is the classes' sizes,
  // log((n_other + B) / (n_skin + B)): +1.28 on UCI's table, so every colour nobody sampled (magenta, violet, pure
  // blue: 72% of the bins) scored as likelier skin than not. A skin pseudo-count of 1/100 makes "never seen as skin"
  // mean "not skin" (-3.2 on UCI's table) and leaves the bins with skin counts as they were.
  const cv::Mat ls = log_density(h.skin, kSkinPseudoCount), lo = log_density(h.other, 1.0);
  p.llr.create(256, 256, CV_32FC1);
  // Bilinear between bin centres, so the table has no steps of a bin's width.
  for (int cb = 0; cb < 256; ++cb) {
    const double fb = std::clamp((cb + 0.5) / kBinWidth - 0.5, 0.0, kBins - 1.0);
    const int b0 = std::min(kBins - 2, static_cast<int>(fb));
    const double tb = fb - b0;
    for (int cr = 0; cr < 256; ++cr) {
      const double fr = std::clamp((cr + 0.5) / kBinWidth - 0.5, 0.0, kBins - 1.0);
      const int r0 = std::min(kBins - 2, static_cast<int>(fr));
      const double tr = fr - r0;
      auto at = [&](int b, int r) { return ls.at<double>(b, r) - lo.at<double>(b, r); };
      const double v = (1 - tb) * ((1 - tr) * at(b0, r0) + tr * at(b0, r0 + 1)) + tb * ((1 - tr) * at(b0 + 1, r0) + tr * at(b0 + 1, r0 + 1));
      p.llr.at<float>(cb, cr) = static_cast<float>(v);
    }
  }
  // The skin distribution's moments, from its counts (bin centres).
  double n = 0, mb = 0, mr = 0;
  for (int b = 0; b < kBins; ++b)
    for (int r = 0; r < kBins; ++r) {
      const double w = h.skin.at<double>(b, r);
      n += w;
      mb += w * ((b + 0.5) * kBinWidth);
      mr += w * ((r + 0.5) * kBinWidth);
    }
  mb /= n;
  mr /= n;
  double sbb = 0, sbr = 0, srr = 0;
  for (int b = 0; b < kBins; ++b)
    for (int r = 0; r < kBins; ++r) {
      const double w = h.skin.at<double>(b, r), x = (b + 0.5) * kBinWidth - mb, y = (r + 0.5) * kBinWidth - mr;
      sbb += w * x * x;
      sbr += w * x * y;
      srr += w * y * y;
    }
  const double bin_var = kBinWidth * kBinWidth / 12.0;  // the spread inside a bin
  p.skin.mean = {mb, mr};
  p.skin.cov = cv::Matx22d(sbb / n + bin_var, sbr / n, sbr / n, srr / n + bin_var);
  return p;
}

SkinPrior SkinPrior::classic() {
  SkinPrior p;
  p.llr.create(256, 256, CV_32FC1);
  for (int cb = 0; cb < 256; ++cb)
    for (int cr = 0; cr < 256; ++cr) p.llr.at<float>(cb, cr) = static_cast<float>(2.0 - 0.5 * p.skin.mahal2(cb, cr));
  return p;
}

cv::Vec2d cast_offset(const cv::Mat& bgr, const cv::Mat& score, int low, const cv::Vec2d& skin) {
  CV_Assert(bgr.type() == CV_8UC3 && score.type() == CV_8UC1 && bgr.size() == score.size());
  // One pass over the pixels, sums per row in 32 bits (16 million pixels of 255 fit), then in 64.
  std::uint64_t sb = 0, sg = 0, sr = 0, n = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* s = score.ptr<uchar>(y);
    const uchar* p = bgr.ptr<uchar>(y);
    std::uint32_t b = 0, g = 0, r = 0, c = 0;
    for (int x = 0; x < bgr.cols; ++x) {
      const std::uint32_t k = s[x] < low;
      b += k * p[3 * x];
      g += k * p[3 * x + 1];
      r += k * p[3 * x + 2];
      c += k;
    }
    sb += b, sg += g, sr += r, n += c;
  }
  if (n == 0 || n < bgr.total() / 20) return {0, 0};
  const cv::Vec3d m(static_cast<double>(sb) / static_cast<double>(n), static_cast<double>(sg) / static_cast<double>(n),
                    static_cast<double>(sr) / static_cast<double>(n));
  if (m[1] < 8) return {0, 0};
  const double gb = std::clamp(m[0] / m[1], 0.6, 1.6), gr = std::clamp(m[2] / m[1], 0.6, 1.6);
  // The skin mean at luma 128 in RGB (OpenCV's YCrCb coefficients), given the gains, and back.
  const double y = 128, cb = skin[0] - 128, cr = skin[1] - 128;
  const double r = (y + 1.403 * cr) * gr, g = y - 0.714 * cr - 0.344 * cb, b = (y + 1.773 * cb) * gb;
  const double y2 = 0.299 * r + 0.587 * g + 0.114 * b;
  return {(b - y2) * 0.564 + 128 - skin[0], (r - y2) * 0.713 + 128 - skin[1]};
}

bool PersonModel::update(const std::vector<cv::Vec3d>& samples, const SkinPrior& prior, const AdaptParams& p, std::string* why) {
  auto refuse = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (static_cast<int>(samples.size()) < p.min_samples)
    return refuse(std::to_string(samples.size()) + " samples, fewer than min_samples");
  cv::Vec2d m(0, 0);
  double ym = 0, yy = 0;
  for (auto& s : samples) m += cv::Vec2d(s[0], s[1]), ym += s[2];
  m /= static_cast<double>(samples.size());
  ym /= static_cast<double>(samples.size());
  for (auto& s : samples) yy += (s[2] - ym) * (s[2] - ym);
  const double ysd = std::sqrt(yy / static_cast<double>(samples.size() - 1));
  const double shift = std::min(std::sqrt(prior.skin.mahal2(m[0], m[1])),
                                std::sqrt(prior.skin.mahal2(m[0] - p.cast[0], m[1] - p.cast[1])));
  if (shift > p.max_shift) return refuse("sample mean " + std::to_string(shift) + " from the prior's skin, over max_shift");
  cv::Matx22d c(0, 0, 0, 0);
  for (auto& s : samples) {
    const cv::Vec2d d = cv::Vec2d(s[0], s[1]) - m;
    c += cv::Matx22d(d[0] * d[0], d[0] * d[1], d[0] * d[1], d[1] * d[1]);
  }
  c *= 1.0 / static_cast<double>(samples.size() - 1);
  // Clamp the eigenvalues to [min_var, the prior's largest].
  cv::Mat ev, evec;
  cv::eigen(cv::Mat(c), ev, evec);
  cv::Mat pev;
  cv::eigen(cv::Mat(prior.skin.cov), pev);
  const double hi = std::max(p.min_var, pev.at<double>(0));
  cv::Matx22d cc(0, 0, 0, 0);
  for (int i = 0; i < 2; ++i) {
    const double l = std::clamp(ev.at<double>(i), p.min_var, hi);
    const cv::Vec2d v(evec.at<double>(i, 0), evec.at<double>(i, 1));
    cc += l * cv::Matx22d(v[0] * v[0], v[0] * v[1], v[0] * v[1], v[1] * v[1]);
  }
  if (!held_ || p.rate >= 1) {
    g_.mean = m;
    g_.cov = cc;
    y_mean_ = ym;
    y_sd_ = ysd;
  } else {
    g_.mean = (1 - p.rate) * g_.mean + p.rate * m;
    g_.cov = (1 - p.rate) * g_.cov + p.rate * cc;
    y_mean_ = (1 - p.rate) * y_mean_ + p.rate * ym;
    y_sd_ = (1 - p.rate) * y_sd_ + p.rate * ysd;
  }
  held_ = true;
  return true;
}

void table_cells(const cv::Mat& ycrcb, std::vector<std::uint16_t>& cells) {
  CV_Assert(ycrcb.type() == CV_8UC3);
  std::array<uchar, 128 * 128> used{};
  for (int y = 0; y < ycrcb.rows; ++y) {
    const uchar* q = ycrcb.ptr<uchar>(y);
    for (int x = 0; x < ycrcb.cols; ++x, q += 3) used[static_cast<std::size_t>((q[2] >> 1) * 128 + (q[1] >> 1))] = 1;
  }
  cells.clear();
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i]) cells.push_back(static_cast<std::uint16_t>(i));
}

void score_map(const cv::Mat& ycrcb, const SkinPrior& prior, const PersonModel* person, const AdaptParams& p, int min_luma,
               cv::Mat& out, SkinScratch* scratch, const std::vector<std::uint16_t>* cells) {
  // One byte table per (cb, cr) pair for this model state, at 2 units a step (128 x 128: cheap to rebuild for every
  // colour hypothesis); the per-pixel work is a lookup. With `cells`, only the entries the frame's pixels read.
  cv::Mat local;
  cv::Mat& lut = scratch ? scratch->lut : local;
  lut.create(128, 128, CV_8UC1);  // every entry the pixels read is written below
  const bool adapt = person && person->held();
  const double k2 = p.person_radius * p.person_radius;
  const int sb = static_cast<int>(std::lround(p.shift[0])), sr = static_cast<int>(std::lround(p.shift[1]));
  const auto entry = [&](int b, int r) {
    const int cb = 2 * b, cr = 2 * r;
    // The prior's 2 x 2 cell at (cb, cr) - shift, inside the table (the plain cell when there is no shift).
    const int pb = std::clamp(cb - sb, 0, 254), pr = std::clamp(cr - sr, 0, 254);
    const float* l0 = prior.llr.ptr<float>(pb);
    const float* l1 = prior.llr.ptr<float>(pb + 1);
    double s = 0.25 * (l0[pr] + l0[pr + 1] + l1[pr] + l1[pr + 1]);
    if (adapt) s = (1 - p.lambda) * s + p.lambda * 0.5 * (k2 - std::min(person->gauss().mahal2(cb + 0.5, cr + 0.5), 64.0));
    return static_cast<uchar>(score_byte(s));
  };
  // The table through a local pointer: read through the Mat, its data and step were loaded again for every pixel
  // below (a byte store may alias them).
  uchar* table = lut.ptr<uchar>(0);  // 128 x 128, continuous
  if (cells) {
    for (const std::uint16_t c : *cells) table[c] = entry(c >> 7, c & 127);
  } else {
    for (int b = 0; b < 128; ++b)
      for (int r = 0; r < 128; ++r) table[b * 128 + r] = entry(b, r);
  }
  // Luma gate: too dark to tell, or (with a person model) outside the person's band.
  uchar ok[256];
  double lo = min_luma, hi = 255;
  if (adapt && p.luma_band > 0) {
    lo = std::max(lo, person->luma_mean() - p.luma_band * person->luma_sd() - 20);
    hi = person->luma_mean() + p.luma_band * person->luma_sd() + 20;
  }
  for (int v = 0; v < 256; ++v) ok[v] = v >= lo && v <= hi;
  out.create(ycrcb.size(), CV_8UC1);
  const int w = ycrcb.cols;
  for (int y = 0; y < ycrcb.rows; ++y) {
    const uchar* q = ycrcb.ptr<uchar>(y);
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < w; ++x, q += 3) o[x] = ok[q[0]] ? table[(q[2] >> 1) * 128 + (q[1] >> 1)] : 0;
  }
}

void hysteresis_mask(const cv::Mat& score, int low, int high, cv::Mat& mask, SkinScratch* scratch) {
  SkinScratch local;
  SkinScratch& b = scratch ? *scratch : local;
  cv::compare(score, cv::Scalar(low), b.weak, cv::CMP_GE);
  RunComponents& rc = b.runs;
  rc.build(b.weak);
  // A component is kept when one of its runs holds a strong pixel (the strong pixels are weak ones too).
  b.keep.assign(rc.comps.size(), 0);
  for (const RunComponents::Run& r : rc.runs) {
    uchar& k = b.keep[static_cast<std::size_t>(r.comp)];
    if (k) continue;
    const uchar* s = score.ptr<uchar>(r.y);
    for (int x = r.x0; x < r.x1; ++x)
      if (s[x] >= high) {
        k = 1;
        break;
      }
  }
  zero_mask(mask, score.size());
  for (const RunComponents::Run& r : rc.runs)
    if (b.keep[static_cast<std::size_t>(r.comp)])
      std::memset(mask.ptr<uchar>(r.y) + r.x0, 255, static_cast<std::size_t>(r.x1 - r.x0));
  static const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  static const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
  cv::morphologyEx(mask, b.opened, cv::MORPH_OPEN, k3);
  cv::morphologyEx(b.opened, mask, cv::MORPH_CLOSE, k5);
}

std::vector<cv::Vec3d> sample_chroma(const cv::Mat& ycrcb, const cv::Mat& where, std::size_t max_n) {
  const int total = cv::countNonZero(where);
  std::vector<cv::Vec3d> out;
  if (total == 0) return out;
  const int step = std::max(1, static_cast<int>(total / static_cast<int>(max_n)));
  int k = 0;
  out.reserve(std::min<std::size_t>(max_n + 1, static_cast<std::size_t>(total)));
  for (int y = 0; y < where.rows; ++y) {
    const uchar* w = where.ptr<uchar>(y);
    const uchar* q = ycrcb.ptr<uchar>(y);
    for (int x = 0; x < where.cols; ++x)
      if (w[x] && k++ % step == 0) out.emplace_back(q[3 * x + 2], q[3 * x + 1], q[3 * x]);
  }
  return out;
}

}  // namespace gf::robust
