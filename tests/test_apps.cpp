// The command-line apps as a user runs them: outputs, exit codes (0 ok, 1 usage, 2 input, 3 processing), one clear
// error line, and no partial output on failure.

#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "facade/io.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using facade::test::appPath;
using facade::test::runCommand;
using facade::test::TempDir;

const char* kCalib = "412.6,0.14,255.9,155.8";

std::string slurp(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// One synthetic frame, made once per test binary by facade_synth itself.
class Apps : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    data_ = new TempDir();
    std::string output;
    ASSERT_EQ(runCommand(appPath("facade_synth") + " --out " + data_->file("set") + " --count 1 --seed 7 --probability",
                         &output),
              0)
        << output;
  }
  static void TearDownTestSuite()
  {
    delete data_;
    data_ = nullptr;
  }
  static std::string frame(const std::string& what) { return data_->file("set/synth_0007_" + what + ".png"); }

  int planes(const std::string& args, const std::string& out, std::string* output = nullptr)
  {
    return runCommand(appPath("facade_planes") + " " + args + " --out " + out, output);
  }
  int detect(const std::string& args, const std::string& out, std::string* output = nullptr)
  {
    return runCommand(appPath("facade_detect") + " " + args + " --out " + out, output);
  }

  static TempDir* data_;
  TempDir work_;
};
TempDir* Apps::data_ = nullptr;

TEST_F(Apps, SynthWritesTheDatasetFolder)
{
  for (const char* file :
       {"dataset.json", "synth_0007_image.png", "synth_0007_right.png", "synth_0007_disparity.png",
        "synth_0007_building.png", "synth_0007_facades.png", "synth_0007_truth.json", "synth_0007_probability.png"})
    EXPECT_TRUE(fs::exists(data_->path() / "set" / file)) << file;
  EXPECT_NE(slurp(data_->path() / "set" / "dataset.json").find("\"facade-dataset/1\""), std::string::npos);
  std::string output;
  EXPECT_EQ(runCommand(appPath("facade_synth") + " --out " + work_.file("x") + " --count 0", &output), 1) << output;
}

TEST_F(Apps, PlanesWritesEveryOutputAndIsDeterministic)
{
  const std::string args = "--disparity " + frame("disparity") + " --calib " + kCalib + " --seed 3";
  std::string output;
  ASSERT_EQ(planes(args, work_.file("a"), &output), 0) << output;
  for (const char* file : {"planes.json", "timing.json", "cloud.pcd", "cloud_metric.pcd"})
    EXPECT_TRUE(fs::exists(work_.path() / "a" / file)) << file;
  const auto document = facade::readPlanesJson(work_.file("a/planes.json"));
  EXPECT_EQ(document.width, 500);
  EXPECT_EQ(document.preset, "default");
  EXPECT_EQ(document.seed, 3u);
  ASSERT_TRUE(document.calibration.has_value());
  ASSERT_FALSE(document.planes.empty());
  EXPECT_TRUE(document.planes.front().metric.has_value());
  const auto cloud = facade::readPcdXYZ(work_.file("a/cloud.pcd"));
  EXPECT_EQ(cloud.width, 500u);
  EXPECT_EQ(cloud.height, 312u);
  // Same input and seed: byte-identical planes.json (timings live in timing.json).
  ASSERT_EQ(planes(args, work_.file("b")), 0);
  EXPECT_EQ(slurp(work_.path() / "a" / "planes.json"), slurp(work_.path() / "b" / "planes.json"));
}

TEST_F(Apps, PlanesFromAStereoPairAndPaperPreset)
{
  std::string output;
  ASSERT_EQ(
      planes("--image " + frame("image") + " --right " + frame("right") + " --preset paper", work_.file("p"), &output),
      0)
      << output;
  const auto document = facade::readPlanesJson(work_.file("p/planes.json"));
  EXPECT_EQ(document.preset, "paper");
  EXPECT_FALSE(document.calibration.has_value());
  EXPECT_FALSE(fs::exists(work_.path() / "p" / "cloud_metric.pcd"));
  EXPECT_NE(slurp(work_.path() / "p" / "timing.json").find("\"stereo\""), std::string::npos);
}

TEST_F(Apps, HelpAndUsageErrors)
{
  std::string output;
  EXPECT_EQ(runCommand(appPath("facade_planes") + " --help", &output), 0);
  EXPECT_NE(output.find("usage: facade_planes"), std::string::npos);
  EXPECT_EQ(runCommand(appPath("facade_planes") + " --disparity " + frame("disparity"), &output), 1);  // no --out
  EXPECT_EQ(planes("--disparity " + frame("disparity") + " --preset tuned", work_.file("o"), &output), 1);
  EXPECT_EQ(planes("--image " + frame("image"), work_.file("o"), &output), 1);  // neither disparity nor right
  for (const char* bad : {"1,2,3", "a,b,c,d", "412,0,1,1", "1,2,3,4,5"}) {
    EXPECT_EQ(planes("--disparity " + frame("disparity") + " --calib " + bad, work_.file("o"), &output), 1) << bad;
    EXPECT_NE(output.find("--calib"), std::string::npos) << output;
  }
  EXPECT_FALSE(fs::exists(work_.path() / "o" / "planes.json"));
  for (const char* app : {"facade_train", "facade_classify", "facade_convert"}) {
    EXPECT_EQ(runCommand(appPath(app) + " --help", &output), 0) << app;
    EXPECT_NE(output.find(std::string("usage: ") + app), std::string::npos) << output;
    EXPECT_EQ(runCommand(appPath(app), &output), 1) << app;  // required flags missing
  }
  EXPECT_EQ(
      runCommand(appPath("facade_convert") + " --kitti " + work_.file("none") + " --out " + work_.file("k"), &output),
      2);
  EXPECT_NE(output.find("none"), std::string::npos) << output;
}

TEST_F(Apps, BadInputFilesExitTwoAndWriteNothing)
{
  // Missing, truncated, 3-channel, and a left image of another size than the disparity.
  const std::string truncated = work_.file("truncated.png");
  const std::string bytes = slurp(frame("disparity"));
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const std::string colour = work_.file("colour.png");
  cv::imwrite(colour, cv::Mat(312, 500, CV_8UC3, cv::Scalar(10, 20, 30)));
  const std::string small = work_.file("small.png");
  cv::imwrite(small, cv::Mat(100, 100, CV_8UC1, cv::Scalar(7)));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--disparity " + work_.file("missing.png"), "missing.png"},
      {"--disparity " + truncated, "truncated.png"},
      {"--disparity " + colour, "colour.png"},
      {"--disparity " + frame("disparity") + " --image " + small, "small.png"},
      {"--image " + frame("image") + " --right " + small, "small.png"}};
  for (const auto& [args, named] : cases) {
    std::string output;
    const fs::path out = work_.path() / ("out-" + std::to_string(&args - &cases[0].first));
    EXPECT_EQ(planes(args, out.string(), &output), 2) << args << "\n" << output;
    EXPECT_NE(output.find(named), std::string::npos) << "the error should name " << named << ": " << output;
    EXPECT_FALSE(fs::exists(out / "planes.json")) << args;
  }
}

TEST_F(Apps, AllInvalidDisparityGivesAValidEmptyResult)
{
  const std::string invalid = work_.file("invalid.png");
  cv::imwrite(invalid, cv::Mat(312, 500, CV_16UC1, cv::Scalar(0)));
  std::string output;
  ASSERT_EQ(planes("--disparity " + invalid, work_.file("e"), &output), 0) << output;
  EXPECT_TRUE(facade::readPlanesJson(work_.file("e/planes.json")).planes.empty());
}

TEST_F(Apps, DetectWritesEveryOutputAndIsDeterministic)
{
  const std::string args = "--image " + frame("image") + " --disparity " + frame("disparity") + " --probability " +
                           frame("probability") + " --calib " + kCalib;
  std::string output;
  ASSERT_EQ(detect(args, work_.file("a"), &output), 0) << output;
  for (const char* file : {"building.png", "facades.png", "probability.png", "planes.json", "timing.json",
                           "overlay.png", "cloud.pcd", "cloud_metric.pcd"})
    EXPECT_TRUE(fs::exists(work_.path() / "a" / file)) << file;
  const auto document = facade::readPlanesJson(work_.file("a/planes.json"));
  ASSERT_FALSE(document.planes.empty());
  const cv::Mat facades = facade::readLabelMap(work_.file("a/facades.png"));
  for (const auto& plane : document.planes) {
    ASSERT_TRUE(plane.pixels.has_value());
    EXPECT_EQ(*plane.pixels, cv::countNonZero(facades == plane.id)) << "facade " << plane.id;
    EXPECT_TRUE(plane.metric.has_value());
  }
  const cv::Mat building = facade::readMask(work_.file("a/building.png"));
  EXPECT_EQ(cv::countNonZero((facades > 0) & (building == 0)), 0);  // default: planes only on the building
  EXPECT_EQ(cv::imread(work_.file("a/overlay.png"), cv::IMREAD_UNCHANGED).channels(), 3);
  ASSERT_EQ(detect(args, work_.file("b")), 0);
  EXPECT_EQ(slurp(work_.path() / "a" / "planes.json"), slurp(work_.path() / "b" / "planes.json"));
  EXPECT_EQ(slurp(work_.path() / "a" / "facades.png"), slurp(work_.path() / "b" / "facades.png"));
  // The paper preset from the stereo pair, uncalibrated.
  ASSERT_EQ(detect("--image " + frame("image") + " --right " + frame("right") + " --probability " +
                       frame("probability") + " --preset paper",
                   work_.file("p"), &output),
            0)
      << output;
  EXPECT_FALSE(fs::exists(work_.path() / "p" / "cloud_metric.pcd"));
  EXPECT_EQ(facade::readPlanesJson(work_.file("p/planes.json")).preset, "paper");
}

TEST_F(Apps, DetectRefusesBadProbabilityMaps)
{
  const std::string base = "--image " + frame("image") + " --disparity " + frame("disparity");
  std::string output;
  EXPECT_EQ(detect(base + " --model m.yml --probability " + frame("probability"), work_.file("o"), &output), 1);
  EXPECT_NE(output.find("--probability"), std::string::npos) << output;
  EXPECT_EQ(detect(base + " --model " + work_.file("missing.yml"), work_.file("o"), &output), 2);
  EXPECT_NE(output.find("missing.yml"), std::string::npos) << output;
  const std::string not_a_model = work_.file("not_a_model.yml");
  std::ofstream(not_a_model) << "%YAML:1.0\n---\nformat: other\n";
  EXPECT_EQ(detect(base + " --model " + not_a_model, work_.file("o"), &output), 2);
  EXPECT_NE(output.find("not_a_model.yml"), std::string::npos) << output;
  const std::string small = work_.file("small.png");
  cv::imwrite(small, cv::Mat(100, 100, CV_8UC1, cv::Scalar(200)));
  const std::string colour = work_.file("colour.png");
  cv::imwrite(colour, cv::Mat(312, 500, CV_8UC3, cv::Scalar(10, 20, 30)));
  for (const auto& bad : {small, colour, work_.file("missing.png")}) {
    EXPECT_EQ(detect(base + " --probability " + bad, work_.file("o"), &output), 2) << bad << "\n" << output;
    EXPECT_NE(output.find(fs::path(bad).filename().string()), std::string::npos) << output;
  }
  EXPECT_FALSE(fs::exists(work_.path() / "o" / "planes.json"));
  // All background: a valid result with no facades.
  const std::string zero = work_.file("zero.png");
  cv::imwrite(zero, cv::Mat(312, 500, CV_8UC1, cv::Scalar(0)));
  ASSERT_EQ(detect(base + " --probability " + zero, work_.file("z"), &output), 0) << output;
  EXPECT_TRUE(facade::readPlanesJson(work_.file("z/planes.json")).planes.empty());
  EXPECT_EQ(cv::countNonZero(facade::readLabelMap(work_.file("z/facades.png"))), 0);
}

TEST_F(Apps, TrainClassifyAndDetectWithTheModel)
{
  // A small model from the one-frame dataset, then the same frame through facade_classify and facade_detect.
  const std::string model = work_.file("model.yml");
  std::string output;
  ASSERT_EQ(runCommand(appPath("facade_train") + " --dataset " + data_->file("set") + " --out " + model +
                           " --weak-count 5 --samples-per-frame 300",
                       &output),
            0)
      << output;
  EXPECT_NE(output.find("features used"), std::string::npos) << output;
  ASSERT_EQ(runCommand(appPath("facade_classify") + " --image " + frame("image") + " --disparity " +
                           frame("disparity") + " --model " + model + " --levels --out " + work_.file("c"),
                       &output),
            0)
      << output;
  const cv::Mat p = facade::readProbabilityMap(work_.file("c/probability.png"));
  ASSERT_EQ(p.size(), cv::Size(500, 312));
  const cv::Mat truth = facade::readMask(frame("building"));
  EXPECT_GT(cv::mean(p, truth)[0], cv::mean(p, truth == 0)[0] + 0.2);
  EXPECT_TRUE(fs::exists(work_.path() / "c" / "intensity_level1.png"));
  EXPECT_TRUE(fs::exists(work_.path() / "c" / "disparity_level6.png"));
  EXPECT_TRUE(fs::exists(work_.path() / "c" / "timing.json"));

  ASSERT_EQ(detect("--image " + frame("image") + " --disparity " + frame("disparity") + " --model " + model,
                   work_.file("d"), &output),
            0)
      << output;
  EXPECT_EQ(slurp(work_.path() / "d" / "probability.png"), slurp(work_.path() / "c" / "probability.png"));
  EXPECT_NE(slurp(work_.path() / "d" / "timing.json").find("\"classify\""), std::string::npos);

  // A model with colour features reads the image in colour (here a gray image, replicated).
  ASSERT_EQ(runCommand(appPath("facade_train") + " --dataset " + data_->file("set") + " --out " +
                           work_.file("colour.yml") + " --color --weak-count 3 --samples-per-frame 200",
                       &output),
            0)
      << output;
  ASSERT_EQ(runCommand(appPath("facade_classify") + " --image " + frame("image") + " --disparity " +
                           frame("disparity") + " --model " + work_.file("colour.yml") + " --out " + work_.file("cc"),
                       &output),
            0)
      << output;

  // Without --model or --probability, facade_detect runs the shipped model.
  ASSERT_EQ(detect("--image " + frame("image") + " --disparity " + frame("disparity"), work_.file("s"), &output), 0)
      << output;
  EXPECT_TRUE(fs::exists(work_.path() / "s" / "probability.png"));

  // Bad input: no dataset, a dataset without labels, no model.
  EXPECT_EQ(runCommand(appPath("facade_train") + " --dataset " + work_.file("none") + " --out " + model, &output), 2);
  fs::create_directories(work_.path() / "unlabelled");
  fs::copy_file(data_->path() / "set" / "dataset.json", work_.path() / "unlabelled" / "dataset.json");
  for (const char* file : {"image", "disparity"})
    fs::copy_file(data_->path() / "set" / ("synth_0007_" + std::string(file) + ".png"),
                  work_.path() / "unlabelled" / ("synth_0007_" + std::string(file) + ".png"));
  EXPECT_EQ(runCommand(appPath("facade_train") + " --dataset " + work_.file("unlabelled") + " --out " + model, &output),
            2);
  EXPECT_NE(output.find("synth_0007_building.png"), std::string::npos) << output;
  EXPECT_EQ(runCommand(appPath("facade_classify") + " --image " + frame("image") + " --disparity " +
                           frame("disparity") + " --model " + work_.file("none.yml") + " --out " + work_.file("e"),
                       &output),
            2);
  EXPECT_FALSE(fs::exists(work_.path() / "e" / "probability.png"));
}

TEST_F(Apps, EvalWritesAReadableReportAndRefusesBadDatasets)
{
  // Three small frames, 3-fold cross-validation with a quick classifier, one preset, the PCL baselines.
  const std::string set = work_.file("eval_set");
  std::string output;
  ASSERT_EQ(runCommand(appPath("facade_synth") + " --out " + set + " --count 3 --seed 31 --width 250 --height 156",
                       &output),
            0)
      << output;
  const std::string eval = appPath("facade_eval") + " --dataset " + set +
                           " --weak-count 4 --samples-per-frame 100 --working-width 250 --presets default --jobs 2";
  ASSERT_EQ(runCommand(eval + " --folds 3 --out " + work_.file("report"), &output), 0) << output;
  EXPECT_NE(output.find("frames 3/3"), std::string::npos) << output;
  EXPECT_NE(output.find("pcl-omps"), std::string::npos) << output;
  for (const char* file : {"report.md", "metrics.json", "frames.csv", "roc.png", "angles.png"})
    EXPECT_TRUE(fs::exists(work_.path() / "report" / file)) << file << "\n" << output;
  EXPECT_NE(slurp(work_.path() / "report" / "report.md").find("3-fold cross-validation"), std::string::npos);
  // A given model instead of folds.
  ASSERT_EQ(runCommand(appPath("facade_eval") + " --dataset " + set + " --model " +
                           std::string(FACADE_SOURCE_DIR) + "/data/bma_default.yml --no-baselines --no-plots --out " +
                           work_.file("report_model"),
                       &output),
            0)
      << output;
  EXPECT_NE(slurp(work_.path() / "report_model" / "report.md").find("bma_default.yml"), std::string::npos);

  // Bad datasets: exit 2, the problem named, no report folder.
  const auto refused = [&](const std::string& dataset, const std::string& args, const std::string& named) {
    const std::string out = work_.file("refused");
    EXPECT_EQ(runCommand(appPath("facade_eval") + " --dataset " + dataset + " " + args + " --out " + out, &output), 2)
        << dataset << " " << args << "\n" << output;
    EXPECT_NE(output.find(named), std::string::npos) << output;
    EXPECT_FALSE(fs::exists(out)) << dataset;
  };
  refused(set, "--folds 4", "3 frames cannot make 4 folds");
  fs::create_directories(work_.path() / "empty");
  refused(work_.file("empty"), "", "dataset.json");
  const fs::path broken = work_.path() / "broken";
  fs::copy(set, broken);
  std::ofstream(broken / "dataset.json") << "{\"format\": \"facade-dataset/1\", \"frames\": ";
  refused(broken.string(), "", "dataset.json");
  fs::remove_all(broken);
  fs::copy(set, broken);
  fs::remove(broken / "synth_0032_image.png");
  refused(broken.string(), "", "synth_0032_image.png");
  fs::remove_all(broken);
  fs::copy(set, broken);
  facade::writePng((broken / "synth_0033_building.png").string(), cv::Mat(100, 100, CV_8UC1, cv::Scalar(255)));
  refused(broken.string(), "--folds 3", "synth_0033_building.png");
  EXPECT_EQ(runCommand(eval + " --folds 3 --model x.yml --out " + work_.file("x"), &output), 1) << output;
}

TEST_F(Apps, StereoAndLiftRoundTrip)
{
  std::string output;
  ASSERT_EQ(runCommand(appPath("facade_stereo") + " --image " + frame("image") + " --right " + frame("right") +
                           " --out " + work_.file("sgbm.png"),
                       &output),
            0)
      << output;
  const cv::Mat disparity = facade::readDisparity(work_.file("sgbm.png"));
  EXPECT_EQ(disparity.size(), cv::Size(500, 312));
  ASSERT_EQ(runCommand(appPath("facade_lift") + " --disparity " + frame("disparity") + " --calib " + kCalib +
                           " --out " + work_.file("lift"),
                       &output),
            0)
      << output;
  ASSERT_EQ(runCommand(appPath("facade_lift") + " --cloud " + work_.file("lift/cloud_metric.pcd") + " --calib " +
                           kCalib + " --out " + work_.file("back.png"),
                       &output),
            0)
      << output;
  EXPECT_EQ(slurp(work_.file("back.png")), slurp(frame("disparity")));
  // An unorganised cloud is refused.
  pcl::PointCloud<pcl::PointXYZ> unorganised;
  unorganised.push_back({1, 2, 3});
  unorganised.push_back({1, 2, 4});
  facade::writePcd(work_.file("flat.pcd"), unorganised);
  EXPECT_EQ(runCommand(appPath("facade_lift") + " --cloud " + work_.file("flat.pcd") + " --calib " + kCalib +
                           " --out " + work_.file("flat.png"),
                       &output),
            2)
      << output;
  EXPECT_FALSE(fs::exists(work_.file("flat.png")));
}

}  // namespace
