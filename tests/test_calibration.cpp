// Calibration files (KITTI calib_cam_to_cam.txt, OpenCV FileStorage YAML / XML) and the rectification of an
// unrectified pair: exact values, every key variant, a synthetic rig rectified end to end, and each error naming the
// file.

#include "facade/calibration.h"
#include "facade/stereo_rectification.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "test_support.h"

namespace facade {
namespace {

using test::TempDir;

// KITTI's 2011_09_26 calib_cam_to_cam.txt, the calibration of the KITTI 2015 frames, in KITTI's exact format.
const char* kKittiText =
    "calib_time: 09-Jan-2012 13:57:47\n"
    "corner_dist: 9.950000e-02\n"
    "S_00: 1.392000e+03 5.120000e+02\n"
    "K_00: 9.842439e+02 0.000000e+00 6.900000e+02 0.000000e+00 9.808141e+02 2.331966e+02 0.000000e+00 0.000000e+00 "
    "1.000000e+00\n"
    "D_00: -3.728755e-01 2.037299e-01 2.219027e-03 1.383707e-03 -7.233722e-02\n"
    "R_00: 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 "
    "1.000000e+00\n"
    "T_00: 2.573699e-16 -1.059758e-16 1.614870e-16\n"
    "S_rect_00: 1.242000e+03 3.750000e+02\n"
    "R_rect_00: 9.999239e-01 9.837760e-03 -7.445048e-03 -9.869795e-03 9.999421e-01 -4.278459e-03 7.402527e-03 "
    "4.351614e-03 9.999631e-01\n"
    "P_rect_00: 7.215377e+02 0.000000e+00 6.095593e+02 0.000000e+00 0.000000e+00 7.215377e+02 1.728540e+02 "
    "0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "S_01: 1.392000e+03 5.120000e+02\n"
    "K_01: 9.895267e+02 0.000000e+00 7.020000e+02 0.000000e+00 9.878386e+02 2.455590e+02 0.000000e+00 0.000000e+00 "
    "1.000000e+00\n"
    "D_01: -3.644661e-01 1.790019e-01 1.148107e-03 -6.298563e-04 -5.314062e-02\n"
    "R_01: 9.993513e-01 1.860866e-02 -3.083487e-02 -1.887662e-02 9.997863e-01 -8.421873e-03 3.067156e-02 "
    "8.998467e-03 9.994890e-01\n"
    "T_01: -5.370000e-01 4.822061e-03 -1.252488e-02\n"
    "S_rect_01: 1.242000e+03 3.750000e+02\n"
    "R_rect_01: 9.996878e-01 -8.976826e-03 2.331651e-02 8.876121e-03 9.999508e-01 4.418952e-03 -2.335503e-02 "
    "-4.210612e-03 9.997184e-01\n"
    "P_rect_01: 7.215377e+02 0.000000e+00 6.095593e+02 -3.875744e+02 0.000000e+00 7.215377e+02 1.728540e+02 "
    "0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "S_02: 1.392000e+03 5.120000e+02\n"
    "K_02: 9.597910e+02 0.000000e+00 6.960217e+02 0.000000e+00 9.569251e+02 2.241806e+02 0.000000e+00 0.000000e+00 "
    "1.000000e+00\n"
    "D_02: -3.691481e-01 1.968681e-01 1.353473e-03 5.677587e-04 -6.770705e-02\n"
    "R_02: 9.999758e-01 -5.267463e-03 -4.552439e-03 5.251945e-03 9.999804e-01 -3.413835e-03 4.570332e-03 "
    "3.389843e-03 9.999838e-01\n"
    "T_02: 5.956621e-02 2.900141e-04 2.577209e-03\n"
    "S_rect_02: 1.242000e+03 3.750000e+02\n"
    "R_rect_02: 9.998817e-01 1.511453e-02 -2.841595e-03 -1.511724e-02 9.998853e-01 -9.338510e-04 2.827154e-03 "
    "9.766976e-04 9.999955e-01\n"
    "P_rect_02: 7.215377e+02 0.000000e+00 6.095593e+02 4.485728e+01 0.000000e+00 7.215377e+02 1.728540e+02 "
    "2.163791e-01 0.000000e+00 0.000000e+00 1.000000e+00 2.745884e-03\n"
    "S_03: 1.392000e+03 5.120000e+02\n"
    "K_03: 9.037596e+02 0.000000e+00 6.957519e+02 0.000000e+00 9.019653e+02 2.242509e+02 0.000000e+00 0.000000e+00 "
    "1.000000e+00\n"
    "D_03: -3.639558e-01 1.788651e-01 6.029694e-04 -3.922424e-04 -5.382460e-02\n"
    "R_03: 9.995599e-01 1.699522e-02 -2.431313e-02 -1.704422e-02 9.998531e-01 -1.809756e-03 2.427880e-02 "
    "2.223358e-03 9.997028e-01\n"
    "T_03: -4.731050e-01 5.551470e-03 -5.250882e-03\n"
    "S_rect_03: 1.242000e+03 3.750000e+02\n"
    "R_rect_03: 9.998321e-01 -7.193136e-03 1.685599e-02 7.232804e-03 9.999712e-01 -2.293585e-03 -1.683901e-02 "
    "2.415116e-03 9.998553e-01\n"
    "P_rect_03: 7.215377e+02 0.000000e+00 6.095593e+02 -3.395242e+02 0.000000e+00 7.215377e+02 1.728540e+02 "
    "2.199936e+00 0.000000e+00 0.000000e+00 1.000000e+00 2.729905e-03\n";

std::string writeText(const TempDir& dir, const std::string& name, const std::string& text)
{
  const std::string path = dir.file(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// kKittiText with the line of `key` replaced by `line` (removed when empty).
std::string kittiWith(const std::string& key, const std::string& line)
{
  std::string text = kKittiText;
  const size_t start = text.find(key + ":");
  const size_t end = text.find('\n', start) + 1;
  text.replace(start, end - start, line.empty() ? "" : line + "\n");
  return text;
}

// Runs `read` and expects a facade::InputError (or IoError when `io`) whose message has every one of `parts`.
template <typename Error = InputError>
void expectError(const std::function<void()>& read, const std::vector<std::string>& parts)
{
  try {
    read();
    ADD_FAILURE() << "no error; expected one mentioning " << parts.front();
  } catch (const Error& e) {
    for (const std::string& part : parts)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "'" << part << "' not in: " << e.what();
  }
}

TEST(CalibrationFile, KittiColourPairGivesTheKitti2015Calibration)
{
  const TempDir dir;
  const std::string path = writeText(dir, "calib_cam_to_cam.txt", kKittiText);
  for (const StereoRig& rig : {readCalibrationFile(path), readKittiCalibration(path)}) {
    EXPECT_EQ(rig.calibration.focal_px, 721.5377);
    EXPECT_EQ(rig.calibration.cx_px, 609.5593);
    EXPECT_EQ(rig.calibration.cy_px, 172.854);
    // P_rect_0x[3] = -f·b_x with b_x camera x's position on the rectified x axis, relative to camera 0: camera 2
    // sits 6 cm left of camera 0 (+44.9), camera 3 47 cm right of it (-339.5).
    EXPECT_DOUBLE_EQ(rig.calibration.baseline_m, (44.85728 + 339.5242) / 721.5377);
    EXPECT_NEAR(rig.calibration.baseline_m, 0.5327, 1e-4);
    EXPECT_EQ(rig.rectified_size, cv::Size(1242, 375));
    EXPECT_TRUE(rig.rectified_projections);
    EXPECT_EQ(rig.source, path);
    ASSERT_TRUE(rig.unrectified.has_value());
    EXPECT_EQ(rig.unrectified->image_size, cv::Size(1392, 512));
    EXPECT_EQ(rig.unrectified->left.camera_matrix(0, 0), 959.7910);
    EXPECT_EQ(rig.unrectified->right.camera_matrix(0, 2), 695.7519);
    EXPECT_EQ(rig.unrectified->left.distortion.size(), 5u);
    EXPECT_EQ(rig.unrectified->right.rectifying_rotation(0, 1), -7.193136e-03);
    EXPECT_EQ(rig.unrectified->rectified_camera_matrix(1, 2), 172.854);
  }
}

TEST(CalibrationFile, KittiGrayPairOnRequest)
{
  const TempDir dir;
  const std::string path = writeText(dir, "calib_cam_to_cam.txt", kKittiText);
  CalibrationFileOptions options;
  options.kitti_left_camera = 0;
  const StereoRig rig = readCalibrationFile(path, options);
  EXPECT_EQ(rig.calibration.focal_px, 721.5377);
  EXPECT_DOUBLE_EQ(rig.calibration.baseline_m, 387.5744 / 721.5377);
  EXPECT_NEAR(rig.calibration.baseline_m, 0.5372, 1e-4);
  ASSERT_TRUE(rig.unrectified.has_value());
  EXPECT_EQ(rig.unrectified->left.camera_matrix(0, 0), 984.2439);
  EXPECT_EQ(readKittiCalibration(path, 0).calibration.baseline_m, rig.calibration.baseline_m);
  expectError([&] { readKittiCalibration(path, 1); }, {path, "2 (colour pair 2, 3) or 0"});
}

TEST(CalibrationFile, KittiPairIsRectifiedOrNotByItsSize)
{
  const TempDir dir;
  const std::string path = writeText(dir, "calib_cam_to_cam.txt", kKittiText);
  const StereoRig rig = readCalibrationFile(path);
  EXPECT_FALSE(rig.needsRectification({1242, 375}, "the image L.png"));
  EXPECT_TRUE(rig.needsRectification({1392, 512}, "the image L.png"));
  expectError(
      [&] {
        rig.needsRectification({500, 312}, "the image L.png");
      },
      {path + ": image size 1242x375 (rectified) or 1392x512 (unrectified) but the image L.png is 500x312"});
  EXPECT_FALSE(rig.needsRectification({1242, 375}, "the image L.png", PairInput::kRectified));
  expectError(
      [&] {
        rig.needsRectification({1242, 375}, "the image L.png", PairInput::kUnrectified);
      },
      {path + ": image size 1392x512 but the image L.png is 1242x375"});
  rig.requireRectifiedSize({1242, 375}, "the disparity map D.png");
  expectError(
      [&] {
        rig.requireRectifiedSize({1000, 300}, "the disparity map D.png");
      },
      {path + ": rectified image size 1242x375 but the disparity map D.png is 1000x300"});
  // Without the raw cameras' lines the file still serves rectified frames.
  std::string text = kKittiText;
  for (const char* key : {"K_02", "D_02", "S_02"})
    text = kittiWith(key, "");
  std::ofstream(path, std::ios::binary) << text;
  const StereoRig rectified_only = readCalibrationFile(path);
  EXPECT_FALSE(rectified_only.unrectified.has_value());
  EXPECT_EQ(rectified_only.calibration.focal_px, 721.5377);
  expectError(
      [&] {
        rectified_only.needsRectification({1242, 375}, "the image L.png", PairInput::kUnrectified);
      },
      {path, "cannot rectify"});
}

TEST(CalibrationFile, KittiErrorsNameTheFileAndTheKey)
{
  const TempDir dir;
  const auto read = [&](const std::string& text) {
    const std::string path = writeText(dir, "calib_cam_to_cam.txt", text);
    return [path] { readCalibrationFile(path); };
  };
  const std::string path = dir.file("calib_cam_to_cam.txt");
  expectError(read(kittiWith("P_rect_03", "")), {path, "no P_rect_03 line"});
  expectError(read(kittiWith("P_rect_03", "P_rect_03: 7.215377e+02 0 6.095593e+02")),
              {path, "P_rect_03 has 3 numbers, expected 12"});
  expectError(read(kittiWith("S_rect_02", "S_rect_02: 1.242000e+03 abc")), {path, "S_rect_02: 'abc' is not a number"});
  expectError(read(kittiWith("S_rect_02", "S_rect_02: 1.242000e+03 nan")), {path, "S_rect_02 has a non-finite value"});
  expectError(read(kittiWith("S_rect_02", "S_rect_02: 0 3.750000e+02")), {path, "S_rect_02 0x375"});
  expectError(read(kittiWith("P_rect_02",
                             "P_rect_02: -7.215377e+02 0 6.095593e+02 4.485728e+01 0 7.215377e+02 "
                             "1.728540e+02 0 0 0 1 0")),
              {path, "P_rect_02 has a focal length <= 0"});
  // Cameras 2 and 3 swapped: the right camera would be on the left.
  const auto line = [](const std::string& key) {
    const std::string text = kKittiText;
    const size_t start = text.find(key + ":") + key.size() + 1;
    return text.substr(start, text.find('\n', start) - start);
  };
  std::string swapped = kittiWith("P_rect_02", "P_rect_02:" + line("P_rect_03"));
  swapped.replace(swapped.rfind("P_rect_03:"), std::string::npos, "P_rect_03:" + line("P_rect_02") + "\n");
  expectError(read(swapped), {path, "baseline from P_rect_02 and P_rect_03 is negative", "swap the cameras"});
  expectError(read(kittiWith("R_rect_02", "R_rect_02: 2 0 0 0 1 0 0 0 1")), {path, "R_rect_02 is not a rotation"});
}

// ---- OpenCV FileStorage ----

// A synthetic stereo rig: two distorted cameras 25 cm apart, slightly rotated against each other.
struct Rig
{
  cv::Size size{640, 480};
  cv::Matx33d k1{600, 0, 318, 0, 602, 243, 0, 0, 1};
  cv::Matx33d k2{610, 0, 325, 0, 608, 238, 0, 0, 1};
  std::vector<double> d1{-0.12, 0.05, 0.001, -0.0005, 0.0};
  std::vector<double> d2{-0.10, 0.03, -0.0008, 0.0004, 0.0};
  cv::Vec3d rvec{0.01, -0.015, 0.004};
  cv::Vec3d t{-0.25, 0.004, -0.003};  // metres; camera 2 to the right of camera 1

  cv::Matx33d rotation() const
  {
    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    return r;
  }
};

struct Rectification
{
  cv::Mat r1, r2, p1, p2, q;
};

Rectification stereoRectify(const Rig& rig, double alpha = 0.0)
{
  Rectification out;
  cv::stereoRectify(rig.k1, rig.d1, rig.k2, rig.d2, rig.size, rig.rotation(), rig.t, out.r1, out.r2, out.p1, out.p2,
                    out.q, cv::CALIB_ZERO_DISPARITY, alpha, rig.size);
  return out;
}

enum Keys
{
  kShort,    // K1, D1
  kSample,   // M1, D1 (OpenCV's stereo_calib sample)
  kLongName  // cameraMatrix1, distCoeffs1
};

struct Contents
{
  bool intrinsics = true;
  bool extrinsics = true;      // R, T
  bool rectification = false;  // R1, R2
  bool projections = false;    // P1, P2
  bool q = false;
  bool size = true;
};

std::string writeStorage(const TempDir& dir, const std::string& name, const Rig& rig, Keys keys,
                         const Contents& contents)
{
  const std::string path = dir.file(name);
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  const char* k[3][2] = {{"K1", "K2"}, {"M1", "M2"}, {"cameraMatrix1", "cameraMatrix2"}};
  const char* d[3][2] = {{"D1", "D2"}, {"D1", "D2"}, {"distCoeffs1", "distCoeffs2"}};
  if (contents.intrinsics) {
    fs << k[keys][0] << cv::Mat(rig.k1) << d[keys][0] << cv::Mat(rig.d1).t();
    fs << k[keys][1] << cv::Mat(rig.k2) << d[keys][1] << cv::Mat(rig.d2).t();
  }
  if (contents.extrinsics)
    fs << "R" << cv::Mat(rig.rotation()) << "T" << cv::Mat(rig.t);
  const Rectification r = stereoRectify(rig);
  if (contents.rectification)
    fs << "R1" << r.r1 << "R2" << r.r2;
  if (contents.projections)
    fs << "P1" << r.p1 << "P2" << r.p2;
  if (contents.q)
    fs << "Q" << r.q;
  if (contents.size) {
    if (keys == kShort)
      fs << "image_size" << rig.size;
    else if (keys == kSample)
      fs << "imageSize" << rig.size;
    else
      fs << "image_width" << rig.size.width << "image_height" << rig.size.height;
  }
  return path;
}

void expectCalibration(const StereoCalibration& c, const cv::Mat& p1, const cv::Mat& p2)
{
  EXPECT_NEAR(c.focal_px, p1.at<double>(0, 0), 1e-9);
  EXPECT_NEAR(c.cx_px, p1.at<double>(0, 2), 1e-9);
  EXPECT_NEAR(c.cy_px, p1.at<double>(1, 2), 1e-9);
  EXPECT_NEAR(c.baseline_m, -p2.at<double>(0, 3) / p2.at<double>(0, 0), 1e-12);
}

TEST(CalibrationFile, OpenCvProjectionsQAndRawRigInYamlXmlAndJson)
{
  const TempDir dir;
  const Rig rig;
  const Rectification expected = stereoRectify(rig);
  // The baseline of a rectified rig is the length of T.
  EXPECT_NEAR(-expected.p2.at<double>(0, 3) / expected.p2.at<double>(0, 0), cv::norm(rig.t), 1e-9);
  for (const char* extension : {".yml", ".xml", ".json"}) {
    for (Keys keys : {kShort, kSample, kLongName}) {
      SCOPED_TRACE(std::string(extension) + " key set " + std::to_string(keys));
      const std::string stem = "k" + std::to_string(keys);
      Contents all;
      all.rectification = all.projections = all.q = true;
      const StereoRig full = readCalibrationFile(writeStorage(dir, stem + "_full" + extension, rig, keys, all));
      expectCalibration(full.calibration, expected.p1, expected.p2);
      EXPECT_TRUE(full.rectified_projections);
      EXPECT_EQ(full.rectified_size, rig.size);
      ASSERT_TRUE(full.unrectified.has_value());
      EXPECT_EQ(full.unrectified->image_size, rig.size);
      EXPECT_EQ(full.unrectified->left.camera_matrix, rig.k1);
      EXPECT_EQ(full.unrectified->right.distortion, rig.d2);
      EXPECT_LT(cv::norm(full.unrectified->left.rectifying_rotation - cv::Matx33d(expected.r1)), 1e-12);
      // A raw pair of the cameras' size is rectified; --rectify no takes it as rectified.
      EXPECT_TRUE(full.needsRectification(rig.size, "the image"));
      EXPECT_FALSE(full.needsRectification(rig.size, "the image", PairInput::kRectified));

      Contents projections_only;
      projections_only.intrinsics = projections_only.extrinsics = false;
      projections_only.projections = true;
      const StereoRig p = readCalibrationFile(writeStorage(dir, stem + "_p" + extension, rig, keys, projections_only));
      expectCalibration(p.calibration, expected.p1, expected.p2);
      EXPECT_FALSE(p.unrectified.has_value());
      EXPECT_FALSE(p.needsRectification(rig.size, "the image"));

      Contents q_only = projections_only;
      q_only.projections = false;
      q_only.q = true;
      q_only.size = false;
      const StereoRig q = readCalibrationFile(writeStorage(dir, stem + "_q" + extension, rig, keys, q_only));
      expectCalibration(q.calibration, expected.p1, expected.p2);
      EXPECT_TRUE(q.rectified_size.empty());
      EXPECT_FALSE(q.needsRectification({100, 50}, "the image"));  // no size to check against

      const StereoRig raw = readCalibrationFile(writeStorage(dir, stem + "_raw" + extension, rig, keys, Contents{}));
      expectCalibration(raw.calibration, expected.p1, expected.p2);
      EXPECT_FALSE(raw.rectified_projections);
      ASSERT_TRUE(raw.unrectified.has_value());
      EXPECT_TRUE(raw.needsRectification(rig.size, "the image"));
      expectError([&] { raw.needsRectification(rig.size, "the image", PairInput::kRectified); },
                  {"no rectified projections"});
    }
  }
}

TEST(CalibrationFile, OpenCvAlphaAndListsOfNumbers)
{
  const TempDir dir;
  const Rig rig;
  const std::string path = writeStorage(dir, "raw.yml", rig, kShort, Contents{});
  for (double alpha : {0.0, 1.0}) {
    const StereoRig read = readOpenCvCalibration(path, alpha);
    const Rectification expected = stereoRectify(rig, alpha);
    expectCalibration(read.calibration, expected.p1, expected.p2);
  }
  EXPECT_GT(readOpenCvCalibration(path, 0.0).calibration.focal_px,
            readOpenCvCalibration(path, 1.0).calibration.focal_px);  // alpha 0 zooms in on the valid pixels
  // Hand-written YAML: plain lists, a Rodrigues vector for R.
  const std::string text =
      "%YAML:1.0\n---\n"
      "K1: [600, 0, 318, 0, 602, 243, 0, 0, 1]\n"
      "D1: [-0.12, 0.05, 0.001, -0.0005, 0.0]\n"
      "K2: [[610, 0, 325], [0, 608, 238], [0, 0, 1]]\n"
      "D2: [-0.10, 0.03, -0.0008, 0.0004, 0.0]\n"
      "R: [0.01, -0.015, 0.004]\n"
      "T: [-0.25, 0.004, -0.003]\n"
      "image_size: [640, 480]\n";
  const StereoRig listed = readCalibrationFile(writeText(dir, "listed.yaml", text));
  const Rectification expected = stereoRectify(rig);
  expectCalibration(listed.calibration, expected.p1, expected.p2);
}

TEST(CalibrationFile, ErrorsNameTheFileAndTheProblem)
{
  const TempDir dir;
  const Rig rig;
  const std::string missing = dir.file("missing.yml");
  expectError<IoError>([&] { readCalibrationFile(missing); }, {missing, "not found"});
  expectError<IoError>([&] { readCalibrationFile(dir.path().string()); }, {dir.path().string(), "not a regular file"});
  for (const char* text : {"", "hello world\n", "1 2 3 4\n"}) {
    const std::string path = writeText(dir, "neither.txt", text);
    expectError([&] { readCalibrationFile(path); },
                {path, "neither a KITTI calib_cam_to_cam.txt", "nor an OpenCV FileStorage file"});
  }
  const auto yaml = [&](const std::string& body) {
    const std::string path = writeText(dir, "calib.yml", "%YAML:1.0\n---\n" + body);
    return [path] { readCalibrationFile(path); };
  };
  const std::string path = dir.file("calib.yml");
  expectError(yaml("K1: [1, 2\n"), {path, "not a valid OpenCV FileStorage file"});
  expectError(yaml("K1: [600, 0, 318, 0, 602, 243, 0, 0, 1]\n"),
              {path, "missing K2, R, T, image_size", "no rectified projections"});
  expectError(yaml("K1: [600, 0, 318, 0, 602, 243, 0, 0, 1]\nM1: [600, 0, 318, 0, 602, 243, 0, 0, 1]\n"),
              {path, "both K1 and M1"});
  expectError(yaml("K1: [600, 0, 318, 0, .nan, 243, 0, 0, 1]\n"), {path, "K1 has a non-finite value"});
  expectError(yaml("K1: [-600, 0, 318, 0, 602, 243, 0, 0, 1]\n"), {path, "K1 is not a camera matrix"});
  expectError(yaml("K1: [600, 0, 318, 0, 602, 243]\n"), {path, "K1 is 6x1, expected 3x3"});
  expectError(yaml("D1: [0.1, 0.2, 0.3]\n"), {path, "D1 has 3 coefficients"});
  expectError(yaml("P1: [500, 0, 250, 0, 0, 500, 150, 0, 0, 0, 1, 0]\n"), {path, "P1 is given without P2"});
  expectError(yaml("image_width: 640\n"), {path, "image_width given without image_height"});
  expectError(yaml("image_size: [640, -480]\n"), {path, "image_size 640x-480 is not a positive image size"});
  expectError(yaml("R: [1, 0, 0, 0, 1, 0, 0, 0, 2]\n"), {path, "R is not a rotation"});
  // Rectified projections of a pair whose second camera is on the left, or not on one row, or offset in cx.
  expectError(yaml("P1: [500, 0, 250, 0, 0, 500, 150, 0, 0, 0, 1, 0]\n"
                   "P2: [500, 0, 250, 60, 0, 500, 150, 0, 0, 0, 1, 0]\n"),
              {path, "negative", "swap the cameras"});
  expectError(yaml("P1: [500, 0, 250, 0, 0, 500, 150, 0, 0, 0, 1, 0]\n"
                   "P2: [500, 0, 250, 0, 0, 500, 150, -60, 0, 0, 1, 0]\n"),
              {path, "vertical stereo rigs are not supported"});
  expectError(yaml("P1: [500, 0, 250, 0, 0, 500, 150, 0, 0, 0, 1, 0]\n"
                   "P2: [500, 0, 262, -60, 0, 500, 150, 0, 0, 0, 1, 0]\n"),
              {path, "different cx", "CALIB_ZERO_DISPARITY"});
  expectError(yaml("Q: [1, 0, 0, -250, 0, 1, 0, -150, 0, 0, 0, 500, 0, 0, -8.33, 0]\n"), {path, "Q(3,2)"});
  expectError(yaml("Q: [1, 0, 0, -250, 0, 1, 0, -150, 0, 0, 0, 500, 0, 0, 8.33, 100]\n"),
              {path, "Q(3,3)", "CALIB_ZERO_DISPARITY"});
  // Unrectified rigs: the second camera on the left, and one above the first.
  Rig swapped;
  swapped.t = {0.25, 0.0, 0.0};
  const std::string swapped_path = writeStorage(dir, "swapped.yml", swapped, kShort, Contents{});
  expectError([&] { readCalibrationFile(swapped_path); }, {swapped_path, "negative"});
  Rig vertical;
  vertical.t = {0.0, -0.25, 0.0};
  const std::string vertical_path = writeStorage(dir, "vertical.yml", vertical, kShort, Contents{});
  expectError([&] { readCalibrationFile(vertical_path); }, {vertical_path, "vertical"});
  // The frame's size must be the calibration's.
  const StereoRig read = readCalibrationFile(writeStorage(dir, "good.yml", rig, kShort, Contents{}));
  expectError(
      [&] {
        read.needsRectification({320, 240}, "the image x.png");
      },
      {dir.file("good.yml") + ": image size 640x480 but the image x.png is 320x240"});
}

// ---- rectification ----

// A 16-bit image black but for a Gaussian blob (σ 1.5 px) at each of `points`.
cv::Mat renderBlobs(const cv::Size& size, const std::vector<cv::Point2d>& points)
{
  cv::Mat image(size, CV_16UC1, cv::Scalar(0));
  constexpr double kSigmaPx = 1.5;
  constexpr int kRadiusPx = 6;
  for (const cv::Point2d& p : points)
    for (int v = static_cast<int>(p.y) - kRadiusPx; v <= static_cast<int>(p.y) + kRadiusPx; ++v)
      for (int u = static_cast<int>(p.x) - kRadiusPx; u <= static_cast<int>(p.x) + kRadiusPx; ++u) {
        if (u < 0 || v < 0 || u >= size.width || v >= size.height)
          continue;
        const double r2 = (u - p.x) * (u - p.x) + (v - p.y) * (v - p.y);
        image.at<uint16_t>(v, u) +=
            static_cast<uint16_t>(std::lround(60000.0 * std::exp(-r2 / (2 * kSigmaPx * kSigmaPx))));
      }
  return image;
}

// Intensity-weighted centroid of the 13x13 window around `guess`.
cv::Point2d centroid(const cv::Mat& image, const cv::Point2d& guess)
{
  double sum = 0.0, su = 0.0, sv = 0.0;
  for (int v = static_cast<int>(std::lround(guess.y)) - 6; v <= static_cast<int>(std::lround(guess.y)) + 6; ++v)
    for (int u = static_cast<int>(std::lround(guess.x)) - 6; u <= static_cast<int>(std::lround(guess.x)) + 6; ++u) {
      const double w = image.at<uint16_t>(v, u);
      sum += w;
      su += w * u;
      sv += w * v;
    }
  return {su / sum, sv / sum};
}

// Points seen by both cameras of `rig`, rendered into its raw images, rectified with the calibration read back from
// `rig_file`: each must land on one row of both rectified images, at the disparity f·B/Z of its depth, and
// back-project to where it is.
void expectRectifiedCorrespondences(const Rig& rig, const StereoRig& read)
{
  ASSERT_TRUE(read.unrectified.has_value());
  // A 3x3 grid of viewing directions per depth, each depth's grid shifted so that no two blobs overlap.
  std::vector<cv::Point3d> points;
  const double depths_m[] = {2.5, 6.0, 15.0};
  for (int k = 0; k < 3; ++k)
    for (double x : {-0.35, 0.0, 0.3})
      for (double y : {-0.25, 0.0, 0.25}) {
        const double z = depths_m[k];
        points.emplace_back((x + 0.07 * k) * z, (y + 0.05 * k) * z, z);
      }
  std::vector<cv::Point2d> left_px, right_px;
  cv::projectPoints(points, cv::Vec3d(), cv::Vec3d(), rig.k1, rig.d1, left_px);
  cv::projectPoints(points, rig.rvec, rig.t, rig.k2, rig.d2, right_px);
  const StereoRectifier rectifier(read);
  EXPECT_EQ(rectifier.inputSize(), rig.size);
  const StereoPair rectified = rectifier.rectify(renderBlobs(rig.size, left_px), renderBlobs(rig.size, right_px));
  ASSERT_EQ(rectified.left.size(), rectifier.rectifiedSize());
  ASSERT_EQ(rectified.right.type(), CV_16UC1);

  const StereoCalibration& c = read.calibration;
  const cv::Matx33d r1 = read.unrectified->left.rectifying_rotation;
  for (size_t i = 0; i < points.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    const cv::Vec3d x = r1 * cv::Vec3d(points[i].x, points[i].y, points[i].z);  // in the rectified left frame
    const double expected_disparity = c.focalBaseline() / x[2];
    const cv::Point2d expected_left(c.focal_px * x[0] / x[2] + c.cx_px, c.focal_px * x[1] / x[2] + c.cy_px);
    const cv::Point2d l = centroid(rectified.left, expected_left);
    const cv::Point2d r = centroid(rectified.right, expected_left - cv::Point2d(expected_disparity, 0));
    EXPECT_NEAR(l.x, expected_left.x, 0.1);
    EXPECT_NEAR(l.y, expected_left.y, 0.1);
    EXPECT_NEAR(r.y, l.y, 0.1) << "not on one row";
    const double disparity = l.x - r.x;
    EXPECT_NEAR(disparity, expected_disparity, 0.1);
    // Back-projected with the calibration read from the file, in the camera-1 frame: the point itself.
    const double z = c.focalBaseline() / disparity;
    const cv::Vec3d back = r1.t() * cv::Vec3d((l.x - c.cx_px) * z / c.focal_px, (l.y - c.cy_px) * z / c.focal_px, z);
    EXPECT_LT(cv::norm(back - cv::Vec3d(points[i].x, points[i].y, points[i].z)), 0.01 * points[i].z);
  }
}

TEST(StereoRectifier, RawYamlRigGivesRowAlignedPointsAtTheirDisparity)
{
  const TempDir dir;
  const Rig rig;
  expectRectifiedCorrespondences(rig, readCalibrationFile(writeStorage(dir, "raw.yml", rig, kShort, Contents{})));
  Contents full;
  full.rectification = full.projections = true;
  expectRectifiedCorrespondences(rig, readCalibrationFile(writeStorage(dir, "full.xml", rig, kLongName, full)));
}

TEST(StereoRectifier, KittiRawCamerasGiveRowAlignedPoints)
{
  // The same rig as KITTI would write it: camera 2 = camera 1 of OpenCV, P_rect_02 without translation.
  const TempDir dir;
  const Rig rig;
  const Rectification r = stereoRectify(rig);
  const auto line = [](const std::string& key, const cv::Mat& m) {
    std::string text = key + ":";
    char number[32];
    for (auto it = m.begin<double>(); it != m.end<double>(); ++it) {
      std::snprintf(number, sizeof number, " %.12e", *it);
      text += number;
    }
    return text + "\n";
  };
  const cv::Mat size = (cv::Mat_<double>(1, 2) << rig.size.width, rig.size.height);
  const std::string text = "calib_time: 09-Jan-2012 13:57:47\n" + line("S_02", size) + line("K_02", cv::Mat(rig.k1)) +
                           line("D_02", cv::Mat(rig.d1)) + line("S_rect_02", size) + line("R_rect_02", r.r1) +
                           line("P_rect_02", r.p1) + line("S_03", size) + line("K_03", cv::Mat(rig.k2)) +
                           line("D_03", cv::Mat(rig.d2)) + line("S_rect_03", size) + line("R_rect_03", r.r2) +
                           line("P_rect_03", r.p2);
  const StereoRig read = readCalibrationFile(writeText(dir, "calib_cam_to_cam.txt", text));
  expectCalibration(read.calibration, r.p1, r.p2);
  expectRectifiedCorrespondences(rig, read);
}

TEST(StereoRectifier, ColourImagesKeepTheirType)
{
  const TempDir dir;
  const Rig rig;
  const StereoRectifier rectifier(readCalibrationFile(writeStorage(dir, "raw.yml", rig, kShort, Contents{})));
  const cv::Mat colour(rig.size, CV_8UC3, cv::Scalar(10, 120, 250));
  const StereoPair pair = rectifier.rectify(colour, colour);
  EXPECT_EQ(pair.left.type(), CV_8UC3);
  // Alpha 0: every rectified pixel comes from inside the source image, so nothing is black.
  EXPECT_EQ(pair.left.at<cv::Vec3b>(240, 320), cv::Vec3b(10, 120, 250));
  EXPECT_EQ(cv::countNonZero(pair.right.reshape(1) == 0), 0);
  EXPECT_EQ(rectifier.rectifyLeft(colour).type(), CV_8UC3);
}

TEST(StereoRectifier, RefusesWhatItCannotRectify)
{
  const TempDir dir;
  const Rig rig;
  Contents projections_only;
  projections_only.intrinsics = projections_only.extrinsics = false;
  projections_only.projections = true;
  const std::string path = writeStorage(dir, "p.yml", rig, kShort, projections_only);
  expectError([&] { StereoRectifier(readCalibrationFile(path)); }, {path, "cannot rectify"});
  const std::string raw_path = writeStorage(dir, "raw.yml", rig, kShort, Contents{});
  const StereoRectifier rectifier(readCalibrationFile(raw_path));
  const cv::Mat gray(rig.size, CV_8UC1, cv::Scalar(9));
  expectError([&] { rectifier.rectify(gray, cv::Mat(240, 320, CV_8UC1)); },
              {"right image is 320x240", raw_path, "640x480"});
  expectError([&] { rectifier.rectify(gray, cv::Mat(rig.size, CV_8UC3)); }, {"differ in type"});
  expectError([&] { rectifier.rectifyLeft(cv::Mat()); }, {"left image is empty"});
  expectError([&] { rectifier.rectifyLeft(cv::Mat(rig.size, CV_32FC1)); }, {"8- or 16-bit"});
}

}  // namespace
}  // namespace facade
