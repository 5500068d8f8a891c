#pragma once
/// @file dataset.hpp
/// Labeled image datasets (see docs/datasets.md): a folder per label (`DATASET/<label>/*.png|jpg|…`, masks as
/// `<name>.mask.png` beside an image), or a manifest (CSV with a header, or YAML) listing path, label, and
/// optionally mask and group (person/session). Class subsets, label aliases and deterministic splits.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "gf/node.hpp"
#include "gf/types.hpp"

namespace gf {

struct DatasetItem {
  std::string path;       ///< image file
  std::string label;      ///< after aliases
  std::string raw_label;  ///< as in the dataset
  std::string mask_path;  ///< empty when there is none
  std::string group;      ///< person/session id, empty when unknown
};

struct DatasetOptions {
  std::vector<std::string> classes;            ///< keep only these dataset labels (empty: all)
  std::map<std::string, std::string> aliases;  ///< dataset label -> label used downstream
  std::string split = "all";                   ///< all | train | test
  std::string split_by = "seed";               ///< seed (hash of the file path) | group (hash of the person/session)
  double test_fraction = 0.3;
  std::uint64_t seed = 1;
  /// Folder datasets: the group of a file from its name. The first capture group of `group_regex`; if it is a
  /// number and group_size > 0, group = (n - group_origin) / group_size.
  std::string group_regex;
  long long group_size = 0, group_origin = 0;
};

struct Dataset {
  std::string root;
  std::vector<DatasetItem> items;  ///< sorted by path
  std::vector<std::string> labels;  ///< distinct labels (after aliases), in class order
  std::map<std::string, std::size_t> per_label;
  std::size_t groups = 0;  ///< distinct groups among the items
};

struct DatasetError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The options an ImageFolderSource's params describe (classes, aliases, split, split_by, test_fraction, seed,
/// group_regex, group_size, group_origin). Throws DatasetError on a malformed alias.
GF_API DatasetOptions dataset_options(const Params& p);

/// Reads a dataset folder or manifest. Throws DatasetError with a sentence naming the file (and line).
GF_API Dataset load_dataset(const std::string& path, const DatasetOptions& opt);

/// "0=fist,5=five" -> {0: fist, 5: five}. Throws DatasetError on a malformed entry.
GF_API std::map<std::string, std::string> parse_aliases(const std::string& spec);
/// "0,1, 2" -> {0, 1, 2}
GF_API std::vector<std::string> split_list(const std::string& spec);
/// The stable 64-bit FNV-1a hash used for splits.
GF_API std::uint64_t stable_hash(const std::string& s, std::uint64_t seed);

}  // namespace gf
