// The command-line apps as a user runs them: outputs, exit codes (0 ok, 1 usage, 2 input, 3 processing), one clear
// error line, and no partial output on failure.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "facade/io.h"
#include "facade/pcd_io.h"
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
  // The dataset folder is written as a set: two frames, then one frame into the same folder leaves one frame.
  const std::string synth = appPath("facade_synth") + " --out " + work_.file("two") + " --width 64 --height 48";
  ASSERT_EQ(runCommand(synth + " --count 2 --seed 3", &output), 0) << output;
  EXPECT_TRUE(fs::exists(work_.path() / "two" / "synth_0004_image.png"));
  ASSERT_EQ(runCommand(synth + " --count 1 --seed 3", &output), 0) << output;
  EXPECT_TRUE(fs::exists(work_.path() / "two" / "synth_0003_image.png"));
  EXPECT_FALSE(fs::exists(work_.path() / "two" / "synth_0004_image.png"));
  EXPECT_TRUE(fs::exists(work_.path() / "two" / "outputs.json"));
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
  EXPECT_TRUE(document.planes.front().hasCovariance());
  EXPECT_TRUE(std::isfinite(document.planes.front().residual_rms_px));
  // With a calibration every plane has its metric form in the file.
  EXPECT_EQ(slurp(work_.path() / "a" / "planes.json").find("\"normal_metric\": null"), std::string::npos);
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

TEST_F(Apps, ARightImageOfAnotherTypeOrAZeroUpIsAClearError)
{
  // A 16-bit right image beside an 8-bit left one: exit 2, the file named, nothing written.
  const std::string deep = work_.file("deep_right.png");
  cv::imwrite(deep, cv::Mat(312, 500, CV_16UC1, cv::Scalar(1000)));
  std::string output;
  EXPECT_EQ(detect("--image " + frame("image") + " --right " + deep + " --probability " + frame("probability"),
                   work_.file("r"), &output),
            2)
      << output;
  EXPECT_NE(output.find("deep_right.png"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(work_.path() / "r" / "planes.json"));
  // An up direction of zero length: a usage error naming --up.
  EXPECT_EQ(detect("--image " + frame("image") + " --disparity " + frame("disparity") + " --probability " +
                       frame("probability") + " --calib " + kCalib + " --up 0,0,0",
                   work_.file("u"), &output),
            1)
      << output;
  EXPECT_NE(output.find("--up"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(work_.path() / "u" / "planes.json"));
  // Two numbers, hex, a stray character, an empty item: usage errors naming --up.
  for (const char* bad : {"0,1", "0x1,0,0", "0,-1m,0", "0,,1"}) {
    EXPECT_EQ(detect("--image " + frame("image") + " --disparity " + frame("disparity") + " --probability " +
                         frame("probability") + " --calib " + kCalib + " --up " + bad,
                     work_.file("u"), &output),
              1)
        << bad << ": " << output;
    EXPECT_NE(output.find("--up"), std::string::npos) << output;
  }
  // facade_train's --dataset-weights: one positive number per --dataset.
  const std::string train = appPath("facade_train") + " --dataset " + data_->file("set") + " --out " +
                            work_.file("w.yml") + " --dataset-weights ";
  for (const char* bad : {"1,2", "0", "x"}) {
    EXPECT_EQ(runCommand(train + bad, &output), 1) << bad << ": " << output;
    EXPECT_NE(output.find("--dataset-weights"), std::string::npos) << output;
  }
  EXPECT_FALSE(fs::exists(work_.path() / "w.yml"));
}

TEST_F(Apps, ADisparityMapWithNothingUsableIsAnInputError)
{
  // All invalid (0 everywhere), or 65535 / 16 = 4096 px everywhere, wider than the 500 px frame: exit 2 naming the
  // file and the problem, and no output. (The library gives an empty result for an all-invalid map:
  // test_plane_candidates.)
  const std::string invalid = work_.file("invalid.png"), wide = work_.file("wide.png");
  cv::imwrite(invalid, cv::Mat(312, 500, CV_16UC1, cv::Scalar(0)));
  cv::Mat too_far(312, 500, CV_16UC1, cv::Scalar(16 * 20));
  too_far.at<std::uint16_t>(100, 40) = 65535;
  cv::imwrite(wide, too_far);
  const std::string image = " --image " + frame("image");
  for (const auto& [file, says] :
       {std::pair{invalid, std::string("no valid disparity")}, {wide, "not less than the image width, 500 px"}}) {
    std::string output;
    EXPECT_EQ(planes("--disparity " + file, work_.file("p"), &output), 2) << output;
    EXPECT_NE(output.find(file + ": "), std::string::npos) << output;
    EXPECT_NE(output.find(says), std::string::npos) << output;
    EXPECT_EQ(
        detect("--disparity " + file + image + " --probability " + frame("probability"), work_.file("d"), &output), 2)
        << output;
    EXPECT_NE(output.find(says), std::string::npos) << output;
    EXPECT_EQ(runCommand(appPath("facade_lift") + " --disparity " + file + " --out " + work_.file("l"), &output), 2)
        << output;
    EXPECT_NE(output.find(says), std::string::npos) << output;
  }
  for (const char* out : {"p", "d", "l"})
    EXPECT_FALSE(fs::exists(work_.path() / out)) << out;
}

TEST_F(Apps, AFrameTooSmallIsAnInputErrorNamingTheMinimum)
{
  // A row, a pixel, 4×4: exit 2 naming the file, its size and the minimum, where PCL's "2D indexing" error was.
  for (const cv::Size size : {cv::Size(500, 1), cv::Size(1, 1), cv::Size(4, 4), cv::Size(1, 312)}) {
    const std::string name = std::to_string(size.width) + "x" + std::to_string(size.height);
    const std::string disparity = work_.file("d" + name + ".png"), image = work_.file("i" + name + ".png");
    cv::imwrite(disparity, cv::Mat(size, CV_16UC1, cv::Scalar(16)));
    cv::imwrite(image, cv::Mat(size, CV_8UC1, cv::Scalar(90)));
    std::string output;
    const std::string says = name + " px, too small: at least 5x5";
    EXPECT_EQ(planes("--disparity " + disparity, work_.file("p"), &output), 2) << output;
    EXPECT_NE(output.find(disparity + ": the frame is " + says), std::string::npos) << output;
    EXPECT_EQ(detect("--image " + image + " --right " + image, work_.file("d"), &output), 2) << output;
    EXPECT_NE(output.find(image + ": the frame is " + says), std::string::npos) << output;
    EXPECT_EQ(runCommand(appPath("facade_lift") + " --disparity " + disparity + " --out " + work_.file("l"), &output),
              2)
        << output;
    EXPECT_NE(output.find(says), std::string::npos) << output;
    EXPECT_EQ(runCommand(appPath("facade_stereo") + " --image " + image + " --right " + image + " --out " +
                             work_.file("s.png"),
                         &output),
              2)
        << output;
    EXPECT_NE(output.find(says), std::string::npos) << output;
  }
  for (const char* out : {"p", "d", "l", "s.png"})
    EXPECT_FALSE(fs::exists(work_.path() / out)) << out;
}

TEST_F(Apps, AnImageOverThePixelLimitIsRefusedBeforeDecoding)
{
  // A PNG header claiming 8000×6000 (and no pixels): exit 2 naming the size and the limit, at once; the limit is
  // --max-pixels, which refuses the real frame too when set below its 156000 px.
  std::string png = slurp(frame("disparity"));
  for (int i = 0; i < 4; ++i) {
    png[16 + i] = static_cast<char>((8000u >> (24 - 8 * i)) & 0xFFu);
    png[20 + i] = static_cast<char>((6000u >> (24 - 8 * i)) & 0xFFu);
  }
  const std::string huge = work_.file("huge.png");
  std::ofstream(huge, std::ios::binary) << png;
  std::string output;
  EXPECT_EQ(planes("--disparity " + huge, work_.file("p"), &output), 2) << output;
  EXPECT_NE(output.find(huge + ": the image is 8000x6000 (48000000 px, from its header), more than the limit of "
                               "16000000 px (--max-pixels)"),
            std::string::npos)
      << output;
  EXPECT_EQ(detect("--image " + frame("image") + " --disparity " + frame("disparity") + " --probability " +
                       frame("probability") + " --max-pixels 100000",
                   work_.file("d"), &output),
            2)
      << output;
  EXPECT_NE(output.find("500x312 (156000 px, from its header), more than the limit of 100000 px"), std::string::npos)
      << output;
  EXPECT_EQ(planes("--disparity " + frame("disparity") + " --max-pixels -5", work_.file("p"), &output), 1) << output;
  EXPECT_FALSE(fs::exists(work_.path() / "p"));
  EXPECT_FALSE(fs::exists(work_.path() / "d"));
  EXPECT_EQ(planes("--disparity " + frame("disparity") + " --max-pixels 156000", work_.file("p"), &output), 0)
      << output;
}

TEST_F(Apps, AnOutputThatCannotBeWrittenIsRefusedBeforeAnyWork)
{
  std::string output;
  EXPECT_EQ(planes("--disparity " + frame("disparity"), "\"\"", &output), 1) << output;
  EXPECT_NE(output.find("--out is empty"), std::string::npos) << output;
  // /proc takes no new file, even from root; a regular file cannot hold a folder; a folder is no model file.
  const std::string train = appPath("facade_train") + " --dataset " + data_->file("set") + " --weak-count 3 --out ";
  EXPECT_EQ(runCommand(train + "/proc/model.yml", &output), 2) << output;
  EXPECT_NE(output.find("/proc/model.yml: cannot write into /proc"), std::string::npos) << output;
  EXPECT_EQ(output.find("model image"), std::string::npos) << "trained before refusing: " << output;
  EXPECT_EQ(runCommand(train + work_.file("missing/model.yml"), &output), 2) << output;
  EXPECT_NE(output.find("does not exist"), std::string::npos) << output;
  EXPECT_EQ(runCommand(train + work_.path().string(), &output), 2) << output;
  EXPECT_NE(output.find("is a folder"), std::string::npos) << output;
  const std::string file = work_.file("a-file");
  std::ofstream(file) << "x";
  EXPECT_EQ(detect("--image " + frame("image") + " --disparity " + frame("disparity"), file + "/out", &output), 2)
      << output;
  EXPECT_NE(output.find(file + "/out: cannot create the folder: " + file + " is not a folder"), std::string::npos)
      << output;
  EXPECT_EQ(runCommand(appPath("facade_stereo") + " --image " + frame("image") + " --right " + frame("right") +
                           " --out /proc/d.png",
                       &output),
            2)
      << output;
  EXPECT_NE(output.find("cannot write into /proc"), std::string::npos) << output;
  // The probe leaves nothing behind.
  for (const auto& entry : fs::directory_iterator(work_.path()))
    EXPECT_EQ(entry.path().filename().string().find(".facade-write-test"), std::string::npos) << entry.path();
}

TEST_F(Apps, AnOutputFolderIsWrittenAsASet)
{
  std::string output;
  const std::string inputs =
      "--image " + frame("image") + " --disparity " + frame("disparity") + " --probability " + frame("probability");
  const fs::path set = work_.path() / "set";
  const auto names = [&] {
    std::vector<std::string> found;
    for (const auto& entry : fs::directory_iterator(set))
      found.push_back(entry.path().filename().string());
    std::sort(found.begin(), found.end());
    return found;
  };
  const auto noTemporaryFolders = [&] {
    for (const auto& entry : fs::directory_iterator(work_.path()))
      EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  };
  // A calibrated run writes cloud_metric.pcd; a rerun without the calibration leaves none behind, and the manifest
  // names exactly what is there.
  ASSERT_EQ(detect(inputs + " --calib " + kCalib, set.string(), &output), 0) << output;
  EXPECT_TRUE(fs::exists(set / "cloud_metric.pcd"));
  ASSERT_EQ(detect(inputs, set.string(), &output), 0) << output;
  EXPECT_FALSE(fs::exists(set / "cloud_metric.pcd"));
  const std::vector<std::string> detect_set = {"building.png", "cloud.pcd",   "facades.png",     "outputs.json",
                                               "overlay.png",  "planes.json", "probability.png", "timing.json"};
  EXPECT_EQ(names(), detect_set);
  const std::string manifest = slurp(set / "outputs.json");
  EXPECT_NE(manifest.find("\"facade-outputs/1\""), std::string::npos) << manifest;
  for (const std::string& name : detect_set)
    if (name != "outputs.json") {
      EXPECT_NE(manifest.find("\"" + name + "\""), std::string::npos) << name;
    }
  // facade_planes into that folder: its own set replaces facade_detect's, nothing of the other stays.
  ASSERT_EQ(planes("--disparity " + frame("disparity"), set.string(), &output), 0) << output;
  EXPECT_EQ(names(), (std::vector<std::string>{"cloud.pcd", "outputs.json", "planes.json", "timing.json"}));
  noTemporaryFolders();

  // A folder holding anything else (a user's file, a folder where planes.json goes) is refused, untouched: exit 1.
  const std::string before = slurp(set / "planes.json");
  std::ofstream(set / "notes.txt") << "mine";
  EXPECT_EQ(detect(inputs, set.string(), &output), 1) << output;
  EXPECT_NE(output.find("holds notes.txt, which no facade run wrote there"), std::string::npos) << output;
  EXPECT_EQ(slurp(set / "notes.txt"), "mine");
  EXPECT_EQ(slurp(set / "planes.json"), before);
  const fs::path theirs = work_.path() / "theirs";
  fs::create_directories(theirs / "planes.json");
  EXPECT_EQ(detect(inputs, theirs.string(), &output), 1) << output;
  EXPECT_NE(output.find("(no outputs.json)"), std::string::npos) << output;
  EXPECT_TRUE(fs::is_directory(theirs / "planes.json"));
  noTemporaryFolders();

  // A run that fails after the set was begun (an unreadable model) leaves the previous set as it was.
  fs::remove(set / "notes.txt");
  const std::string bad_model = work_.file("bad.yml");
  std::ofstream(bad_model) << "not a model";
  EXPECT_EQ(detect("--image " + frame("image") + " --disparity " + frame("disparity") + " --model " + bad_model,
                   set.string(), &output),
            2)
      << output;
  EXPECT_EQ(names(), (std::vector<std::string>{"cloud.pcd", "outputs.json", "planes.json", "timing.json"}));
  EXPECT_EQ(slurp(set / "planes.json"), before);
  noTemporaryFolders();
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
    EXPECT_TRUE(plane.hasCovariance()) << "facade " << plane.id;
  }
  EXPECT_EQ(slurp(work_.path() / "a" / "planes.json").find("\"normal_metric\": null"), std::string::npos);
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
  // A preset with fields changed: the facades grown onto their planes join the building mask.
  ASSERT_EQ(detect(args + " --preset 'default{grow_facades=1}'", work_.file("g"), &output), 0) << output;
  EXPECT_EQ(facade::readPlanesJson(work_.file("g/planes.json")).preset, "default{grow_facades=1}");
  const cv::Mat grown = cv::imread(work_.file("g/facades.png"), cv::IMREAD_UNCHANGED);
  EXPECT_GE(cv::countNonZero(grown), cv::countNonZero(facades));
  EXPECT_EQ(cv::countNonZero((grown > 0) & (facade::readMask(work_.file("g/building.png")) == 0)), 0);
  // The MRF stages on 2 × 2 blocks: the same kind of result, the preset recorded.
  ASSERT_EQ(detect(args + " --preset 'default{lattice_step=2}'", work_.file("l"), &output), 0) << output;
  EXPECT_EQ(facade::readPlanesJson(work_.file("l/planes.json")).preset, "default{lattice_step=2}");
  const cv::Mat blocks = cv::imread(work_.file("l/facades.png"), cv::IMREAD_UNCHANGED);
  EXPECT_GT(cv::countNonZero(blocks), cv::countNonZero(facades) / 2);
  EXPECT_EQ(cv::countNonZero((blocks > 0) & (facade::readMask(work_.file("l/building.png")) == 0)), 0);
  EXPECT_EQ(detect(args + " --preset 'default{lattice_step=9}'", work_.file("e"), &output), 1);
  EXPECT_NE(output.find("lattice_step"), std::string::npos) << output;
  EXPECT_EQ(detect(args + " --preset 'default{grow=1}'", work_.file("e"), &output), 1);
  EXPECT_NE(output.find("grow"), std::string::npos) << output;
}

TEST_F(Apps, NumbersAndArgumentsAreReadStrictly)
{
  const std::string base = "--image " + frame("image") + " --disparity " + frame("disparity");
  std::string output;
  const struct
  {
    const char* args;
    const char* named;
  } bad[] = {
      {" --seed -1", "--seed"},
      {" --seed ' -2'", "--seed"},
      {" stray", "'stray'"},
      {" --disparity-scale 1e300", "--disparity-scale"},
      {" --disparity-scale 0", "--disparity-scale"},
      {" --calib 0x10,0.14,255.9,155.8", "0x10"},
      {" --calib 1e308,0.14,255.9,155.8", "--calib"},
  };
  for (const auto& b : bad) {
    EXPECT_EQ(detect(base + b.args, work_.file("o"), &output), 1) << b.args << ": " << output;
    EXPECT_NE(output.find(b.named), std::string::npos) << b.args << ": " << output;
    EXPECT_FALSE(fs::exists(work_.path() / "o")) << b.args;
  }
  EXPECT_EQ(planes("--disparity " + frame("disparity") + " --seed -5", work_.file("o"), &output), 1) << output;
  EXPECT_EQ(detect(base + " --seed 7", work_.file("ok"), &output), 0) << output;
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

TEST_F(Apps, DeeperTreesAreTrainedByOpenCvsBooster)
{
  // --max-depth above 1 is more than the stump trainer grows: facade_train hands it to cv::ml::Boost.
  const std::string model = work_.file("deep.yml");
  std::string output;
  ASSERT_EQ(runCommand(appPath("facade_train") + " --dataset " + data_->file("set") + " --out " + model +
                           " --max-depth 2 --weak-count 5 --samples-per-frame 300",
                       &output),
            0)
      << output;
  ASSERT_EQ(runCommand(appPath("facade_classify") + " --image " + frame("image") + " --disparity " +
                           frame("disparity") + " --model " + model + " --out " + work_.file("deep"),
                       &output),
            0)
      << output;
  const cv::Mat p = facade::readProbabilityMap(work_.file("deep/probability.png"));
  const cv::Mat truth = facade::readMask(frame("building"));
  EXPECT_GT(cv::mean(p, truth)[0], cv::mean(p, truth == 0)[0] + 0.2);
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

  // Colour features from gray frames: refused, naming the image, and no model written.
  EXPECT_EQ(runCommand(appPath("facade_train") + " --dataset " + data_->file("set") + " --out " +
                           work_.file("colour.yml") + " --color --weak-count 3 --samples-per-frame 200",
                       &output),
            2)
      << output;
  EXPECT_NE(output.find("synth_0007_image.png: a gray image where a colour one is needed"), std::string::npos)
      << output;
  EXPECT_FALSE(fs::exists(work_.path() / "colour.yml"));
  // A model with colour features (trained on a colour frame) reads the image in colour; a gray image cannot give it
  // colour: refused, naming the model and the image.
  ASSERT_EQ(runCommand(appPath("facade_synth") + " --out " + work_.file("colour-set") + " --count 1 --seed 7 --color",
                       &output),
            0)
      << output;
  ASSERT_EQ(runCommand(appPath("facade_train") + " --dataset " + work_.file("colour-set") + " --out " +
                           work_.file("colour.yml") + " --color --weak-count 3 --samples-per-frame 200",
                       &output),
            0)
      << output;
  EXPECT_EQ(runCommand(appPath("facade_classify") + " --image " + frame("image") + " --disparity " +
                           frame("disparity") + " --model " + work_.file("colour.yml") + " --out " + work_.file("cg"),
                       &output),
            2)
      << output;
  EXPECT_NE(output.find("colour.yml: a colour model"), std::string::npos) << output;
  EXPECT_NE(output.find("synth_0007_image.png is gray"), std::string::npos) << output;
  cv::Mat colour;
  cv::cvtColor(facade::readGrayImage(frame("image")), colour, cv::COLOR_GRAY2BGR);
  facade::writePng(work_.file("colour_image.png"), colour);
  ASSERT_EQ(runCommand(appPath("facade_classify") + " --image " + work_.file("colour_image.png") + " --disparity " +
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
  ASSERT_EQ(
      runCommand(appPath("facade_synth") + " --out " + set + " --count 3 --seed 31 --width 250 --height 156", &output),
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
  ASSERT_EQ(runCommand(appPath("facade_eval") + " --dataset " + set + " --model " + std::string(FACADE_SOURCE_DIR) +
                           "/data/bma_default.yml --no-baselines --no-plots --out " + work_.file("report_model"),
                       &output),
            0)
      << output;
  EXPECT_NE(slurp(work_.path() / "report_model" / "report.md").find("bma_default.yml"), std::string::npos);
  // The report is an output set: a rerun replaces it whole (no plots this time, so no PNG stays behind).
  ASSERT_EQ(runCommand(appPath("facade_eval") + " --dataset " + set + " --model " + std::string(FACADE_SOURCE_DIR) +
                           "/data/bma_default.yml --no-baselines --no-plots --out " + work_.file("report"),
                       &output),
            0)
      << output;
  EXPECT_FALSE(fs::exists(work_.path() / "report" / "roc.png"));
  EXPECT_TRUE(fs::exists(work_.path() / "report" / "outputs.json"));
  EXPECT_NE(slurp(work_.path() / "report" / "report.md").find("bma_default.yml"), std::string::npos);

  // Bad datasets: exit 2, the problem named, no report folder.
  const auto refused = [&](const std::string& dataset, const std::string& args, const std::string& named) {
    const std::string out = work_.file("refused");
    EXPECT_EQ(runCommand(appPath("facade_eval") + " --dataset " + dataset + " " + args + " --out " + out, &output), 2)
        << dataset << " " << args << "\n"
        << output;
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
  // An --out that holds something else than a report is refused before the evaluation, and left as it was.
  fs::create_directories(work_.path() / "mine");
  std::ofstream(work_.path() / "mine" / "notes.txt") << "mine";
  EXPECT_EQ(runCommand(eval + " --folds 3 --out " + work_.file("mine"), &output), 1) << output;
  EXPECT_NE(output.find("holds notes.txt, which no facade run wrote there"), std::string::npos) << output;
  EXPECT_EQ(output.find("frames 1/3"), std::string::npos) << "evaluated before refusing: " << output;
  EXPECT_EQ(slurp(work_.path() / "mine" / "notes.txt"), "mine");
}

// frames.csv without its timing columns (*_ms): what two evaluations of the same frames must agree on.
std::vector<std::vector<std::string>> untimedRows(const fs::path& csv)
{
  std::ifstream in(csv);
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    for (std::istringstream fields(line); std::getline(fields, cell, ',');)
      cells.push_back(cell);
    if (keep.empty())
      for (const std::string& name : cells)
        keep.push_back(name.size() < 3 || name.compare(name.size() - 3, 3, "_ms") != 0);
    std::vector<std::string> kept;
    for (std::size_t c = 0; c < cells.size() && c < keep.size(); ++c)
      if (keep[c])
        kept.push_back(cells[c]);
    rows.push_back(std::move(kept));
  }
  return rows;
}

TEST_F(Apps, EvalReusesTheFoldModelsItSaved)
{
  // A 3-fold cross-validation saves its fold models; evaluated with them instead of training, the same dataset gives
  // the same figures frame by frame, and the report says where the models came from.
  const std::string set = work_.file("folds_set");
  std::string output;
  ASSERT_EQ(
      runCommand(appPath("facade_synth") + " --out " + set + " --count 3 --seed 41 --width 250 --height 156", &output),
      0)
      << output;
  const std::string eval =
      appPath("facade_eval") + " --dataset " + set + " --presets default --no-baselines --no-plots --jobs 2";
  const std::string models = work_.file("fold_models");
  ASSERT_EQ(runCommand(eval + " --weak-count 4 --samples-per-frame 100 --working-width 250 --folds 3 " +
                           "--save-fold-models " + models + " --out " + work_.file("trained"),
                       &output),
            0)
      << output;
  for (const char* file : {"fold_1.yml", "fold_2.yml", "fold_3.yml"})
    EXPECT_TRUE(fs::exists(fs::path(models) / file)) << file;
  ASSERT_EQ(runCommand(eval + " --fold-models " + models + " --out " + work_.file("given"), &output), 0) << output;
  const auto trained = untimedRows(work_.path() / "trained" / "frames.csv");
  ASSERT_EQ(trained.size(), 4u);  // the header and the three frames under `default`
  EXPECT_EQ(untimedRows(work_.path() / "given" / "frames.csv"), trained);
  EXPECT_NE(slurp(work_.path() / "given" / "report.md").find("3-fold cross-validation with the given fold models"),
            std::string::npos);

  // A folder without fold models, a --folds that disagrees with them, and --fold-models beside a training source.
  EXPECT_EQ(runCommand(eval + " --fold-models " + work_.file("none") + " --out " + work_.file("x"), &output), 2);
  EXPECT_NE(output.find("fold_1.yml"), std::string::npos) << output;
  EXPECT_EQ(runCommand(eval + " --fold-models " + models + " --folds 2 --out " + work_.file("x"), &output), 2);
  EXPECT_NE(output.find("holds 3 fold models, --folds says 2"), std::string::npos) << output;
  EXPECT_EQ(
      runCommand(eval + " --fold-models " + models + " --extra-training " + set + " --out " + work_.file("x"), &output),
      1);
  EXPECT_FALSE(fs::exists(work_.path() / "x"));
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
  // --out is a file from a cloud: a rerun replaces it, and a folder is refused as one.
  const std::string from_cloud =
      appPath("facade_lift") + " --cloud " + work_.file("lift/cloud_metric.pcd") + " --calib " + kCalib + " --out ";
  EXPECT_EQ(runCommand(from_cloud + work_.file("back.png"), &output), 0) << output;
  EXPECT_EQ(runCommand(from_cloud + work_.file("lift"), &output), 2) << output;
  EXPECT_NE(output.find("is a folder; --out names the file to write"), std::string::npos) << output;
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

// ---- --calib FILE ----

// The synthetic frame's calibration (kCalib) as an OpenCV YAML file of rectified projections.
std::string writeRectifiedYaml(const std::string& path, const cv::Size& size = {500, 312})
{
  std::ofstream(path) << "%YAML:1.0\n---\n"
                      << "P1: [412.6, 0, 255.9, 0, 0, 412.6, 155.8, 0, 0, 0, 1, 0]\n"
                      << "P2: [412.6, 0, 255.9, " << -412.6 * 0.14 << ", 0, 412.6, 155.8, 0, 0, 0, 1, 0]\n"
                      << "image_size: [" << size.width << ", " << size.height << "]\n";
  return path;
}

// A KITTI file for KITTI's 1242x375 rectified frames (raw cameras 1392x512).
std::string writeKittiFile(const std::string& path)
{
  std::ofstream(path) << "calib_time: 09-Jan-2012 13:57:47\n"
                         "S_02: 1.392000e+03 5.120000e+02\n"
                         "K_02: 9.597910e+02 0.000000e+00 6.960217e+02 0.000000e+00 9.569251e+02 2.241806e+02 "
                         "0.000000e+00 0.000000e+00 1.000000e+00\n"
                         "D_02: -3.691481e-01 1.968681e-01 1.353473e-03 5.677587e-04 -6.770705e-02\n"
                         "S_rect_02: 1.242000e+03 3.750000e+02\n"
                         "R_rect_02: 1 0 0 0 1 0 0 0 1\n"
                         "P_rect_02: 7.215377e+02 0.000000e+00 6.095593e+02 4.485728e+01 0.000000e+00 7.215377e+02 "
                         "1.728540e+02 2.163791e-01 0.000000e+00 0.000000e+00 1.000000e+00 2.745884e-03\n"
                         "S_03: 1.392000e+03 5.120000e+02\n"
                         "K_03: 9.037596e+02 0.000000e+00 6.957519e+02 0.000000e+00 9.019653e+02 2.242509e+02 "
                         "0.000000e+00 0.000000e+00 1.000000e+00\n"
                         "D_03: -3.639558e-01 1.788651e-01 6.029694e-04 -3.922424e-04 -5.382460e-02\n"
                         "S_rect_03: 1.242000e+03 3.750000e+02\n"
                         "R_rect_03: 1 0 0 0 1 0 0 0 1\n"
                         "P_rect_03: 7.215377e+02 0.000000e+00 6.095593e+02 -3.395242e+02 0.000000e+00 7.215377e+02 "
                         "1.728540e+02 2.199936e+00 0.000000e+00 0.000000e+00 1.000000e+00 2.729905e-03\n";
  return path;
}

TEST_F(Apps, CalibFileGivesTheCalibrationAndMustFitTheFrame)
{
  const std::string calib = writeRectifiedYaml(work_.file("calib.yml"));
  const std::string base =
      "--image " + frame("image") + " --disparity " + frame("disparity") + " --probability " + frame("probability");
  std::string output;
  ASSERT_EQ(detect(base + " --calib " + calib, work_.file("f"), &output), 0) << output;
  const auto document = facade::readPlanesJson(work_.file("f/planes.json"));
  ASSERT_TRUE(document.calibration.has_value());
  EXPECT_EQ(document.calibration->focal_px, 412.6);
  EXPECT_NEAR(document.calibration->baseline_m, 0.14, 1e-12);
  EXPECT_EQ(document.calibration->cx_px, 255.9);
  EXPECT_EQ(document.calibration->cy_px, 155.8);
  EXPECT_TRUE(fs::exists(work_.path() / "f" / "cloud_metric.pcd"));

  // A file for another image size: refused, naming the file and both sizes.
  const std::string small = writeRectifiedYaml(work_.file("small.yml"), {320, 200});
  EXPECT_EQ(detect(base + " --calib " + small, work_.file("s"), &output), 2) << output;
  EXPECT_NE(output.find("small.yml: rectified image size 320x200 but the disparity map"), std::string::npos) << output;
  EXPECT_NE(output.find("is 500x312"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(work_.path() / "s" / "planes.json"));
  const std::string kitti = writeKittiFile(work_.file("calib_cam_to_cam.txt"));
  EXPECT_EQ(planes("--image " + frame("image") + " --right " + frame("right") + " --calib " + kitti, work_.file("k"),
                   &output),
            2)
      << output;
  EXPECT_NE(output.find("calib_cam_to_cam.txt: image size 1242x375 (rectified) or 1392x512 (unrectified) but the "
                        "image " +
                        frame("image") + " is 500x312"),
            std::string::npos)
      << output;
  EXPECT_FALSE(fs::exists(work_.path() / "k" / "planes.json"));

  // A missing file is an input error naming it; a bad --rectify or --kitti-left a usage error.
  EXPECT_EQ(detect(base + " --calib " + work_.file("none.yml"), work_.file("o"), &output), 2) << output;
  EXPECT_NE(output.find("none.yml: calibration file not found"), std::string::npos) << output;
  EXPECT_EQ(detect(base + " --calib " + calib + " --rectify maybe", work_.file("o"), &output), 1) << output;
  EXPECT_EQ(detect(base + " --calib " + std::string(kCalib) + " --rectify yes", work_.file("o"), &output), 1);
  EXPECT_NE(output.find("--rectify needs --calib FILE"), std::string::npos) << output;
  EXPECT_EQ(detect(base + " --calib " + kitti + " --kitti-left 1", work_.file("o"), &output), 1) << output;
  EXPECT_NE(output.find("--kitti-left"), std::string::npos) << output;

  // A calibration file whose name reads like numbers is still a file when it exists.
  fs::create_directories(work_.path() / "cwd");
  writeRectifiedYaml(work_.file("cwd/1,2,3,4"));
  ASSERT_EQ(runCommand("cd " + work_.file("cwd") + " && " + appPath("facade_planes") + " --disparity " +
                           frame("disparity") + " --calib 1,2,3,4 --out " + work_.file("n"),
                       &output),
            0)
      << output;
  EXPECT_EQ(facade::readPlanesJson(work_.file("n/planes.json")).calibration->focal_px, 412.6);
}

// The synthetic rectified pair as two distorted, rotated cameras would have taken it, with their calibration file
// (K1, D1, K2, D2, R1, R2 and P1, P2 = the synthetic frame's rectified cameras).
struct RawPair
{
  std::string left, right, calib;
};

RawPair writeRawPair(const TempDir& dir, const std::string& left_rectified, const std::string& right_rectified)
{
  const cv::Size size(500, 312);
  const cv::Matx33d k[2] = {{405, 0, 248, 0, 406, 152, 0, 0, 1}, {418, 0, 259, 0, 417, 158, 0, 0, 1}};
  const cv::Mat d[2] = {(cv::Mat_<double>(1, 5) << -0.08, 0.02, 0.0005, -0.0003, 0),
                        (cv::Mat_<double>(1, 5) << -0.06, 0.015, -0.0004, 0.0002, 0)};
  cv::Matx33d r[2];
  cv::Rodrigues(cv::Vec3d(0.004, -0.008, 0.003), r[0]);
  cv::Rodrigues(cv::Vec3d(-0.003, 0.006, -0.002), r[1]);
  const cv::Matx33d rectified_k(412.6, 0, 255.9, 0, 412.6, 155.8, 0, 0, 1);
  RawPair pair{dir.file("raw_left.png"), dir.file("raw_right.png"), dir.file("raw.yml")};
  const std::string sources[2] = {left_rectified, right_rectified};
  const std::string targets[2] = {pair.left, pair.right};
  for (int i = 0; i < 2; ++i) {
    // Each raw pixel shows the rectified image where its ray lands: undistort, rotate, project.
    std::vector<cv::Point2f> raw_px, rectified_px;
    for (int v = 0; v < size.height; ++v)
      for (int u = 0; u < size.width; ++u)
        raw_px.emplace_back(u, v);
    cv::undistortPoints(raw_px, rectified_px, k[i], d[i], r[i], rectified_k);
    const cv::Mat map = cv::Mat(rectified_px, true).reshape(2, size.height);
    cv::Mat raw;
    cv::remap(cv::imread(sources[i], cv::IMREAD_UNCHANGED), raw, map, cv::noArray(), cv::INTER_LINEAR);
    cv::imwrite(targets[i], raw);
  }
  cv::FileStorage fs(pair.calib, cv::FileStorage::WRITE);
  cv::Mat p1 = cv::Mat::zeros(3, 4, CV_64F), p2;
  cv::Mat(rectified_k).copyTo(p1.colRange(0, 3));
  p2 = p1.clone();
  p2.at<double>(0, 3) = -412.6 * 0.14;
  fs << "K1" << cv::Mat(k[0]) << "D1" << d[0] << "K2" << cv::Mat(k[1]) << "D2" << d[1] << "R1" << cv::Mat(r[0]) << "R2"
     << cv::Mat(r[1]) << "P1" << p1 << "P2" << p2 << "image_size" << size;
  return pair;
}

TEST_F(Apps, StereoAndDetectRectifyAnUnrectifiedPair)
{
  const RawPair raw = writeRawPair(work_, frame("image"), frame("right"));
  std::string output;
  ASSERT_EQ(runCommand(appPath("facade_stereo") + " --image " + frame("image") + " --right " + frame("right") +
                           " --out " + work_.file("rectified.png"),
                       &output),
            0)
      << output;
  ASSERT_EQ(
      runCommand(appPath("facade_stereo") + " --image " + raw.left + " --right " + raw.right + " --calib " + raw.calib +
                     " --out " + work_.file("raw.png") + " --rectified-left " + work_.file("left.png"),
                 &output),
      0)
      << output;
  EXPECT_NE(output.find("rectified the pair"), std::string::npos) << output;
  // The disparity of the raw pair, rectified here, is that of the synthetic rectified pair.
  const cv::Mat expected = facade::readDisparity(work_.file("rectified.png"));
  // Median |D - expected| over the pixels valid in both, and their share of the frame.
  const auto compare = [&](const std::string& path) {
    const cv::Mat got = facade::readDisparity(path);
    EXPECT_EQ(got.size(), expected.size());
    std::vector<float> errors;
    for (int v = 0; v < got.rows; ++v)
      for (int u = 0; u < got.cols; ++u)
        if (std::isfinite(got.at<float>(v, u)) && std::isfinite(expected.at<float>(v, u)))
          errors.push_back(std::abs(got.at<float>(v, u) - expected.at<float>(v, u)));
    if (errors.empty())
      return std::pair<double, double>(INFINITY, 0.0);
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    return std::pair<double, double>(errors[errors.size() / 2], double(errors.size()) / expected.total());
  };
  const auto [median_px, share] = compare(work_.file("raw.png"));
  EXPECT_LT(median_px, 0.25) << "median |disparity difference|";
  EXPECT_GT(share, 0.5);
  // Matched as if rectified, the same pair is far off: the rectification is what made it work.
  ASSERT_EQ(runCommand(appPath("facade_stereo") + " --image " + raw.left + " --right " + raw.right + " --calib " +
                           raw.calib + " --rectify no --out " + work_.file("unrectified.png"),
                       &output),
            0)
      << output;
  const auto [unrectified_median_px, unrectified_share] = compare(work_.file("unrectified.png"));
  EXPECT_GT(unrectified_median_px, 4 * median_px) << "share " << unrectified_share;
  EXPECT_EQ(facade::readGrayImage(work_.file("left.png")).size(), cv::Size(500, 312));

  // facade_detect rectifies the same way; its overlay is drawn on the rectified left image.
  ASSERT_EQ(detect("--image " + raw.left + " --right " + raw.right + " --calib " + raw.calib + " --probability " +
                       frame("probability"),
                   work_.file("d"), &output),
            0)
      << output;
  EXPECT_NE(slurp(work_.path() / "d" / "timing.json").find("\"rectify\""), std::string::npos);
  EXPECT_FALSE(facade::readPlanesJson(work_.file("d/planes.json")).planes.empty());
}

TEST_F(Apps, PairsOfMixedKindsAreRefused)
{
  const std::string colour = work_.file("colour_left.png");
  cv::Mat gray = cv::imread(frame("image"), cv::IMREAD_GRAYSCALE), bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  cv::imwrite(colour, bgr);
  std::string output;
  EXPECT_EQ(runCommand(appPath("facade_stereo") + " --image " + colour + " --right " + frame("right") + " --out " +
                           work_.file("d.png"),
                       &output),
            2)
      << output;
  EXPECT_NE(output.find(frame("right") + ": 8-bit gray image but the left image " + colour + " is 8-bit colour"),
            std::string::npos)
      << output;
  EXPECT_FALSE(fs::exists(work_.file("d.png")));
  const std::string wide = work_.file("wide.png");
  cv::imwrite(wide, cv::Mat(312, 600, CV_8UC1, cv::Scalar(3)));
  EXPECT_EQ(runCommand(appPath("facade_stereo") + " --image " + frame("image") + " --right " + wide + " --out " +
                           work_.file("d.png"),
                       &output),
            2)
      << output;
  EXPECT_NE(output.find("wide.png: size 600x312"), std::string::npos) << output;
}

}  // namespace

namespace {

// The files of two output folders that must be equal, timing.json aside.
void expectSameOutputs(const fs::path& a, const fs::path& b)
{
  std::vector<std::string> names_a, names_b;
  for (const auto& entry : fs::directory_iterator(a))
    names_a.push_back(entry.path().filename().string());
  for (const auto& entry : fs::directory_iterator(b))
    names_b.push_back(entry.path().filename().string());
  std::sort(names_a.begin(), names_a.end());
  std::sort(names_b.begin(), names_b.end());
  ASSERT_EQ(names_a, names_b) << a << " and " << b;
  for (const std::string& name : names_a)
    if (name != "timing.json") {
      EXPECT_EQ(slurp(a / name), slurp(b / name)) << name << " of " << a << " and " << b;
    }
}

}  // namespace

TEST_F(Apps, DetectRunsASequenceAsItRunsEachFrame)
{
  const std::string files =
      "image=" + frame("image") + " disparity=" + frame("disparity") + " probability=" + frame("probability");
  std::string output;
  ASSERT_EQ(detect("--image " + frame("image") + " --disparity " + frame("disparity") + " --probability " +
                       frame("probability") + " --calib " + kCalib,
                   work_.file("single"), &output),
            0)
      << output;
  // A list file: comments, a blank line, two frames, two that fail (a disparity file missing, a disparity map with
  // no valid pixel), paths relative to the list's folder.
  facade::writePng(work_.file("zero.png"), cv::Mat(312, 500, CV_16UC1, cv::Scalar(0)));
  {
    std::ofstream list(work_.file("frames.txt"));
    list << "# four frames\n\na " << files << "\nbroken image=" << frame("image") << " disparity=missing.png\nb "
         << files << "\nempty image=" << frame("image") << " disparity=zero.png\n";
  }
  ASSERT_EQ(detect("--frames " + work_.file("frames.txt") + " --calib " + kCalib, work_.file("seq"), &output), 2)
      << output;
  EXPECT_NE(output.find("frame 2/4 broken: failed"), std::string::npos) << output;
  EXPECT_NE(output.find("frame 4/4 empty: failed"), std::string::npos) << output;
  EXPECT_NE(output.find("no valid disparity"), std::string::npos) << output;
  EXPECT_NE(output.find(work_.file("missing.png")), std::string::npos) << output;
  expectSameOutputs(work_.path() / "single", work_.path() / "seq" / "a");
  expectSameOutputs(work_.path() / "single", work_.path() / "seq" / "b");
  EXPECT_FALSE(fs::exists(work_.path() / "seq" / "broken"));
  const auto summary = nlohmann::json::parse(slurp(work_.path() / "seq" / "summary.json"));
  EXPECT_EQ(summary["format"], "facade-summary/1");
  EXPECT_EQ(summary["frames_ok"], 2);
  EXPECT_EQ(summary["frames_failed"], 2);
  ASSERT_EQ(summary["frames"].size(), 4u);
  EXPECT_EQ(summary["frames"][0]["name"], "a");
  EXPECT_EQ(summary["frames"][1]["status"], "failed");
  EXPECT_EQ(summary["frames"][1]["exit_code"], 2);
  EXPECT_EQ(summary["frames"][1]["origin"], work_.file("frames.txt") + ":4");
  for (const char* stage : {"read", "classify", "candidates", "track", "write", "total"})
    if (std::string(stage) != "classify") {  // P(building) given: no classifier
      EXPECT_TRUE(summary["frames"][2]["stages_ms"].contains(stage)) << stage;
    }
  // The same scene twice: the same facades, the same ids.
  EXPECT_FALSE(summary["frames"][0]["facade_ids"].empty());
  EXPECT_EQ(summary["frames"][0]["facade_ids"], summary["frames"][2]["facade_ids"]);
  EXPECT_TRUE(summary["median_ms_after_first"]["total"].is_number());

  // A dataset folder brings its encoding and calibration; a rerun replaces the sets and the summary.
  for (int run = 0; run < 2; ++run) {
    ASSERT_EQ(detect("--frames " + data_->file("set"), work_.file("folder"), &output), 0) << output;
    EXPECT_TRUE(fs::exists(work_.path() / "folder" / "synth_0007" / "cloud_metric.pcd"));
    EXPECT_EQ(nlohmann::json::parse(slurp(work_.path() / "folder" / "summary.json"))["frames_ok"], 1);
  }
  // Standard input, line by line: a line that cannot be read fails alone.
  ASSERT_EQ(runCommand("printf 'x " + files + "\\nnot-a-key-value line\\n' | " + appPath("facade_detect") +
                           " --frames - --calib " + kCalib + " --out " + work_.file("live"),
                       &output),
            2)
      << output;
  expectSameOutputs(work_.path() / "single", work_.path() / "live" / "x");
  EXPECT_NE(output.find("standard input:2"), std::string::npos) << output;
}

TEST_F(Apps, ASequenceRefusesBadListsBeforeAnyFrame)
{
  const std::string files = "image=" + frame("image") + " disparity=" + frame("disparity");
  const auto writeList = [&](const std::string& text) {
    std::ofstream(work_.file("list.txt")) << text;
    return "--frames " + work_.file("list.txt");
  };
  std::string output;
  // A frame's own flags belong in the list.
  EXPECT_EQ(detect(writeList("a " + files + "\n") + " --image " + frame("image"), work_.file("o"), &output), 1)
      << output;
  EXPECT_NE(output.find("--image is a frame's"), std::string::npos) << output;
  // Each malformed list: exit 2 naming the file and line, nothing written.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"a " + files + "\na " + files + "\n", "list.txt:2: frame name a already used"},
      {"../up " + files + "\n", "frame name '../up'"},
      {".hidden " + files + "\n", "frame name '.hidden'"},
      {"a " + files + " colour=x.png\n", "unknown key 'colour'"},
      {"a " + files + " image=other.png\n", "image given twice"},
      {"a image=" + frame("image") + "\n", "needs image=PATH with disparity=PATH or right=PATH"},
      {"a " + files + " up=0,0,0\n", "zero length"},
      {"# nothing\n", "no frames"},
  };
  for (const auto& [text, message] : bad) {
    EXPECT_EQ(detect(writeList(text), work_.file("o"), &output), 2) << text << output;
    EXPECT_NE(output.find(message), std::string::npos) << text << output;
    EXPECT_FALSE(fs::exists(work_.path() / "o")) << text;
  }
  // A summary.json no facade run wrote is left alone.
  fs::create_directories(work_.path() / "mine");
  std::ofstream(work_.file("mine/summary.json")) << "{\"mine\": true}\n";
  EXPECT_EQ(detect(writeList("a " + files + "\n"), work_.file("mine"), &output), 1) << output;
  EXPECT_EQ(slurp(work_.path() / "mine" / "summary.json"), "{\"mine\": true}\n");
  EXPECT_FALSE(fs::exists(work_.path() / "mine" / "a"));
}
