// gestureflow synth — render a labeled dataset (image, mask, label, render parameters) or a video with a
// per-frame label track, from one seed: the same seed gives the same bytes.
#include "synth_cmd.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>


#include "gf/dataset.hpp"
#include "gf/media.hpp"
#include "hand_renderer.hpp"
#include "progress.hpp"

namespace fs = std::filesystem;

namespace gf::cli {

namespace {

unsigned synth_extras(const std::string& list) {
  std::vector<std::string> names;
  std::stringstream ss(list);
  for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
  return synth::parse_extras(names);
}

struct SynthArgs {
  std::string out, video, sequence = "5:2,0:1.5,2:2,1:2,3:2,4:2", classes = "0,1,2,3,4,5", difficulty = "medium";
  std::string format = "png", extras;
  int per_class = 50, persons = 10, width = 640, height = 480;
  long long seed = 1;
  double fps = 30;
  bool force = false, paper = false;
};

int write_dataset(const SynthArgs& a) {
  std::vector<int> classes;
  for (auto& c : split_list(a.classes)) {
    std::size_t used = 0;
    int k = -1;
    try {
      k = std::stoi(c, &used);
    } catch (...) {
    }
    if (used != c.size() || k < 0 || k > 5) {
      std::cerr << "error: --classes: '" << c << "' is not a finger count 0..5\n";
      return 2;
    }
    classes.push_back(k);
  }
  fs::path root = a.out;
  std::error_code ec;
  if (fs::exists(root) && !fs::is_empty(root, ec) && !a.force) {
    std::cerr << "error: " << a.out << " exists and is not empty; choose another --out or pass --force\n";
    return 2;
  }
  fs::create_directories(root, ec);
  if (ec) {
    std::cerr << "error: cannot create " << a.out << ": " << ec.message() << "\n";
    return 1;
  }
  synth::Options o{a.width, a.height, synth::parse_difficulty(a.difficulty), synth_extras(a.extras), a.paper};
  synth::Renderer r(static_cast<std::uint64_t>(a.seed));
  std::vector<synth::Person> persons;
  for (int i = 0; i < a.persons; ++i) persons.push_back(r.sample_person(o));
  std::ofstream manifest(root / "manifest.csv");
  manifest << "path,label,mask,group\n";
  const long long total = static_cast<long long>(classes.size()) * a.per_class;
  Progress bar("synth", total);
  long long n = 0;
  for (int k : classes) fs::create_directories(root / std::to_string(k));
  // Person-major order: every person shows every class, as in a real recording session.
  for (int i = 0; i < a.per_class; ++i)
    for (int k : classes) {
      const synth::Person& person = persons[static_cast<std::size_t>(i) % persons.size()];
      synth::Scene s = r.sample_scene(person, k, o);
      synth::Rendered img = r.render(s);
      char name[64];
      std::snprintf(name, sizeof name, "synth_%06lld", n);
      const fs::path dir = root / std::to_string(k);
      const std::string ext = a.format == "jpg" ? ".jpg" : ".png";
      const fs::path ip = dir / (std::string(name) + ext), mp = dir / (std::string(name) + ".mask.png");
      if (!media::write(ip.string(), img.bgr) || !media::write(mp.string(), img.mask)) {
        std::cerr << "error: cannot write " << ip.string() << "\n";
        return 1;
      }
      std::ofstream(dir / (std::string(name) + ".json")) << synth::Renderer::to_json(s) << "\n";
      manifest << std::to_string(k) << "/" << name << ext << "," << k << "," << k << "/" << name << ".mask.png,person"
               << person.id << "\n";
      manifest.flush();
      bar.update(++n);
    }
  bar.done();
  std::cout << "wrote " << n << " scenes (" << classes.size() << " classes x " << a.per_class << ", " << a.persons
            << " persons, " << a.difficulty << ") to " << a.out << "/<label>/ and " << (root / "manifest.csv").string()
            << "\n";
  return 0;
}

int write_video(const SynthArgs& a) {
  std::vector<synth::Segment> segs;
  try {
    segs = synth::parse_sequence(a.sequence);
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: --sequence: " << e.what() << "\n";
    return 2;
  }
  fs::path vp = a.video;
  if (fs::exists(vp) && !a.force) {
    std::cerr << "error: " << a.video << " exists; choose another name or pass --force\n";
    return 2;
  }
  if (vp.has_parent_path()) fs::create_directories(vp.parent_path());
  const std::string ext = vp.extension().string();
  const int fourcc = ext == ".mp4" ? media::fourcc('m', 'p', '4', 'v') : media::fourcc('M', 'J', 'P', 'G');
  const std::unique_ptr<media::VideoWriter> w = media::open_video_writer(a.video, fourcc, a.fps, cv::Size(a.width, a.height));
  if (!w) {
    std::cerr << "error: cannot write video " << a.video << " (use .avi for MJPG, or .mp4)\n";
    return 1;
  }
  synth::Options o{a.width, a.height, synth::parse_difficulty(a.difficulty), synth_extras(a.extras), a.paper};
  synth::SequenceGenerator gen(static_cast<std::uint64_t>(a.seed), o, segs, a.fps);
  std::ofstream labels(a.video + ".labels.csv");
  labels << "frame,label\n";
  Progress bar("synth", gen.total_frames());
  for (long long n = 0; n < gen.total_frames(); ++n) {
    int fingers = 0;
    synth::Rendered r = gen.frame(n, fingers);
    w->write(r.bgr);
    labels << n << "," << fingers << "\n";
    bar.update(n + 1);
  }
  bar.done();
  std::cout << "wrote " << gen.total_frames() << " frames (" << a.fps << " fps) to " << a.video << " and labels to "
            << a.video << ".labels.csv\n";
  return 0;
}

}  // namespace

std::function<int()> add_synth_command(CLI::App& app) {
  auto a = std::make_shared<SynthArgs>();
  auto* c = app.add_subcommand("synth", "Render labeled gesture scenes with pixel-exact masks (a dataset or a video)");
  c->footer(
      "Dataset: --out DIR writes DIR/<count>/synth_NNNNNN.png (+ .mask.png, .json) and DIR/manifest.csv.\n"
      "Video:   --video FILE.avi writes a timed gesture sequence and FILE.avi.labels.csv.\n"
      "The same seed and options give the same bytes.");
  auto* out = c->add_option("--out", a->out, "dataset folder to write");
  auto* video = c->add_option("--video", a->video, "video file to write (.avi MJPG, or .mp4)");
  out->excludes(video);
  c->add_option("--per-class", a->per_class, "scenes per class")->default_val(50)->check(CLI::Range(1, 1000000));
  c->add_option("--classes", a->classes, "finger counts, comma-separated")->default_val("0,1,2,3,4,5");
  c->add_option("--persons", a->persons, "simulated persons (skin tone, hand shape, sleeve)")
      ->default_val(10)
      ->check(CLI::Range(1, 100000));
  c->add_option("--sequence", a->sequence, "video: count:seconds,... ")->default_val(a->sequence);
  c->add_option("--fps", a->fps, "video frame rate")->default_val(30)->check(CLI::Range(1.0, 240.0));
  c->add_option("--seed", a->seed, "random seed")->default_val(1)->check(CLI::Range(0LL, 2147483647LL));
  c->add_option("--width", a->width, "image width")->default_val(640)->check(CLI::Range(64, 8192));
  c->add_option("--height", a->height, "image height")->default_val(480)->check(CLI::Range(64, 8192));
  c->add_option("--difficulty", a->difficulty, "easy, medium or hard")
      ->default_val("medium")
      ->check(CLI::IsMember({"easy", "medium", "hard"}));
  c->add_option("--extras", a->extras,
                 "what the papers' conditions exclude, comma-separated: desk (wooden/beige desk), face (the person's face, "
                 "neck and shirt), backlight (bright window, hand in shadow), warm (warm colour cast), thumb (a raised "
                 "thumb held sideways), or all")
      ->check([](const std::string& v) {
        try {
          synth_extras(v);
          return std::string();
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
      });
  c->add_flag("--paper", a->paper,
              "the papers' gestures (1 = index finger ... 4 = four fingers, 5 = open hand, 0 = fist) under their stated "
              "conditions: plain wall, long sleeves, frontal upright hand");
  c->add_option("--format", a->format, "dataset image format")->default_val("png")->check(CLI::IsMember({"png", "jpg"}));
  c->add_flag("--force", a->force, "write into a non-empty folder / over an existing video");
  return [a, c]() -> int {
    if (a->out.empty() && a->video.empty()) {
      std::cerr << "error: synth: give --out DIR (a dataset) or --video FILE (a sequence)\n";
      return 2;
    }
    return a->out.empty() ? write_video(*a) : write_dataset(*a);
  };
}

}  // namespace gf::cli
