#pragma once
// ImageFolderSource — the frames of a labeled dataset (docs/datasets.md): a folder per label, or a CSV/YAML
// manifest, with class subsets, label aliases and deterministic person/session or seeded-hash splits. Frame n is
// dataset item n (sorted by path); it carries the label, the file path as source, and the ground-truth mask where
// the dataset has one. Images of any size are read as they are (max_side shrinks large ones). A file that cannot
// be read or decoded is reported (path and reason) and skipped — its sequence number is left out — never fatal.
//
// Outputs: FRAME (Frame)
// Params:  path string (required), classes list of string = [] (all), aliases list of string = [] ("0=fist"),
//          split all|train|test = all, split_by seed|group = seed, test_fraction double [0, 1] = 0.3,
//          seed int = 1, group_regex string = "", group_size int = 0, group_origin int = 0,
//          max_side int [0, 100000] = 0 (0 = keep), limit int = 0 (0 = all), fps double = 30,
//          max_megapixels double (0, 10000] = 100 (an image whose header declares more is skipped, not decoded)
//
//   - id: data
//     type: ImageFolderSource
//     params: {path: ../shared/data/sign-language-digits/Dataset, classes: ["0", "1", "2", "3", "4", "5"]}
//     outputs: {FRAME: frames}
#include <condition_variable>
#include <map>
#include <optional>
#include <mutex>
#include <thread>
#include <vector>

#include "gf/dataset.hpp"
#include "gf/node.hpp"
#include "gf/types.hpp"

namespace gf {

class ImageFolderSourceNode : public Node {
 public:
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;
  ~ImageFolderSourceNode() override;

 private:
  // One item read, decoded, its mask attached and shrunk; or why it is skipped (the warning's text).
  struct Loaded {
    Frame frame;
    std::string skip, note;  // note: a warning about a frame that is kept (its mask)
  };
  Loaded load(std::size_t i) const;  // reads only what open() set: safe on any thread
  void worker();
  void stop_workers();

  Dataset ds_;
  std::size_t next_ = 0, end_ = 0, skipped_ = 0, emitted_ = 0;
  int max_side_ = 0;
  double fps_ = 30, max_pixels_ = 100e6;
  bool mirror_ = false;           // each image also mirrored, right after it (training augmentation)
  std::optional<Frame> pending_;  // the mirrored copy of the frame just emitted
  std::string id_;
  // Decoding ahead on decode_threads threads, at most 2 per thread ahead of the frame being emitted; frames are
  // emitted in dataset order whatever order they finish in.
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::size_t, Loaded> ready_;
  std::size_t dispatched_ = 0, ahead_ = 0;
  bool stop_ = false;
};

}  // namespace gf
