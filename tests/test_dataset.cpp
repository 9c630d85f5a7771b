#include "facade/dataset.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "facade/errors.h"
#include "facade/io.h"
#include "test_support.h"

namespace facade {
namespace {

namespace fs = std::filesystem;

/// A two-frame dataset folder written by hand: "a" with a disparity file, "b" with a right image only.
class DatasetFolder : public ::testing::Test
{
protected:
  void SetUp() override
  {
    writeJson(R"({"format": "facade-dataset/1", "disparity_scale": 16, "invalid_value": 0,
                  "calibration": {"f": 400, "B": 0.12, "cx": 20, "cy": 15}, "frames": ["a", "b"]})");
    cv::Mat image(120, 160, CV_8UC1);
    cv::randu(image, 0, 255);
    writePng(file("a_image.png"), image);
    cv::Mat colour;
    cv::merge(std::vector<cv::Mat>{image, image, image}, colour);
    writePng(file("b_image.png"), colour);
    writePng(file("b_right.png"), image);
    writeDisparity(file("a_disparity.png"), cv::Mat(120, 160, CV_32FC1, cv::Scalar(7.5f)));
    writePng(file("a_building.png"), cv::Mat(120, 160, CV_8UC1, cv::Scalar(255)));
    writePng(file("a_facades.png"), cv::Mat(120, 160, CV_16UC1, cv::Scalar(1)));
  }
  std::string file(const std::string& name) const { return dir_.file(name); }
  void writeJson(const std::string& text) const { std::ofstream(file("dataset.json")) << text; }
  /// Dataset::load's error, or "" when it loads.
  std::string loadError() const
  {
    try {
      Dataset::load(dir_.path().string());
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }

  test::TempDir dir_;
};

TEST_F(DatasetFolder, LoadsAndReadsFrames)
{
  const Dataset d = Dataset::load(dir_.path().string());
  ASSERT_EQ(d.frames.size(), 2u);
  EXPECT_EQ(d.encoding.disparity_scale, 16.0);
  ASSERT_TRUE(d.calibration.has_value());
  EXPECT_EQ(d.calibration->focal_px, 400.0);
  EXPECT_TRUE(d.frames[1].disparity.empty());
  EXPECT_FALSE(d.frames[1].right.empty());
  const DatasetFrame a = d.readFrame(0);
  EXPECT_EQ(a.image.type(), CV_8UC1);
  EXPECT_FLOAT_EQ(a.disparity_px.at<float>(3, 3), 7.5f);
  EXPECT_EQ(cv::countNonZero(a.building), 120 * 160);
  EXPECT_EQ(a.facades.type(), CV_16UC1);
  const DatasetFrame b = d.readFrame(1, /*color=*/true);  // disparity by SGBM from the pair
  EXPECT_EQ(b.image.type(), CV_8UC3);
  EXPECT_EQ(d.readFrame(1).image.type(), CV_8UC1);  // a colour file read gray
  // A gray file read for colour features has no colour to give: an error naming it.
  try {
    d.readFrame(0, /*color=*/true);
    ADD_FAILURE() << "a gray image read in colour";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file("a_image.png") + ": a gray image"), std::string::npos) << e.what();
  }
  EXPECT_EQ(b.disparity_px.size(), cv::Size(160, 120));
  EXPECT_TRUE(b.building.empty());
  EXPECT_THROW(d.requireBuildingLabels(), InputError);
  EXPECT_THROW(d.readFrame(2), InputError);
}

TEST_F(DatasetFolder, EveryWayTheFolderCanBeWrongNamesTheFile)
{
  // A mis-sized map: named when the frame is read.
  writePng(file("a_building.png"), cv::Mat(119, 160, CV_8UC1, cv::Scalar(255)));
  try {
    Dataset::load(dir_.path().string()).readFrame(0);
    ADD_FAILURE() << "a mis-sized mask was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a_building.png"), std::string::npos) << e.what();
  }
  // A missing required file.
  fs::remove(file("a_image.png"));
  EXPECT_NE(loadError().find("a_image.png"), std::string::npos) << loadError();
  writePng(file("a_image.png"), cv::Mat(120, 160, CV_8UC1, cv::Scalar(1)));
  fs::remove(file("b_right.png"));
  EXPECT_NE(loadError().find("b_disparity.png"), std::string::npos) << loadError();
  writePng(file("b_right.png"), cv::Mat(120, 160, CV_8UC1, cv::Scalar(1)));
  EXPECT_EQ(loadError(), "");
  // Malformed dataset.json, each named.
  for (const std::string& bad :
       {std::string("{not json"), std::string(R"({"format": "facade-dataset/2"})"),
        std::string(R"({"format": "facade-dataset/1", "disparity_scale": -1, "invalid_value": 0, "calibration": null,
                        "frames": ["a"]})"),
        std::string(R"({"format": "facade-dataset/1", "disparity_scale": 16, "invalid_value": 0, "frames": ["a"]})"),
        std::string(R"({"format": "facade-dataset/1", "disparity_scale": 16, "invalid_value": 0, "calibration": null,
                        "frames": []})"),
        std::string(R"({"format": "facade-dataset/1", "disparity_scale": 16, "invalid_value": 0, "calibration": null,
                        "frames": ["a", "a"]})"),
        std::string(R"({"format": "facade-dataset/1", "disparity_scale": 16, "invalid_value": 0,
                        "calibration": {"f": 400}, "frames": ["a"]})")}) {
    writeJson(bad);
    EXPECT_NE(loadError().find("dataset.json"), std::string::npos) << bad << " → " << loadError();
  }
  // An empty folder, and no folder at all.
  const test::TempDir empty;
  EXPECT_THROW(Dataset::load(empty.path().string()), IoError);
  EXPECT_THROW(Dataset::load(empty.file("none")), IoError);
}

TEST(Dataset, KittiFramesConvertToADatasetFolder)
{
  // Two fake KITTI frames in the shared data's layout; the real ones are converted in test_kitti.
  const test::TempDir kitti, out;
  cv::Mat left(120, 160, CV_8UC1), right;
  cv::randu(left, 0, 255);
  right = left.clone();
  for (const char* name : {"000001_10", "000000_10"}) {
    writePng(kitti.file(std::string(name) + "_left_gray.png"), left);
    writePng(kitti.file(std::string(name) + "_right_gray.png"), right);
    writePng(kitti.file(std::string(name) + "_building_mask.png"), cv::Mat(120, 160, CV_8UC1, cv::Scalar(255)));
  }
  const std::vector<std::string> names = convertKitti(kitti.path().string(), out.file("set"));
  EXPECT_EQ(names, (std::vector<std::string>{"000000_10", "000001_10"}));
  const Dataset d = Dataset::load(out.file("set"));
  ASSERT_EQ(d.frames.size(), 2u);
  EXPECT_EQ(d.calibration->focal_px, kittiCalibration().focal_px);
  const DatasetFrame f = d.readFrame(1);
  EXPECT_EQ(f.image.size(), cv::Size(160, 120));
  EXPECT_EQ(cv::countNonZero(f.building), 160 * 120);
  EXPECT_TRUE(f.facades.empty());

  fs::remove(kitti.file("000001_10_building_mask.png"));
  try {
    convertKitti(kitti.path().string(), out.file("set2"));
    ADD_FAILURE() << "a frame without its mask was converted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("000001_10_building_mask.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::path(out.file("set2")) / "000000_10_image.png"));  // checked before writing
  EXPECT_FALSE(fs::exists(fs::path(out.file("set2")) / "dataset.json"));
  const test::TempDir empty;
  EXPECT_THROW(convertKitti(empty.path().string(), out.file("set3")), InputError);
}

TEST(Dataset, KittiColourFramesKeepTheirClassesAndLidarDisparity)
{
  const test::TempDir kitti, out;
  cv::Mat left(60, 96, CV_8UC3), classes(60, 96, CV_8UC1, cv::Scalar(21)), lidar(60, 96, CV_32FC1, cv::Scalar(0));
  cv::randu(left, 0, 255);
  classes.rowRange(0, 20).setTo(11);
  lidar(cv::Rect(10, 30, 20, 5)).setTo(12.25f);
  lidar.setTo(std::numeric_limits<float>::quiet_NaN(), lidar == 0);
  for (const char* name : {"a", "b", "c"}) {
    writePng(kitti.file(std::string(name) + "_left_rgb.png"), left);
    writePng(kitti.file(std::string(name) + "_right_rgb.png"), left);
    writePng(kitti.file(std::string(name) + "_building_mask.png"), classes == 11);
    writePng(kitti.file(std::string(name) + "_semantic_approx.png"), classes);
    writeDisparity(kitti.file(std::string(name) + "_disp_gt_u16.png"), lidar, {256.0, 0});
  }
  KittiConversion conversion;
  conversion.exclude = {"b"};
  EXPECT_EQ(convertKitti(kitti.path().string(), out.file("set"), conversion), (std::vector<std::string>{"a", "c"}));
  const Dataset d = Dataset::load(out.file("set"));
  EXPECT_FALSE(d.appearance_only);
  EXPECT_EQ(d.truth_encoding.disparity_scale, 256.0);
  const DatasetFrame f = d.readFrame(0, /*color=*/true);
  EXPECT_EQ(cv::norm(f.image, left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::countNonZero(f.classes != classes), 0);
  EXPECT_FLOAT_EQ(f.disparity_truth_px.at<float>(32, 15), 12.25f);
  EXPECT_TRUE(std::isnan(f.disparity_truth_px.at<float>(0, 0)));
  EXPECT_EQ(f.disparity_px.size(), left.size());  // computed from the pair

  conversion = {};
  conversion.only = {"b"};
  EXPECT_EQ(convertKitti(kitti.path().string(), out.file("only"), conversion), (std::vector<std::string>{"b"}));
  conversion.only = {"missing"};
  EXPECT_THROW(convertKitti(kitti.path().string(), out.file("bad"), conversion), InputError);

  // Without right images the folder becomes an appearance-only dataset: no disparity at all.
  for (const char* name : {"a", "b", "c"})
    fs::remove(kitti.file(std::string(name) + "_right_rgb.png"));
  convertKitti(kitti.path().string(), out.file("images"));
  const Dataset images = Dataset::load(out.file("images"));
  EXPECT_TRUE(images.appearance_only);
  const DatasetFrame g = images.readFrame(1);
  EXPECT_EQ(g.image.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(g.disparity_px == g.disparity_px), 0);  // all NaN
  // Some frames with a right image and some without: refused, naming the frame.
  writePng(kitti.file("a_right_rgb.png"), left);
  try {
    convertKitti(kitti.path().string(), out.file("mixed"));
    ADD_FAILURE() << "a folder of stereo and image-only frames was converted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b_right_rgb.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace facade
