#pragma once
/// \file dataset.h
/// \brief The dataset folder of docs/design.md (docs/dataset.md): `dataset.json` and per frame NAME_image.png,
/// NAME_disparity.png or NAME_right.png, NAME_building.png, NAME_facades.png, NAME_truth.json, and for real frames
/// NAME_classes.png (Cityscapes label ids) and NAME_disparity_truth.png (e.g. KITTI's LiDAR disparity).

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
  std::string classes;          ///< NAME_classes.png
  std::string disparity_truth;  ///< NAME_disparity_truth.png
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
  cv::Mat classes;             ///< CV_8UC1 Cityscapes label ids (11 = building), empty without NAME_classes.png
  cv::Mat disparity_truth_px;  ///< CV_32FC1 ground-truth disparity, NaN where none, empty without the file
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
  /// The frames have no disparity and no right image (dataset.json "appearance_only": true): labelled images for
  /// the appearance side of the classifier; readFrame() gives an all-NaN disparity.
  bool appearance_only = false;
  /// How NAME_disparity_truth.png encodes disparity ("truth_disparity_scale", default 256 as KITTI; 0 invalid).
  DisparityEncoding truth_encoding{256.0, 0};
  std::vector<DatasetFrameFiles> frames;

  /// \brief Reads \p folder/dataset.json and checks that every frame's required files exist. Throws
  /// facade::IoError when dataset.json cannot be read and facade::InputError naming the file for a malformed
  /// dataset.json (wrong format tag, missing or mistyped field, no frames, a frame named twice) or a missing
  /// NAME_image.png or disparity (neither NAME_disparity.png nor NAME_right.png).
  static Dataset load(const std::string& folder);

  /// \brief Reads frame \p index (the image in colour when \p color, for colour features: a gray image file is then
  /// facade::InputError naming it); facade::InputError naming the file whose size differs from the image's, or a
  /// NAME_truth.json that is malformed or has no plane for a facade id of NAME_facades.png. Without
  /// NAME_disparity.png the disparity is StereoMatcher's on the pair (StereoMatcher::Options::forCalibration when
  /// the dataset is calibrated), end to end as on a robot.
  DatasetFrame readFrame(std::size_t index, bool color = false) const;

  /// \brief Throws facade::InputError naming the first frame without NAME_building.png (training and scoring the
  /// classifier need them).
  void requireBuildingLabels() const;
};

/// \brief Writes \p folder/dataset.json for \p frames (temporary name, then rename). Write it after the frames' files,
/// so that a folder whose writing failed half-way is not taken for a dataset. "appearance_only" and
/// "truth_disparity_scale" are written only when set.
void writeDatasetJson(const std::string& folder, const DisparityEncoding& encoding,
                      const std::optional<StereoCalibration>& calibration, const std::vector<std::string>& frames,
                      bool appearance_only = false, std::optional<double> truth_disparity_scale = std::nullopt);

/// \brief KITTI 2015's camera 2 as ../shared/data/README.md gives it: f = 721.5377 px, B = 0.5327 m,
/// cx = 609.5593, cy = 172.854.
StereoCalibration kittiCalibration();

/// \brief Which KITTI frames convertKitti() takes, and the camera.
struct KittiConversion
{
  StereoCalibration calibration = kittiCalibration();
  std::vector<std::string> only;     ///< frame names to take (empty: all)
  std::vector<std::string> exclude;  ///< frame names to leave out (e.g. a validation slice)
};

/// \brief Turns a folder of KITTI frames laid out as ../shared/data/kitti2015 or kitti2015-semantic into a dataset
/// folder. A frame is NAME_left_rgb.png or NAME_left_gray.png with NAME_building_mask.png; it becomes
/// NAME_image.png (the colour image when there is one), NAME_right.png (NAME_right_rgb.png beside a colour image,
/// else NAME_right_gray.png), NAME_building.png, NAME_classes.png (from NAME_semantic_approx.png) and
/// NAME_disparity_truth.png (from NAME_disp_gt_u16.png, 1/256 px), each when there; no disparity file: it is
/// computed from the pair when a frame is read. A folder with no right image at all becomes an appearance-only
/// dataset. Returns the frame names, sorted. facade::InputError when the folder holds no such frames, a frame
/// lacks its mask, some frames have a right image and others not, or a name in `only` / `exclude` is not a frame;
/// facade::IoError when a file cannot be read or written. Everything is checked before anything is written.
std::vector<std::string> convertKitti(const std::string& kitti_folder, const std::string& out_folder,
                                      const KittiConversion& conversion = {});

}  // namespace facade
