#include "image_folder_source_node.hpp"

#include "gf/image_decode.hpp"
#include "gf/media.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <vector>

#include "gf/param_schema.hpp"

#include <opencv2/imgproc.hpp>

#include "gf/log.hpp"
#include "gf/media.hpp"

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
  int decode_threads = 0;
  bool mirror = false;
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
      d.field(&P::decode_threads, "decode_threads",
              "images decoded ahead in parallel on this many threads (0 = one per core, at most 4; 1 = one at a time "
              "in the source); frames still come in dataset order")
          .range(0, 64);
      d.field(&P::mirror, "mirror",
              "also emit every image mirrored left to right, right after it, with its label, person and mirrored mask "
              "(source: PATH#mirror): training augmentation, set by train/compare --augment mirror");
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
  end_ = cfg.limit > 0 ? std::min(ds_.items.size(), static_cast<std::size_t>(cfg.limit)) : ds_.items.size();
  fps_ = cfg.fps;
  mirror_ = cfg.mirror;
  pending_.reset();
  const int threads = cfg.decode_threads > 0 ? cfg.decode_threads
                                             : static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 4u));
  stop_workers();  // a node opened again starts over
  next_ = dispatched_ = skipped_ = emitted_ = 0;
  stop_ = false;
  if (threads > 1 && end_ > 1) {
    media::prepare_image_codecs();  // OpenCV's codec list built here, not by the first two workers at once
    ahead_ = 2 * static_cast<std::size_t>(threads);
    for (int t = 0; t < threads; ++t) workers_.emplace_back([this] { worker(); });
  }
  std::string counts;
  for (auto& l : ds_.labels) counts += (counts.empty() ? "" : ", ") + l + ": " + std::to_string(ds_.per_label[l]);
  log().info("dataset {}: {} images ({}){}", ds_.root, ds_.items.size(), counts,
             ds_.groups ? ", " + std::to_string(ds_.groups) + " persons/sessions" : std::string());
  return Status::ok();
}

namespace {

// The whole file (empty when it cannot be read): read once, for the header check and for the decoder. One read of
// the size the file has (a byte-at-a-time stream iterator took 3% of a compare's CPU time); a file that cannot
// tell its size is read as a stream, and a file that grew while being read is read on to its end.
std::vector<uchar> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  const std::uintmax_t size = !ec && std::filesystem::is_regular_file(st) ? std::filesystem::file_size(path, ec) : 0;
  if (ec || size == 0) return std::vector<uchar>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::vector<uchar> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  if (in) bytes.insert(bytes.end(), std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return bytes;
}

}  // namespace

ImageFolderSourceNode::Loaded ImageFolderSourceNode::load(std::size_t i) const {
  const DatasetItem& it = ds_.items[i];
  Loaded l;
  Frame& f = l.frame;
  try {
    const std::vector<uchar> bytes = read_bytes(it.path);
    DecodedImage img = decode_image(bytes, max_pixels_);
    if (img.over_cap) {
      l.skip = fmt::format("its header declares {} x {} pixels, over max_megapixels ({:g}); not decoded", img.declared_w,
                           img.declared_h, max_pixels_ / 1e6);
      return l;
    }
    f.bgr = std::move(img.bgr);
    if (f.bgr.empty()) {
      l.skip = img.error.empty() ? "cannot read or decode the image" : img.error;
      return l;
    }
    if (!it.mask_path.empty()) {
      f.truth_mask = decode_mask(read_bytes(it.mask_path), f.bgr.size());
      if (f.truth_mask.empty()) {
        l.note = "mask " + it.mask_path + " is unreadable or of another size; frame kept without mask";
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
  } catch (const std::exception& e) {
    l.frame = Frame();
    l.skip = std::string("cannot read or decode the image (") + e.what() + ")";
    return l;
  }
  f.source = it.path;
  f.label = it.label;
  return l;
}

void ImageFolderSourceNode::worker() {
  std::unique_lock lk(mu_);
  for (;;) {
    cv_.wait(lk, [&] { return stop_ || (dispatched_ < end_ && dispatched_ < next_ + ahead_); });
    if (stop_) return;
    const std::size_t i = dispatched_++;
    lk.unlock();
    Loaded l = load(i);
    lk.lock();
    ready_.emplace(i, std::move(l));
    cv_.notify_all();
  }
}

void ImageFolderSourceNode::stop_workers() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
  ready_.clear();
}

ImageFolderSourceNode::~ImageFolderSourceNode() { stop_workers(); }

Status ImageFolderSourceNode::process(ProcessContext& ctx) {
  id_ = ctx.node_id();
  if (pending_) {  // the mirrored copy of item next_ - 1: sequence 2 i + 1
    const std::size_t i = next_ - 1;
    ctx.set_clock(2 * i + 1, static_cast<double>(2 * i + 1) / fps_);
    ctx.emit(kFrame, std::move(*pending_));
    pending_.reset();
    ++emitted_;
    return Status::ok();
  }
  while (next_ < end_) {
    const std::size_t i = next_;
    Loaded l;
    if (workers_.empty()) {
      l = load(i);
      ++next_;
    } else {
      std::unique_lock lk(mu_);
      cv_.wait(lk, [&] { return ready_.count(i) != 0; });
      auto it = ready_.find(i);
      l = std::move(it->second);
      ready_.erase(it);
      ++next_;
      cv_.notify_all();  // room ahead for the workers
    }
    if (!l.note.empty()) log().warn("{}: {}: {}", id_, ds_.items[i].path, l.note);
    if (!l.skip.empty()) {
      log().warn("{}: skipping {}: {}", id_, ds_.items[i].path, l.skip);
      ++skipped_;
      continue;
    }
    if (mirror_) {
      Frame m;  // its own pixels (a copy of the Frame would share them)
      m.label = l.frame.label;
      cv::flip(l.frame.bgr, m.bgr, 1);
      if (!l.frame.truth_mask.empty()) cv::flip(l.frame.truth_mask, m.truth_mask, 1);
      m.source = l.frame.source + "#mirror";
      pending_ = std::move(m);
      ctx.set_clock(2 * i, static_cast<double>(2 * i) / fps_);
    } else {
      ctx.set_clock(i, static_cast<double>(i) / fps_);
    }
    ctx.emit(kFrame, std::move(l.frame));
    ++emitted_;
    return Status::ok();
  }
  return Status::end_of_stream();
}

Status ImageFolderSourceNode::close() {
  stop_workers();
  if (skipped_) log().warn("{}: {} of {} images skipped (unreadable)", id_, skipped_, emitted_ + skipped_);
  return Status::ok();
}

}  // namespace gf
