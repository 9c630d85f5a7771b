#include "facade/stereo_rectification.h"

#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "facade/errors.h"

namespace facade {
namespace {

std::string sizeText(const cv::Size& size)
{
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

void initMaps(const UnrectifiedCamera& camera, const UnrectifiedRig& rig, cv::Mat& map_xy, cv::Mat& map_fraction)
{
  cv::initUndistortRectifyMap(camera.camera_matrix, camera.distortion, camera.rectifying_rotation,
                              rig.rectified_camera_matrix, rig.rectified_size, CV_16SC2, map_xy, map_fraction);
}

}  // namespace

StereoRectifier::StereoRectifier(const StereoRig& rig)
    : calibration_(rig.calibration), source_(rig.source.empty() ? std::string("calibration") : rig.source)
{
  if (!rig.unrectified)
    throw InputError(source_ +
                     ": cannot rectify: the calibration does not describe the cameras before rectification (K, D, "
                     "R1 and R2 or R and T, image size)");
  const UnrectifiedRig& raw = *rig.unrectified;
  if (raw.image_size.empty() || raw.rectified_size.empty())
    throw InputError(source_ + ": cannot rectify: image size " + sizeText(raw.image_size) + ", rectified size " +
                     sizeText(raw.rectified_size));
  input_size_ = raw.image_size;
  rectified_size_ = raw.rectified_size;
  try {
    initMaps(raw.left, raw, left_map_xy_, left_map_fraction_);
    initMaps(raw.right, raw, right_map_xy_, right_map_fraction_);
  } catch (const cv::Exception& e) {
    throw InputError(source_ + ": cannot compute the rectification maps: " + e.err);
  }
}

cv::Mat StereoRectifier::remap(const cv::Mat& image, const cv::Mat& map_xy, const cv::Mat& map_fraction,
                               const char* which) const
{
  const std::string what = std::string("StereoRectifier: the ") + which + " image";
  if (image.empty())
    throw InputError(what + " is empty");
  if (image.size() != input_size_)
    throw InputError(what + " is " + sizeText(image.size()) + " but " + source_ + " is for " + sizeText(input_size_) +
                     " images");
  const int channels = image.channels();
  if (!(image.depth() == CV_8U || image.depth() == CV_16U) || !(channels == 1 || channels == 3 || channels == 4))
    throw InputError(what + " must be 8- or 16-bit with 1, 3 or 4 channels");
  cv::Mat rectified;
  cv::remap(image, rectified, map_xy, map_fraction, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return rectified;
}

StereoPair StereoRectifier::rectify(const cv::Mat& left, const cv::Mat& right) const
{
  if (left.type() != right.type() && !left.empty() && !right.empty())
    throw InputError("StereoRectifier: the left and right images differ in type (" + std::to_string(left.channels()) +
                     " and " + std::to_string(right.channels()) + " channels, or bit depth)");
  return {rectifyLeft(left), rectifyRight(right)};
}

cv::Mat StereoRectifier::rectifyLeft(const cv::Mat& image) const
{
  return remap(image, left_map_xy_, left_map_fraction_, "left");
}

cv::Mat StereoRectifier::rectifyRight(const cv::Mat& image) const
{
  return remap(image, right_map_xy_, right_map_fraction_, "right");
}

}  // namespace facade
