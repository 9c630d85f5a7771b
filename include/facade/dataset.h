#pragma once
/// \file dataset.h
/// \brief The dataset folder of DESIGN.md (docs/dataset.md): `dataset.json` and per frame NAME_image.png,
/// NAME_disparity.png or NAME_right.png, NAME_building.png, NAME_facades.png, NAME_truth.json.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"
#include "facade/io.h"
#include "facade/plane.h"

namespace facade {

/// \brief The files of one frame; a path is empty when the file is not there.
struct DatasetFrameFiles
{
  std::string name;
  std::string image;
  std::string disparity;
  std::string right;
  std::string building;
  std::string facades;
  std::string truth;
};

/// \brief One frame read and checked: every map has the image's size.
struct DatasetFrame
{
  std::string name;
  cv::Mat image;         ///< CV_8UC1 gray, or CV_8UC3 BGR when read with `color`
  cv::Mat disparity_px;  ///< CV_32FC1, NaN invalid (from NAME_disparity.png, else StereoSGBM on the pair)
  cv::Mat building;      ///< CV_8UC1 0/255, empty when the frame has no NAME_building.png
  cv::Mat facades;       ///< CV_16UC1 ids, empty when the frame has no NAME_facades.png
  std::map<int, Plane> exact_planes;  ///< facade id → exact disparity plane, from NAME_truth.json (else empty)
};

/// \brief A dataset folder, validated on load.
///
/// \code
/// const facade::Dataset dataset = facade::Dataset::load("scenes/");
/// for (std::size_t i = 0; i < dataset.frames.size(); ++i) {
///   const facade::DatasetFrame frame = dataset.readFrame(i);
///   ...
/// }
/// \endcode
class Dataset
{
public:
  std::string folder;
  DisparityEncoding encoding;
  std::optional<StereoCalibration> calibration;
  std::vector<DatasetFrameFiles> frames;

  /// \brief Reads \p folder/dataset.json and checks that every frame's required files exist. Throws
  /// facade::IoError when dataset.json cannot be read and facade::InputError naming the file for a malformed
  /// dataset.json (wrong format tag, missing or mistyped field, no frames, a frame named twice) or a missing
  /// NAME_image.png or disparity (neither NAME_disparity.png nor NAME_right.png).
  static Dataset load(const std::string& folder);

  /// \brief Reads frame \p index (the image in colour when \p color, for colour features); facade::InputError naming
  /// the file whose size differs from the image's, or a NAME_truth.json that is malformed or has no plane for a
  /// facade id of NAME_facades.png.
  DatasetFrame readFrame(std::size_t index, bool color = false) const;

  /// \brief Throws facade::InputError naming the first frame without NAME_building.png (training and scoring the
  /// classifier need them).
  void requireBuildingLabels() const;
};

/// \brief Writes \p folder/dataset.json for \p frames (temporary name, then rename). Write it after the frames' files,
/// so that a folder whose writing failed half-way is not taken for a dataset.
void writeDatasetJson(const std::string& folder, const DisparityEncoding& encoding,
                      const std::optional<StereoCalibration>& calibration, const std::vector<std::string>& frames);

/// \brief KITTI 2015's camera 2 as ../shared/data/README.md gives it: f = 721.5377 px, B = 0.5327 m,
/// cx = 609.5593, cy = 172.854.
StereoCalibration kittiCalibration();

/// \brief Turns a folder of KITTI frames laid out as ../shared/data/kitti2015 (NAME_left_gray.png,
/// NAME_right_gray.png, NAME_building_mask.png) into a dataset folder: NAME_image.png, NAME_right.png,
/// NAME_disparity.png (StereoMatcher on the pair, 1/16 px, 0 invalid), NAME_building.png, no facade ids, the
/// calibration given. Returns the frame names, sorted. facade::InputError when the folder holds no such frames or a
/// frame lacks its right image or mask; facade::IoError when a file cannot be read or written.
std::vector<std::string> convertKitti(const std::string& kitti_folder, const std::string& out_folder,
                                      const StereoCalibration& calibration = kittiCalibration());

}  // namespace facade
