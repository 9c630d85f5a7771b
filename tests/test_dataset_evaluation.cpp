#include "facade/dataset_evaluation.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/evaluation_report.h"
#include "facade/io.h"
#include "facade/synthetic_scene.h"
#include "test_support.h"

namespace facade {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 250, kHeight = 156;  // half the paper's frame: the whole chain in seconds

std::string slurp(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A dataset folder of \p count synthetic frames (seeds 201...), written with the library's writers, as
/// facade_synth lays it out; without \p labels no NAME_building.png, without \p calibrated a null calibration; with
/// \p real_frame_files also the files of a real frame: NAME_classes.png (building 11, clutter 21, the rest 7 or 23)
/// and NAME_disparity_truth.png (the exact disparity).
void writeSyntheticDataset(const fs::path& folder, int count, bool labels = true, bool calibrated = true,
                           bool real_frame_files = false)
{
  fs::create_directories(folder);
  std::vector<std::string> names;
  StereoCalibration calibration;
  for (int i = 0; i < count; ++i) {
    SyntheticSceneGenerator::Options o;
    o.width = kWidth;
    o.height = kHeight;
    o.seed = 201 + static_cast<unsigned>(i);
    const SyntheticScene s = SyntheticSceneGenerator(o).generate();
    calibration = s.calibration;
    const std::string name = "f" + std::to_string(i);
    const std::string prefix = (folder / name).string();
    writePng(prefix + "_image.png", s.left);
    writeDisparity(prefix + "_disparity.png", s.disparity);
    if (labels)
      writePng(prefix + "_building.png", s.building);
    writePng(prefix + "_facades.png", s.facade_ids);
    if (real_frame_files) {
      cv::Mat classes(s.building.size(), CV_8UC1, cv::Scalar(7));
      classes.setTo(23, ~(s.disparity_exact == s.disparity_exact));  // NaN exact disparity: sky
      classes.setTo(21, s.clutter);
      classes.setTo(11, s.building);
      writePng(prefix + "_classes.png", classes);
      writeDisparity(prefix + "_disparity_truth.png", s.disparity_exact, {256.0, 0});
    }
    nlohmann::json facades = nlohmann::json::array();
    for (const SyntheticFacade& f : s.facades) {
      const Eigen::Vector3d& c = f.disparity_plane.coefficients();
      facades.push_back({{"id", f.id}, {"disparity_plane", {c[0], c[1], c[2]}}});
    }
    writeTextFile(prefix + "_truth.json", nlohmann::json{{"format", "facade-truth/1"}, {"facades", facades}}.dump());
    names.push_back(name);
  }
  writeDatasetJson(folder.string(), DisparityEncoding{},
                   calibrated ? std::optional<StereoCalibration>(calibration) : std::nullopt, names, false,
                   real_frame_files ? std::optional<double>(256.0) : std::nullopt);
}

DatasetEvaluationOptions smallOptions()
{
  DatasetEvaluationOptions o;
  o.folds = 2;
  o.presets = {"default", "paper"};
  o.training.working_width_px = kWidth;
  o.training.weak_count = 8;
  o.training.samples_per_frame = 150;
  return o;
}

/// One 4-frame dataset and its 2-fold evaluation, made once for the cases below.
class DatasetEvaluationTest : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    dir_ = new test::TempDir();
    writeSyntheticDataset(dir_->path() / "set", 4);
    evaluation_ = new DatasetEvaluation(crossValidate(Dataset::load(dir_->file("set")), smallOptions()));
  }
  static void TearDownTestSuite()
  {
    delete evaluation_;
    delete dir_;
  }
  static test::TempDir* dir_;
  static DatasetEvaluation* evaluation_;
};
test::TempDir* DatasetEvaluationTest::dir_ = nullptr;
DatasetEvaluation* DatasetEvaluationTest::evaluation_ = nullptr;

TEST(DatasetEvaluation, FoldsAreContiguousBlocksOfNearlyEqualSize)
{
  for (const std::size_t n : {6u, 7u, 20u, 101u})
    for (const int k : {2, 3, 6}) {
      std::vector<int> sizes(k, 0);
      int previous = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const int fold = foldOf(i, n, k);
        ASSERT_GE(fold, previous);
        ASSERT_LT(fold, k);
        previous = fold;
        ++sizes[fold];
      }
      EXPECT_LE(*std::max_element(sizes.begin(), sizes.end()) - *std::min_element(sizes.begin(), sizes.end()), 1);
    }
}

TEST_F(DatasetEvaluationTest, EveryFrameIsTestedOnceByAClassifierThatDidNotSeeIt)
{
  const DatasetEvaluation& e = *evaluation_;
  EXPECT_EQ(e.folds, 2);
  EXPECT_TRUE(e.metric);
  ASSERT_EQ(e.methods, (std::vector<std::string>{"default", "paper", "pcl-omps", "pcl-sac"}));
  ASSERT_EQ(e.frames.size(), 4u);
  ASSERT_EQ(e.training.size(), 2u);
  for (const BmaTrainingStats& t : e.training)
    EXPECT_EQ(t.frames, 2);  // the other fold's two frames
  for (std::size_t i = 0; i < e.frames.size(); ++i) {
    EXPECT_EQ(e.frames[i].name, "f" + std::to_string(i));
    EXPECT_EQ(e.frames[i].fold, static_cast<int>(i) / 2);
    ASSERT_TRUE(e.frames[i].classifier.has_value());
    EXPECT_EQ(e.frames[i].classifier->total(), kWidth * kHeight);
    ASSERT_EQ(e.frames[i].methods.size(), 4u);
    for (std::size_t m = 0; m < 4; ++m) {
      const MethodFrameScore& s = e.frames[i].methods[m];
      EXPECT_EQ(s.mask.has_value(), m < 2) << e.methods[m];  // only the presets make a building mask
      ASSERT_TRUE(s.fitted.has_value());
      ASSERT_TRUE(s.exact.has_value());
      EXPECT_FALSE(s.exact->facades.empty());
    }
  }
  // The totals are the frames' sums.
  ConfusionMatrix classifier;
  for (const FrameScore& f : e.frames)
    classifier += *f.classifier;
  EXPECT_EQ(e.classifier->tp, classifier.tp);
  EXPECT_EQ(e.classifier->total(), 4 * kWidth * kHeight);
  for (std::size_t m = 0; m < e.methods.size(); ++m) {
    std::size_t facades = 0;
    long long pixels = 0, planes = 0;
    for (const FrameScore& f : e.frames) {
      facades += f.methods[m].exact->facades.size();
      pixels += f.methods[m].exact->angle_pixels;
      planes += f.methods[m].planes;
    }
    EXPECT_EQ(e.totals[m].exact->facades.size(), facades);
    EXPECT_EQ(e.totals[m].exact->angle_pixels, pixels);
    EXPECT_EQ(e.totals[m].planes, planes);
  }
  // The classifier separates the classes on frames it never saw, and the `default` chain finds facades.
  EXPECT_GT(e.roc->auc(), 0.8);
  EXPECT_GT(e.totals[e.methodIndex("default")].exact->detectionRate(), 0.5);
  EXPECT_THROW(e.methodIndex("none"), InputError);
}

TEST_F(DatasetEvaluationTest, ParallelJobsGiveTheSameScores)
{
  DatasetEvaluationOptions o = smallOptions();
  o.jobs = 2;
  o.baselines = false;
  o.presets = {"default"};
  const Dataset dataset = Dataset::load(dir_->file("set"));
  const DatasetEvaluation parallel = crossValidate(dataset, o);
  o.jobs = 1;
  const DatasetEvaluation serial = crossValidate(dataset, o);
  ASSERT_EQ(parallel.frames.size(), serial.frames.size());
  for (std::size_t i = 0; i < serial.frames.size(); ++i) {
    EXPECT_EQ(parallel.frames[i].classifier->tp, serial.frames[i].classifier->tp);
    EXPECT_EQ(parallel.frames[i].classifier->fp, serial.frames[i].classifier->fp);
    EXPECT_EQ(parallel.frames[i].methods[0].mask->tp, serial.frames[i].methods[0].mask->tp);
    EXPECT_EQ(parallel.frames[i].methods[0].exact->angle_sum_deg, serial.frames[i].methods[0].exact->angle_sum_deg);
  }
  // The `default` preset scores the same as in the four-method run: each method is independent of the others.
  EXPECT_EQ(serial.totals[0].mask->tp, evaluation_->totals[evaluation_->methodIndex("default")].mask->tp);
}

TEST_F(DatasetEvaluationTest, ReportFolderHasEveryFileAndGoesOnlyIntoAnEmptyFolder)
{
  const fs::path out = dir_->path() / "report";
  const std::vector<std::string> warnings = writeEvaluationReport(*evaluation_, out.string());
  for (const char* file : {"report.md", "metrics.json", "frames.csv", "plots.gp", "roc.dat", "angles.dat",
                           "segments_largest.dat", "segments_best.dat"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  const bool gnuplot = test::runCommand("gnuplot --version") == 0;
  for (const char* png : {"roc.png", "angles.png", "segments_largest.png", "segments_best.png"})
    EXPECT_EQ(fs::exists(out / png), gnuplot) << png;
  EXPECT_EQ(warnings.empty(), gnuplot);

  const std::string md = slurp(out / "report.md");
  for (const char* heading :
       {"Tables 1 and 3", "Table 4", "Fig. 8", "Fig. 10", "2-fold cross-validation", "| pcl-sac |", "| default |",
        "mid-level MRF, paper", "exact truth planes", "fitted (RANSAC) truth planes"})
    EXPECT_NE(md.find(heading), std::string::npos) << heading;
  const nlohmann::json metrics = nlohmann::json::parse(slurp(out / "metrics.json"));
  EXPECT_EQ(metrics["format"], "facade-eval/1");
  EXPECT_EQ(metrics["frames"], 4);
  EXPECT_EQ(metrics["classifier"]["tp"], evaluation_->classifier->tp);
  EXPECT_EQ(metrics["results"]["default"]["exact"]["facades"], evaluation_->totals[0].exact->facades.size());
  std::istringstream csv(slurp(out / "frames.csv"));
  int rows = 0;
  for (std::string line; std::getline(csv, line);)
    ++rows;
  EXPECT_EQ(rows, 1 + 4 * 4);

  // Only into a new or empty folder: one that holds anything, an earlier report too, is refused and stays as it was
  // (facade_eval replaces a report as an output set).
  EXPECT_THROW(writeEvaluationReport(*evaluation_, out.string(), {false, "gnuplot"}), IoError);
  EXPECT_TRUE(fs::exists(out / "report.md"));
  const fs::path other = dir_->path() / "notes";
  fs::create_directories(other);
  writeTextFile((other / "mine.txt").string(), "keep");
  EXPECT_THROW(writeEvaluationReport(*evaluation_, other.string()), IoError);
  EXPECT_EQ(slurp(other / "mine.txt"), "keep");
  const fs::path empty = dir_->path() / "empty";
  fs::create_directories(empty);
  EXPECT_NO_THROW(writeEvaluationReport(*evaluation_, empty.string(), {false, "gnuplot"}));
  EXPECT_TRUE(fs::exists(empty / "metrics.json"));

  // Without gnuplot the report is whole and says how to draw the plots.
  const std::vector<std::string> missing =
      writeEvaluationReport(*evaluation_, (dir_->path() / "r2").string(), {true, "/nonexistent/gnuplot"});
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_NE(missing[0].find("plots.gp"), std::string::npos) << missing[0];
  EXPECT_TRUE(fs::exists(dir_->path() / "r2" / "report.md"));
  // The plotting program runs without a shell: a name with shell syntax is only a name, and a program that fails
  // leaves its log.
  const fs::path marker = dir_->path() / "shell-ran";
  const std::vector<std::string> literal =
      writeEvaluationReport(*evaluation_, (dir_->path() / "r3").string(), {true, "true; touch " + marker.string()});
  ASSERT_EQ(literal.size(), 1u);
  EXPECT_NE(literal[0].find("not found"), std::string::npos) << literal[0];
  EXPECT_FALSE(fs::exists(marker));
  const std::vector<std::string> failed =
      writeEvaluationReport(*evaluation_, (dir_->path() / "r4").string(), {true, "false"});
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_NE(failed[0].find("exit 1"), std::string::npos) << failed[0];
  EXPECT_TRUE(fs::exists(dir_->path() / "r4" / "gnuplot.log"));
}

TEST(DatasetEvaluation, AGivenModelScoresUnlabelledUncalibratedFramesInUvdWithoutPixelScoresOrBaselines)
{
  const test::TempDir dir;
  writeSyntheticDataset(dir.path() / "train", 2);
  writeSyntheticDataset(dir.path() / "test", 2, /*labels=*/false, /*calibrated=*/false);
  const Dataset train = Dataset::load(dir.file("train"));
  std::vector<BmaTrainingFrame> frames;
  for (std::size_t i = 0; i < train.frames.size(); ++i) {
    const DatasetFrame f = train.readFrame(i);
    frames.push_back({f.image, f.disparity_px, f.building, f.name, std::nullopt});
  }
  const DatasetEvaluationOptions o = smallOptions();  // baselines asked for, but they need a calibration
  const BmaClassifier classifier = BmaClassifier::train(frames, o.training);
  const DatasetEvaluation e = evaluateWithModel(Dataset::load(dir.file("test")), classifier, "in-test", o);
  EXPECT_EQ(e.methods, (std::vector<std::string>{"default", "paper"}));
  EXPECT_FALSE(e.metric);
  EXPECT_FALSE(e.totals[0].exact->metric);
  EXPECT_DOUBLE_EQ(e.totals[0].exact->meanAngleDeg(), e.totals[0].exact->meanAngleDeg(true));
  EXPECT_EQ(e.folds, 0);
  EXPECT_EQ(e.model, "in-test");
  EXPECT_FALSE(e.classifier.has_value());
  EXPECT_FALSE(e.totals[0].mask.has_value());
  ASSERT_TRUE(e.totals[0].exact.has_value());
  EXPECT_FALSE(e.notes.empty());
  for (const FrameScore& f : e.frames)
    EXPECT_EQ(f.fold, -1);
  const std::string md = reportMarkdown(e);
  EXPECT_NE(md.find("the given model `in-test`"), std::string::npos);
  EXPECT_NE(md.find("PCL baselines not run"), std::string::npos);
  EXPECT_NE(md.find("Not scored: no frame has building labels"), std::string::npos);
  // Cross-validation needs the labels.
  EXPECT_THROW(crossValidate(Dataset::load(dir.file("test")), o), InputError);
}

TEST(DatasetEvaluation, RealFrameFilesGiveClassTablesAndTruthDisparityResiduals)
{
  const test::TempDir dir;
  writeSyntheticDataset(dir.path() / "set", 4, true, true, /*real_frame_files=*/true);
  // An image-only set that every fold also trains on: its frames have no disparity.
  writeSyntheticDataset(dir.path() / "images", 2);
  writeTextFile(dir.file("images/dataset.json"), R"({"format": "facade-dataset/1", "disparity_scale": 16,
    "invalid_value": 0, "calibration": null, "appearance_only": true, "frames": ["f0", "f1"]})");
  DatasetEvaluationOptions o = smallOptions();
  o.presets = {"default"};
  o.baselines = false;
  o.extra_training = {dir.file("images")};
  const DatasetEvaluation e = crossValidate(Dataset::load(dir.file("set")), o);
  ASSERT_EQ(e.training.size(), 2u);
  EXPECT_EQ(e.training[0].frames, 2 + 2);  // the other fold's two frames and the two images
  ASSERT_TRUE(e.classifier_classes.has_value());
  const MethodTotals& t = e.totals[0];
  ASSERT_TRUE(t.classes.has_value());
  ASSERT_TRUE(t.truth_disparity.has_value());
  EXPECT_EQ(t.classes->pixelsOf({7, 11, 21, 23}), 4LL * kWidth * kHeight);
  // Facade labels land mostly on the building class; the truth is the exact disparity, so the labelled building
  // pixels sit on their planes.
  EXPECT_GT(t.classes->facade_labelled[11], 0.5 * t.classes->pixels[11]);
  EXPECT_LT(t.classes->facadeLabelledOf({7, 21}), 0.1 * t.classes->pixelsOf({7, 21}));
  EXPECT_GT(t.truth_disparity->labelledShare(), 0.5);
  EXPECT_LT(t.truth_disparity->quantilePx(0.5), 0.5);
  ASSERT_TRUE(t.truth_disparity->hasBreakdown());
  EXPECT_EQ(t.truth_disparity->labelled + t.truth_disparity->unlabelled_without_disparity +
                t.truth_disparity->unlabelled_outside_mask + t.truth_disparity->unlabelled_in_mask,
            t.truth_disparity->pixels);
  EXPECT_EQ(t.truth_disparity->pixels, [&] {
    long long n = 0;
    for (const FrameScore& f : e.frames)
      n += f.methods[0].truth_disparity->pixels;
    return n;
  }());
  writeEvaluationReport(e, dir.file("report"), {});
  const std::string md = slurp(dir.path() / "report" / "report.md");
  EXPECT_NE(md.find("## Real frames"), std::string::npos);
  EXPECT_NE(md.find("| sky | 23 |"), std::string::npos);
  const auto metrics = nlohmann::json::parse(slurp(dir.path() / "report" / "metrics.json"));
  EXPECT_TRUE(metrics["results"]["default"]["truth_disparity"].is_object());
  EXPECT_TRUE(metrics["results"]["default"]["truth_disparity"]["unlabelled_outside_mask"].is_number());
  EXPECT_NE(md.find("| method | building px with truth | labelled | no disparity |"), std::string::npos);
  // The labelled clutter split by whether the input had a disparity there: a part of the labelled pixels.
  for (std::size_t id = 0; id < 256; ++id)
    EXPECT_LE(t.classes->facade_labelled_without_disparity[id], t.classes->facade_labelled[id]) << id;
  EXPECT_NE(md.find("The clutter given a facade label, pooled, by how"), std::string::npos);
  EXPECT_TRUE(metrics["results"]["default"]["classes"][0]["facade_labelled_without_disparity"].is_number());
  EXPECT_TRUE(metrics["results"]["default"]["classes"][0]["facade_labelled_off_truth_3px"].is_number());
  for (std::size_t id = 0; id < 256; ++id)
    EXPECT_LE(t.classes->facade_labelled_off_truth[1][id], t.classes->facade_labelled_off_truth[0][id]) << id;
  EXPECT_EQ(metrics["extra_training"].size(), 1u);
  // An extra training set that is not a dataset: named.
  o.extra_training = {dir.file("none")};
  EXPECT_THROW(crossValidate(Dataset::load(dir.file("set")), o), IoError);
}

TEST(DatasetEvaluation, TruthProbabilityScoresTheSegmentationAloneUnderEachSpec)
{
  const test::TempDir dir;
  writeSyntheticDataset(dir.path() / "set", 2);
  DatasetEvaluationOptions o = smallOptions();
  o.presets = {"default", "default{merge_coplanar=0;max_facade_tilt_deg=90}"};
  o.baselines = false;
  const DatasetEvaluation e = evaluateWithTruthProbability(Dataset::load(dir.file("set")), o);
  EXPECT_EQ(e.model, kTruthProbabilityModel);
  ASSERT_TRUE(e.classifier.has_value());
  EXPECT_EQ(e.classifier->fScore(), 1.0);  // the "classifier" is the truth
  ASSERT_EQ(e.methods, o.presets);         // each spec is a method named by its text
  for (const MethodTotals& t : e.totals) {
    ASSERT_TRUE(t.mask.has_value());
    EXPECT_GT(t.mask->fScore(), 0.97);  // the mid level keeps what P = truth says
    ASSERT_TRUE(t.fitted.has_value());
    EXPECT_GT(t.fitted->detectionRate(), 0.8);
  }
  writeEvaluationReport(e, dir.file("report"), {});
  EXPECT_NE(slurp(dir.path() / "report" / "report.md").find("default{merge_coplanar=0;max_facade_tilt_deg=90}"),
            std::string::npos);
  o.presets = {"default{nothing=1}"};
  EXPECT_THROW(evaluateWithTruthProbability(Dataset::load(dir.file("set")), o), InputError);
}

TEST(DatasetEvaluation, RefusesMoreFoldsThanFramesAndBadOptions)
{
  const test::TempDir dir;
  writeSyntheticDataset(dir.path() / "set", 3);
  DatasetEvaluationOptions o = smallOptions();
  o.folds = 6;
  try {
    crossValidate(Dataset::load(dir.file("set")), o);
    ADD_FAILURE() << "6 folds of 3 frames were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3 frames cannot make 6 folds"), std::string::npos) << e.what();
  }
  for (const auto& change : std::vector<std::function<void(DatasetEvaluationOptions&)>>{
           [](DatasetEvaluationOptions& x) { x.folds = 1; }, [](DatasetEvaluationOptions& x) { x.presets = {"fast"}; },
           [](DatasetEvaluationOptions& x) { x.jobs = 0; },
           [](DatasetEvaluationOptions& x) { x.facade.min_coverage = 0.0; },
           [](DatasetEvaluationOptions& x) { x.probability_threshold = 1.0; },
           [](DatasetEvaluationOptions& x) { x.training.weak_count = 0; }}) {
    DatasetEvaluationOptions bad = smallOptions();
    change(bad);
    EXPECT_THROW(bad.validate(), InputError);
  }
  // A truth file without a plane for a facade id present in the map: named when the frame is read.
  writeTextFile(dir.file("set/f0_truth.json"), R"({"format": "facade-truth/1", "facades": []})");
  try {
    Dataset::load(dir.file("set")).readFrame(0);
    ADD_FAILURE() << "a truth file without planes was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f0_truth.json"), std::string::npos) << e.what();
  }
  writeTextFile(dir.file("set/f0_truth.json"), R"({"format": "facade-truth/1", "facades": [{"id": 1}]})");
  EXPECT_THROW(Dataset::load(dir.file("set")).readFrame(0), InputError);
}

}  // namespace
}  // namespace facade
