// P1's classifiers: svm-scale scaling, stratified folds, the grid search, the versioned model file, SvmClassifier and
// TemplateClassifier as nodes, the shape distance against cv::matchShapes, `gestureflow train` end to end on
// synthetic hands (cross-checked with LIBSVM's own svm-scale/svm-predict), and the real-data figures.
#include <gtest/gtest.h>

#include <atomic>

#include <cmath>
#include <fstream>
#include <random>
#include <regex>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "contour_hu_fingertips_node.hpp"
#include "gf/results.hpp"
#include "node_runner.hpp"
#include "io_env.hpp"
#include "svm_model.hpp"
#include "template_model.hpp"

using namespace gf;
using gf::testing::NodeRunner;

namespace {

// Three Gaussian blobs in 2-D plus a constant third feature.
learn::TrainSet blobs(int per_class, unsigned seed, double sigma = 0.7) {
  learn::TrainSet s;
  s.layout = {"a", "b", "const"};
  s.classes = {"left", "right", "up"};
  const double cx[3] = {0, 5, 0}, cy[3] = {0, 0, 5};
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, sigma);
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < per_class; ++i) {
      s.x.push_back({cx[c] + n(rng), cy[c] + n(rng), 7.0});
      s.y.push_back(c);
    }
  return s;
}

learn::SvmTrainOptions coarse() {
  learn::SvmTrainOptions o;
  for (int e = -5; e <= 15; e += 4) o.log2c.push_back(e);
  for (int e = 3; e >= -15; e -= 4) o.log2g.push_back(e);
  return o;
}

Features feats(std::vector<std::string> names, std::vector<double> v) {
  Features f;
  f.names = std::move(names);
  f.values = std::move(v);
  return f;
}

nlohmann::json read_json(const std::string& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

}  // namespace

TEST(SvmScale, MapsEachFeatureRangeToMinusOneOneAndConstantsToZero) {
  learn::Scaling s;
  s.fit({{0, 10, 3}, {4, 20, 3}, {2, 15, 3}});
  const auto v = s.apply({1, 20, 3});
  EXPECT_DOUBLE_EQ(v[0], -0.5);
  EXPECT_DOUBLE_EQ(v[1], 1.0);
  EXPECT_DOUBLE_EQ(v[2], 0.0);  // svm-scale drops a constant feature
  EXPECT_DOUBLE_EQ(s.apply({-4, 10, 9})[0], -3.0);  // outside the training range: extrapolated, as svm-scale
  EXPECT_EQ(s.range_file_text(), "x\n-1 1\n1 0 4\n2 10 20\n");
}

TEST(SvmFolds, AreStratifiedAndBalanced) {
  std::vector<int> y;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 10 + 7 * c; ++i) y.push_back(c);
  const auto f = learn::stratified_folds(y, 3, 5, 1);
  for (int c = 0; c < 3; ++c) {
    std::vector<int> n(5, 0);
    for (std::size_t i = 0; i < y.size(); ++i)
      if (y[i] == c) ++n[static_cast<std::size_t>(f[i])];
    EXPECT_LE(*std::max_element(n.begin(), n.end()) - *std::min_element(n.begin(), n.end()), 1) << "class " << c;
  }
  EXPECT_EQ(f, learn::stratified_folds(y, 3, 5, 1));
  EXPECT_NE(f, learn::stratified_folds(y, 3, 5, 2));
}

TEST(SvmModel, LearnsSeparableBlobsAndRoundTripsThroughTheModelFile) {
  const auto set = blobs(40, 3);
  learn::SvmTrainReport rep;
  auto m = learn::SvmModel::train(set, coarse(), &rep);
  EXPECT_EQ(rep.grid.size(), 6u * 5u);
  EXPECT_GE(rep.cv_accuracy, 0.97);
  EXPECT_GT(rep.support_vectors, 0);
  // The chosen point is the grid's best.
  for (auto& g : rep.grid) EXPECT_LE(g.accuracy, rep.cv_accuracy);
  const auto p = m.predict({5.1, -0.2, 7.0});
  EXPECT_EQ(p.cls, 1);
  EXPECT_GT(p.score, 0.8);
  EXPECT_LE(p.score, 1.0);
  EXPECT_EQ(m.predict({0.1, 4.8, 7}).cls, 2);
  test::TempDir d("svm_model");
  m.save(d.str("m.model"));
  auto back = learn::SvmModel::load(d.str("m.model"));
  EXPECT_EQ(back.header().features, set.layout);
  EXPECT_EQ(back.header().classes, set.classes);
  EXPECT_EQ(back.c(), m.c());
  EXPECT_EQ(back.gamma(), m.gamma());
  const auto test = blobs(20, 99);
  for (std::size_t i = 0; i < test.size(); ++i) {
    const auto a = m.predict(test.x[i]), b = back.predict(test.x[i]);
    EXPECT_EQ(a.cls, b.cls);
    EXPECT_DOUBLE_EQ(a.score, b.score);
  }
}

TEST(SvmModel, GridSearchIsTheSameOnOneThreadAndOnMany) {
  const auto set = blobs(25, 5, 1.6);  // overlapping: accuracies differ across the grid
  auto o1 = coarse(), o2 = coarse();
  o1.jobs = 1;
  o2.jobs = 3;
  learn::SvmTrainReport r1, r2;
  learn::SvmModel::train(set, o1, &r1);
  learn::SvmModel::train(set, o2, &r2);
  ASSERT_EQ(r1.grid.size(), r2.grid.size());
  for (std::size_t i = 0; i < r1.grid.size(); ++i) EXPECT_EQ(r1.grid[i].accuracy, r2.grid[i].accuracy) << i;
  EXPECT_EQ(r1.c, r2.c);
  EXPECT_EQ(r1.gamma, r2.gamma);
  // One grid point's accuracy is what cross_validate gives for it on the scaled data.
  learn::Scaling sc;
  sc.fit(set.x);
  std::vector<std::vector<double>> scaled;
  for (auto& r : set.x) scaled.push_back(sc.apply(r));
  EXPECT_DOUBLE_EQ(learn::SvmModel::cross_validate(scaled, set.y, 3, r1.c, r1.gamma, 5, 1, 2), r1.cv_accuracy);
}

// A stop asked for mid-grid (Ctrl-C in train): the fits not yet started are skipped and train() throws, with no
// final model trained.
TEST(SvmModel, AStopRequestSkipsTheRestOfTheGridAndThrows) {
  const auto set = blobs(25, 5, 1.6);
  auto o = learn::SvmTrainOptions{};  // the full grid: 110 points x 5 folds
  o.jobs = 2;
  std::atomic<long long> fits{0};
  o.progress = [&](long long d, long long) { fits = d; };
  o.stop = [&] { return fits.load() >= 10; };
  EXPECT_THROW(learn::SvmModel::train(set, o, nullptr), learn::TrainingStopped);
  EXPECT_GE(fits.load(), 10);
  EXPECT_LE(fits.load(), 12) << "at most one fit per thread after the request";
}

TEST(SvmModel, RefusesAnEmptyOrOneClassSet) {
  learn::TrainSet s;
  s.layout = {"a"};
  s.classes = {"x", "y"};
  EXPECT_THROW(learn::SvmModel::train(s, coarse(), nullptr), learn::ModelError);
  s.x = {{1}, {2}};
  s.y = {0, 0};
  try {
    learn::SvmModel::train(s, coarse(), nullptr);
    FAIL();
  } catch (const learn::ModelError& e) {
    EXPECT_STREQ(e.what(), "training samples of only one class; an SVM needs at least two");
  }
}

TEST(ModelFile, ErrorsNameTheFileAndWhatIsWrong) {
  test::TempDir d("model_file");
  auto msg = [](const std::string& p, const std::string& kind) {
    try {
      learn::ModelHeader h;
      learn::read_model_file(p, kind, h);
    } catch (const learn::ModelError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(msg(d.str("none.model"), "svm"), d.str("none.model") + ": no such model file");
  test::write_bytes(d.str("a.model"), "kind: svm\n");
  EXPECT_EQ(msg(d.str("a.model"), "svm"), d.str("a.model") + ": not a gestureflow model file (no 'gestureflow_model:' version key)");
  test::write_bytes(d.str("b.model"), "gestureflow_model: 2\nkind: svm\n");
  EXPECT_EQ(msg(d.str("b.model"), "svm"),
            d.str("b.model") + ": model format version 2; this gestureflow reads version 1 (retrain with gestureflow train)");
  test::write_bytes(d.str("c.model"), "gestureflow_model: 1\nkind: template\nfeatures: [a]\nclasses: [x, y]\ntemplate: {}\n");
  EXPECT_EQ(msg(d.str("c.model"), "svm"), d.str("c.model") + ": a 'template' model, but this node reads 'svm' models");
  test::write_bytes(d.str("d.model"), "gestureflow_model: 1\nkind: svm\nfeatures: [a]\nclasses: [x]\nsvm: {}\n");
  EXPECT_EQ(msg(d.str("d.model"), "svm"), d.str("d.model") + ": 'classes' needs at least two labels");
  test::write_bytes(d.str("e.model"), "gestureflow_model: 1\nkind: svm\nfeatures: [a]\nclasses: [x, y]\nsvm: {C: 1, gamma: 1}\n");
  try {
    learn::SvmModel::load(d.str("e.model"));
    FAIL();
  } catch (const learn::ModelError& e) {
    EXPECT_STREQ(e.what(), (d.str("e.model") + ": svm: no 'scale:' ranges").c_str());
  }
}

TEST(SvmClassifierNode, LabelsScoresRejectsAndChecksTheLayout) {
  test::load_plugins();
  test::TempDir d("svm_node");
  learn::SvmModel::train(blobs(40, 3), coarse(), nullptr).save(d.str("m.model"));
  NodeRunner r("SvmClassifier", "{model: " + d.str("m.model") + "}");
  ASSERT_TRUE(r.ok()) << r.error();
  r.push("FEATURES", feats({"a", "b", "const"}, {5.2, 0.3, 7}));
  ASSERT_TRUE(r.run().is_ok());
  EXPECT_EQ(r.last<Gesture>("GESTURE").label, "right");
  EXPECT_FALSE(r.last<Gesture>("GESTURE").rejected);
  EXPECT_GT(r.last<Gesture>("GESTURE").score, 0.8);
  Features rej = feats({"a", "b", "const"}, {0, 0, 0});
  rej.reject_reason = "touches_border";
  r.push("FEATURES", rej);
  ASSERT_TRUE(r.run().is_ok());
  EXPECT_TRUE(r.last<Gesture>("GESTURE").rejected);
  EXPECT_EQ(r.last<Gesture>("GESTURE").reason, "touches_border");

  // Halfway between two blobs the probability is low: min_score rejects, keeping the label it would have given.
  NodeRunner strict("SvmClassifier", "{model: " + d.str("m.model") + ", min_score: 0.9}");
  strict.push("FEATURES", feats({"a", "b", "const"}, {2.5, 2.5, 7}));
  ASSERT_TRUE(strict.run().is_ok());
  EXPECT_TRUE(strict.last<Gesture>("GESTURE").rejected);
  EXPECT_EQ(strict.last<Gesture>("GESTURE").reason, "low_score");
  EXPECT_FALSE(strict.last<Gesture>("GESTURE").label.empty());

  NodeRunner other("SvmClassifier", "{model: " + d.str("m.model") + "}");
  other.push("FEATURES", feats({"fingers", "transitions"}, {1, 2}));
  const Status s = other.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_EQ(s.message(), "model " + d.str("m.model") +
                             " reads features [a, b, const] but the stream carries [fingers, transitions]: retrain the "
                             "model with this pipeline (gestureflow train)");

  NodeRunner missing("SvmClassifier", "{model: " + d.str("nope.model") + "}");
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find(d.str("nope.model") + ": no such model file; train one with: gestureflow train"),
            std::string::npos)
      << missing.error();
}

TEST(ShapeDistance, IsCvMatchShapesOnLogScaledHuMoments) {
  std::vector<std::vector<cv::Point>> shapes;
  for (int k = 0; k < 3; ++k) {
    cv::Mat m = cv::Mat::zeros(240, 240, CV_8UC1);
    cv::ellipse(m, {110, 100}, {40 + 10 * k, 70 - 5 * k}, 15 + 30 * k, 0, 360, cv::Scalar(255), cv::FILLED);
    cv::rectangle(m, cv::Rect(70 + 20 * k, 150, 30 + 15 * k, 60), cv::Scalar(255), cv::FILLED);
    cv::circle(m, {150 - 20 * k, 60 + 10 * k}, 18, cv::Scalar(255), cv::FILLED);
    std::vector<std::vector<cv::Point>> cs;
    cv::findContours(m, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    ASSERT_EQ(cs.size(), 1u);
    shapes.push_back(cs[0]);
  }
  auto logged = [](const std::vector<cv::Point>& c) {
    std::vector<double> v;
    for (double h : contour_hu(c, false)) v.push_back(h == 0 ? 0.0 : -std::copysign(1.0, h) * std::log10(std::abs(h)));
    return v;
  };
  const std::pair<learn::ShapeMetric, int> methods[] = {{learn::ShapeMetric::I1, cv::CONTOURS_MATCH_I1},
                                                       {learn::ShapeMetric::I2, cv::CONTOURS_MATCH_I2},
                                                       {learn::ShapeMetric::I3, cv::CONTOURS_MATCH_I3}};
  for (std::size_t a = 0; a < shapes.size(); ++a)
    for (std::size_t b = 0; b < shapes.size(); ++b)
      for (auto [ours, cv_method] : methods) {
        const double want = cv::matchShapes(shapes[a], shapes[b], cv_method, 0);
        EXPECT_NEAR(learn::shape_distance(logged(shapes[a]), logged(shapes[b]), ours), want, 1e-9 * want + 1e-12)
            << a << " vs " << b << " method " << cv_method;
      }
}

TEST(TemplateModel, KMedoidsPickARealShapeFromEachCluster) {
  // Class 0 has two clusters; class 1 one. Positive values as log-scaled moments are.
  learn::TrainSet s;
  s.layout = {"hu1", "hu2", "other"};
  s.classes = {"a", "b"};
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0, 0.02);
  for (int i = 0; i < 30; ++i) {
    s.x.push_back({1.0 + n(rng), 2.0 + n(rng), 0});
    s.y.push_back(0);
    s.x.push_back({3.0 + n(rng), 4.0 + n(rng), 0});
    s.y.push_back(0);
    s.x.push_back({1.5 + n(rng), 4.0 + n(rng), 0});
    s.y.push_back(1);
  }
  learn::TemplateTrainOptions o;
  o.features = {"hu1", "hu2"};
  o.metric = learn::ShapeMetric::I2;
  o.per_class = 2;
  learn::TemplateTrainReport rep;
  auto m = learn::TemplateModel::train(s, o, &rep);
  ASSERT_EQ(m.templates().size(), 4u);
  int near1 = 0, near3 = 0;
  for (auto& t : m.templates()) {
    ASSERT_EQ(t.values.size(), 2u);
    bool real = false;  // a template is one of the training shapes
    for (auto& x : s.x) real = real || (x[0] == t.values[0] && x[1] == t.values[1]);
    EXPECT_TRUE(real);
    if (t.cls == 0) (std::abs(t.values[0] - 1) < 0.2 ? near1 : near3)++;
  }
  EXPECT_EQ(near1, 1);
  EXPECT_EQ(near3, 1);
  EXPECT_DOUBLE_EQ(rep.train_accuracy, 1.0);
  const auto p = m.predict({3.01, 3.98, 123});
  EXPECT_EQ(p.cls, 0);
  EXPECT_GT(p.score, 0.9);
  test::TempDir d("template_model");
  m.save(d.str("t.model"));
  auto back = learn::TemplateModel::load(d.str("t.model"));
  EXPECT_EQ(back.templates().size(), 4u);
  EXPECT_EQ(back.metric(), learn::ShapeMetric::I2);
  EXPECT_DOUBLE_EQ(back.predict({1.6, 3.9, 0}).score, m.predict({1.6, 3.9, 0}).score);

  test::load_plugins();
  NodeRunner r("TemplateClassifier", "{model: " + d.str("t.model") + ", max_distance: 0.5}");
  ASSERT_TRUE(r.ok()) << r.error();
  r.push("FEATURES", feats({"hu1", "hu2", "other"}, {1.52, 3.97, 0}));
  ASSERT_TRUE(r.run().is_ok());
  EXPECT_EQ(r.last<Gesture>("GESTURE").label, "b");
  r.push("FEATURES", feats({"hu1", "hu2", "other"}, {4.5, 0.5, 0}));  // |m| >= 5 would be skipped, as OpenCV does
  ASSERT_TRUE(r.run().is_ok());
  EXPECT_TRUE(r.last<Gesture>("GESTURE").rejected);
  EXPECT_EQ(r.last<Gesture>("GESTURE").reason, "too_far");
}

// `gestureflow train` end to end on rendered hands with person groups (synth's manifest), then `run` with the model.
class TrainCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("train_cli");
    std::string out;
    ASSERT_EQ(test::shell(std::string(GF_CLI) + " synth --out " + dir_->str("data") +
                              " --per-class 40 --persons 12 --width 320 --height 240 --seed 31 --difficulty easy 2>&1",
                          out),
              0)
        << out;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string cli() { return std::string(GF_CLI) + " "; }
  static std::string pipe(const std::string& f) { return std::string(GF_SOURCE_DIR) + "/pipelines/" + f; }
  static test::TempDir* dir_;
};
test::TempDir* TrainCli::dir_ = nullptr;

TEST_F(TrainCli, TrainsTheSvmEvaluatesHeldOutPersonsAndAgreesWithLibsvmsTools) {
  std::string out;
  const std::string model = dir_->str("p1.model");
  ASSERT_EQ(test::shell(cli() + "train " + pipe("p1_svm.yaml") + " --dataset " + dir_->str("data/manifest.csv") +
                            " --split person --grid coarse --out " + model + " --report " + dir_->str("rep.json") +
                            " --export-libsvm " + dir_->str("libsvm") + " 2>&1",
                        out),
            0)
      << out;
  EXPECT_NE(out.find("person-disjoint"), std::string::npos) << out;
  EXPECT_NE(out.find("grid search: 30 (C, gamma) points x 5 folds"), std::string::npos) << out;
  const auto rep = read_json(dir_->str("rep.json"));
  const std::size_t images = rep["train"]["images"], tested = rep["test"]["images"];
  EXPECT_EQ(images + tested, 240u);
  EXPECT_GT(tested, 30u);
  const double acc = rep["test"]["accuracy"], cv = rep["svm"]["cv_accuracy"];
  // Measured 2026-12-14: cross-validated 94.1%, the 66 images of 3 held-out persons 93.9% (3 rejected by the
  // aspect gate). The floor guards against a broken feature or classifier path.
  EXPECT_GE(cv, 0.90) << out;
  EXPECT_GE(acc, 0.90) << out;
  EXPECT_EQ(rep["features"].size(), 8u);
  EXPECT_EQ(rep["classes"], nlohmann::json::parse(R"(["0","1","2","3","4","5"])"));

  // LIBSVM's command-line tools on the exported files give the same held-out accuracy on the accepted images.
  std::string which;
  if (test::shell("command -v svm-scale && command -v svm-predict", which) != 0) {
    std::printf("libsvm-tools absent: the svm-scale/svm-predict cross-check is skipped\n");
  } else {
    const std::string x = dir_->str("libsvm");
    ASSERT_EQ(test::shell("svm-scale -r " + x + "/range " + x + "/test.txt > " + x + "/test.scale && svm-predict -b 1 " + x +
                              "/test.scale " + x + "/model.libsvm " + x + "/pred.txt",
                          out),
              0)
        << out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(Accuracy = [0-9.]+% \((\d+)/(\d+)\))"))) << out;
    const std::size_t accepted = tested - static_cast<std::size_t>(std::lround(double(rep["test"]["rejected"]) * double(tested)));
    std::size_t correct = 0;
    for (auto& [k, v] : rep["test"]["per_class"].items()) correct += v["correct"].get<std::size_t>();
    EXPECT_EQ(std::stoul(m[2]), accepted);
    EXPECT_EQ(std::stoul(m[1]), correct);
  }

  // The pipeline runs with the model; ResultsWriter writes a record per held-out image.
  ASSERT_EQ(test::shell(cli() + "run " + pipe("p1_svm.yaml") + " --set svm.model=" + model + " --set data.path=" +
                            dir_->str("data/manifest.csv") + " --set results.path=" + dir_->str("res.jsonl") + " 2>&1",
                        out),
            0)
      << out;
  EXPECT_EQ(read_results(dir_->str("res.jsonl")).records.size(), tested);

  // P2's features into a P1 model: the layout check names both.
  const std::string yaml = "include: [" + pipe("include/p2_core.yaml") +
                           "]\nnodes:\n"
                           "  - {id: data, type: ImageFolderSource, params: {path: " + dir_->str("data/manifest.csv") +
                           ", limit: 3}, outputs: {FRAME: frames}}\n"
                           "  - {id: svm, type: SvmClassifier, params: {model: " + model +
                           "}, inputs: {FEATURES: p2.features}, outputs: {GESTURE: g}}\n";
  test::write_bytes(dir_->str("mismatch.yaml"), yaml);
  EXPECT_EQ(test::shell(cli() + "run " + dir_->str("mismatch.yaml") + " 2>&1", out), 1) << out;
  EXPECT_NE(out.find("reads features [hu1, hu2, hu3, hu4, hu5, hu6, hu7, fingertips] but the stream carries [fingers, "
                     "transitions, centre_distance, band_rows]"),
            std::string::npos)
      << out;
}

TEST_F(TrainCli, TrainsTheTemplateBaseline) {
  std::string out;
  ASSERT_EQ(test::shell(cli() + "train " + pipe("p1_template.yaml") + " --dataset " + dir_->str("data/manifest.csv") +
                            " --split person --templates-per-class 3 --out " + dir_->str("t.model") + " --report " +
                            dir_->str("trep.json") + " 2>&1",
                        out),
            0)
      << out;
  const auto rep = read_json(dir_->str("trep.json"));
  EXPECT_EQ(rep["template"]["templates"], 18);
  // Measured 2026-12-14: 57.6% on the held-out persons (Hu moments alone separate finger counts poorly).
  EXPECT_GT(double(rep["test"]["accuracy"]), 0.4) << "well above chance (1/6)";
  learn::ModelHeader h;
  learn::read_model_file(dir_->str("t.model"), "template", h);
  EXPECT_EQ(h.features.size(), 8u);
}

TEST_F(TrainCli, ClearErrorsForWhatCannotBeTrained) {
  std::string out;
  EXPECT_EQ(test::shell(cli() + "train " + pipe("p2_rules.yaml") + " 2>&1", out), 2);
  EXPECT_NE(out.find("no trainable node in the pipeline (no node type there declares a trainer"), std::string::npos) << out;
  // A folder of synth images has no person groups (those are in the manifest).
  EXPECT_EQ(test::shell(cli() + "train " + pipe("p1_svm.yaml") + " --dataset " + dir_->str("data") +
                            " --split person --set \"data.group_regex=''\" 2>&1",
                        out),
            2);
  EXPECT_NE(out.find("--split person: " + dir_->str("data") + ": split by group needs a person/session for every image"),
            std::string::npos)
      << out;
  EXPECT_EQ(test::shell(cli() + "train " + pipe("p1_svm.yaml") + " --split sideways 2>&1", out), 2);
  EXPECT_NE(out.find("--split: 'sideways' is not one of person, seed, all"), std::string::npos) << out;
  // A model path that does not exist yet, run without training: the error says how to make one.
  EXPECT_EQ(test::shell(cli() + "run " + pipe("p1_svm.yaml") + " --set svm.model=" + dir_->str("none.model") + " --set data.path=" +
                            dir_->str("data/manifest.csv") + " 2>&1",
                        out),
            1);
  EXPECT_NE(out.find(dir_->str("none.model") + ": no such model file; train one with: gestureflow train"), std::string::npos)
      << out;
}

TEST(RealData, P1SvmAndTemplateOnSignLanguageDigitsPersonSplit) {
  if (test::shared_data().empty()) GTEST_SKIP() << "../shared/data is absent (a user's clone): real-data test skipped";
  test::TempDir d("p1_digits");
  const std::string ds = test::shared_data() + "/sign-language-digits/Dataset";
  std::string out;
  auto train = [&](const std::string& file, const std::string& extra) {
    const std::string rep = d.str(file + ".json");
    EXPECT_EQ(test::shell(std::string(GF_CLI) + " train " + GF_SOURCE_DIR + "/pipelines/" + file + ".yaml --dataset " + ds +
                              " --split person --out " + d.str(file + ".model") + " --report " + rep + " " + extra + " 2>&1",
                          out),
              0)
        << out;
    std::printf("%s", out.c_str());
    return read_json(rep);
  };
  // Measured 2026-12-14 on the 400 images of 69 held-out persons (classes 0-5, border: keep); floors = measured - 3:
  // SVM 95.0% (C = 2^9, gamma = 2^-3, cross-validated 96.9%), one template per class (i1) 75.8%.
  const auto svm = train("p1_svm", "");
  EXPECT_EQ(svm["test"]["images"], 400);
  EXPECT_GE(double(svm["test"]["accuracy"]), 0.950 - 0.03);
  EXPECT_LE(double(svm["seconds"]), 60.0) << "the full grid on ~840 images";
  const auto tmpl = train("p1_template", "");
  EXPECT_GE(double(tmpl["test"]["accuracy"]), 0.758 - 0.03);
  EXPECT_LT(double(tmpl["test"]["accuracy"]), double(svm["test"]["accuracy"])) << "the paper: template matching is lower";
}

TEST(RealData, MixRgbHsvSvmOnSignLanguageDigits1to5) {
  if (test::shared_data().empty()) GTEST_SKIP() << "../shared/data is absent (a user's clone): real-data test skipped";
  test::TempDir d("mix_digits");
  std::string out;
  auto train = [&](const std::string& tag, const std::string& extra) {
    EXPECT_EQ(test::shell(std::string(GF_CLI) + " train " + GF_SOURCE_DIR + "/pipelines/mix_rgbhsv_svm.yaml --dataset " +
                              test::shared_data() + "/sign-language-digits/Dataset --out " + d.str(tag + ".model") +
                              " --report " + d.str(tag + ".json") + " " + extra + " 2>&1",
                          out),
              0)
        << out;
    std::printf("%s", out.c_str());
    return read_json(d.str(tag + ".json"));
  };
  // Measured 2026-12-14 on the 335 images of 69 held-out persons (classes 1-5); floors = measured - 3 points.
  // P2's published skin thresholds lose most hands on these photos: 7.2%, 65.4% rejected (too_small 212, aspect 7).
  const auto faithful = train("faithful", "");
  EXPECT_EQ(faithful["test"]["images"], 335);
  EXPECT_GE(double(faithful["test"]["accuracy"]), 0.072 - 0.03);
  // Hue up to 40 degrees and saturation from 25 (as for P2): 93.4%, nothing rejected.
  const auto wide = train("wide", "--set skin.h_max=40 --set skin.s_min=25");
  EXPECT_GE(double(wide["test"]["accuracy"]), 0.934 - 0.03);
}
