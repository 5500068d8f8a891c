#include "image_folder_source_node.hpp"

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <optional>
#include <vector>

#include "gf/param_schema.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gf/log.hpp"

namespace gf {

namespace {
// Its params: the dataset options core's dataset_options() reads (classes ... group_origin), and its own.
struct ImageFolderSourceParams {
  std::string path;
  std::vector<std::string> classes, aliases;
  std::string split = "all", split_by = "seed";
  double test_fraction = 0.3;
  long long seed = 1;
  std::string group_regex;
  long long group_size = 0, group_origin = 0;
  int max_side = 0;
  long long limit = 0;
  double fps = 30;
  double max_megapixels = 100;
  static const ParamSchema<ImageFolderSourceParams>& schema() {
    static const auto s = ParamSchema<ImageFolderSourceParams>::build([](auto& d) {
      using P = ImageFolderSourceParams;
      d.field(&P::path, "path", "dataset folder, or a .csv/.yaml manifest").require();
      d.field(&P::classes, "classes", "dataset labels to keep, in this order (empty = all)");
      d.field(&P::aliases, "aliases", "label renames, each 'label=name' (e.g. '0=fist')");
      d.choice(&P::split, "split", {"all", "train", "test"}, "which part of the split to read");
      d.choice(&P::split_by, "split_by", {"seed", "group"}, "split on a seeded hash of the path, or of the person/session");
      d.field(&P::test_fraction, "test_fraction", "share of items (or groups) in the test split").range(0, 1);
      d.field(&P::seed, "seed", "split seed").range(0, 2147483647);
      d.field(&P::group_regex, "group_regex", "folder datasets: person/session from the file name (first capture group)");
      d.field(&P::group_size, "group_size", "with group_regex: group = (number - group_origin) / group_size").range(0, 1e9);
      d.field(&P::group_origin, "group_origin", "see group_size").range(-1e12, 1e12);
      d.field(&P::max_side, "max_side", "shrink images whose longer side exceeds this (0 = keep size)").range(0, 100000);
      d.field(&P::limit, "limit", "read at most this many items (0 = all)").range(0, 1e9);
      d.field(&P::fps, "fps", "frame rate for timestamps").above(0).at_most(10000);
      d.field(&P::max_megapixels, "max_megapixels",
              "skip an image whose header declares more pixels than this, before decoding it (a decompression bomb)")
          .above(0)
          .at_most(10000);
    });
    return s;
  }
};
constexpr Out<Frame> kFrame{"FRAME", "image with label and truth mask"};
}  // namespace

NodeSpec ImageFolderSourceNode::spec() {
  NodeSpec s;
  s.type = "ImageFolderSource";
  s.summary = "Frames of a labeled image dataset (folder per label or manifest), with splits";
  s.doc = "Frame n is dataset item n (sorted by path), with its label, path and ground-truth mask if any. "
          "Unreadable or corrupt files are reported and skipped. See docs/datasets.md.";
  s.blocking_io = true;
  SourceUriSpec uri;
  uri.schemes = {"dataset"};
  uri.extensions = {".csv", ".yaml", ".yml"};
  uri.directories = true;
  uri.dataset = true;
  s.opens(uri);
  s.output(kFrame).params_from(ImageFolderSourceParams::schema());
  s.example =
      "- id: data\n  type: ImageFolderSource\n  params: {path: ../shared/data/sign-language-digits/Dataset, "
      "classes: [\"0\", \"1\", \"2\"]}\n  outputs: {FRAME: frames}";
  return s;
}

Status ImageFolderSourceNode::open(const Params& p) {
  const ImageFolderSourceParams cfg = ImageFolderSourceParams::schema().read(p);
  try {
    ds_ = load_dataset(cfg.path, dataset_options(p));
  } catch (const DatasetError& e) {
    return Status::error(e.what());
  }
  max_side_ = cfg.max_side;
  max_pixels_ = cfg.max_megapixels * 1e6;
  limit_ = static_cast<std::size_t>(cfg.limit);
  fps_ = cfg.fps;
  std::string counts;
  for (auto& l : ds_.labels) counts += (counts.empty() ? "" : ", ") + l + ": " + std::to_string(ds_.per_label[l]);
  log().info("dataset {}: {} images ({}){}", ds_.root, ds_.items.size(), counts,
             ds_.groups ? ", " + std::to_string(ds_.groups) + " persons/sessions" : std::string());
  return Status::ok();
}

namespace {

// The width and height an image file's header declares (PNG, JPEG, BMP, GIF), from its bytes, without decoding;
// nothing for another format or a header that cannot be read (the decoder then says what is wrong).
std::optional<std::pair<std::uint64_t, std::uint64_t>> declared_size(const std::vector<uchar>& b) {
  const std::size_t n = b.size();
  if (n < 32) return std::nullopt;
  const uchar* h = b.data();
  auto be32 = [](const uchar* p) { return (std::uint64_t{p[0]} << 24) | (p[1] << 16) | (p[2] << 8) | p[3]; };
  auto le32 = [](const uchar* p) { return std::uint64_t{p[0]} | (p[1] << 8) | (p[2] << 16) | (std::uint64_t{p[3]} << 24); };
  if (h[0] == 0x89 && h[1] == 'P' && h[2] == 'N' && h[3] == 'G' && h[12] == 'I' && h[13] == 'H' && h[14] == 'D' && h[15] == 'R')
    return std::make_pair(be32(h + 16), be32(h + 20));
  if (h[0] == 'B' && h[1] == 'M') {
    const auto w = static_cast<std::int32_t>(le32(h + 18)), ht = static_cast<std::int32_t>(le32(h + 22));
    return std::make_pair(static_cast<std::uint64_t>(std::abs(static_cast<long long>(w))),
                          static_cast<std::uint64_t>(std::abs(static_cast<long long>(ht))));
  }
  if (h[0] == 'G' && h[1] == 'I' && h[2] == 'F')
    return std::make_pair(static_cast<std::uint64_t>(h[6] | (h[7] << 8)), static_cast<std::uint64_t>(h[8] | (h[9] << 8)));
  if (h[0] == 0xFF && h[1] == 0xD8) {  // JPEG: walk the markers to the frame header (SOF0..SOF15 but DHT, JPG, DAC)
    std::size_t i = 2;
    while (i + 4 <= n) {
      if (h[i] != 0xFF) return std::nullopt;
      while (i + 1 < n && h[i + 1] == 0xFF) ++i;  // fill bytes
      if (i + 4 > n) return std::nullopt;
      const uchar m = h[i + 1];
      if (m == 0xD8 || (m >= 0xD0 && m <= 0xD7) || m == 0x01) {  // no length
        i += 2;
        continue;
      }
      const std::size_t len = (std::size_t{h[i + 2]} << 8) | h[i + 3];
      if (len < 2) return std::nullopt;
      if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
        if (i + 9 > n) return std::nullopt;
        return std::make_pair(static_cast<std::uint64_t>((h[i + 7] << 8) | h[i + 8]),
                              static_cast<std::uint64_t>((h[i + 5] << 8) | h[i + 6]));
      }
      i += 2 + len;
    }
  }
  return std::nullopt;
}

// The whole file (empty when it cannot be read): read once, for the header check and for the decoder.
std::vector<uchar> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uchar>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

Status ImageFolderSourceNode::process(ProcessContext& ctx) {
  id_ = ctx.node_id();
  while (next_ < ds_.items.size() && (limit_ == 0 || next_ < limit_)) {
    const std::size_t i = next_++;
    const DatasetItem& it = ds_.items[i];
    Frame f;
    const std::vector<uchar> bytes = read_bytes(it.path);
    if (const auto dims = declared_size(bytes); dims && static_cast<double>(dims->first) * dims->second > max_pixels_) {
      log().warn("{}: skipping {}: its header declares {} x {} pixels, over max_megapixels ({:g}); not decoded", id_, it.path,
                 dims->first, dims->second, max_pixels_ / 1e6);
      ++skipped_;
      continue;
    }
    try {
      if (!bytes.empty()) f.bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
    } catch (const cv::Exception& e) {
      log().warn("{}: skipping {}: {}", id_, it.path, e.what());
    }
    if (f.bgr.empty()) {
      log().warn("{}: skipping {}: cannot read or decode the image", id_, it.path);
      ++skipped_;
      continue;
    }
    if (!it.mask_path.empty()) {
      f.truth_mask = cv::imread(it.mask_path, cv::IMREAD_GRAYSCALE);
      if (f.truth_mask.empty() || f.truth_mask.size() != f.bgr.size()) {
        log().warn("{}: {}: mask {} is unreadable or of another size; frame kept without mask", id_, it.path,
                   it.mask_path);
        f.truth_mask.release();
      } else {
        cv::threshold(f.truth_mask, f.truth_mask, 127, 255, cv::THRESH_BINARY);
      }
    }
    if (max_side_ > 0 && std::max(f.bgr.cols, f.bgr.rows) > max_side_) {
      const double k = static_cast<double>(max_side_) / std::max(f.bgr.cols, f.bgr.rows);
      cv::resize(f.bgr, f.bgr, cv::Size(), k, k, cv::INTER_AREA);
      if (!f.truth_mask.empty()) cv::resize(f.truth_mask, f.truth_mask, f.bgr.size(), 0, 0, cv::INTER_NEAREST);
    }
    f.source = it.path;
    f.label = it.label;
    ctx.set_clock(i, static_cast<double>(i) / fps_);
    ctx.emit(kFrame, std::move(f));
    ++emitted_;
    return Status::ok();
  }
  return Status::end_of_stream();
}

Status ImageFolderSourceNode::close() {
  if (skipped_) log().warn("{}: {} of {} images skipped (unreadable)", id_, skipped_, emitted_ + skipped_);
  return Status::ok();
}

}  // namespace gf
