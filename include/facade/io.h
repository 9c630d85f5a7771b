#pragma once
/// \file io.h
/// \brief Reading and validating images, disparity, label and probability maps; writing PNG and JSON outputs (PCD:
/// pcd_io.h, in the facade_pcd library).
///
/// Every reader throws facade::IoError when a file cannot be opened or decoded (missing, truncated, not an image)
/// and facade::InputError when it decodes but is the wrong kind (channel count, bit depth, size); the message starts
/// with the path. Every writer writes to a temporary name beside the target and renames it, so a failed write never
/// leaves a partial file under the target name.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"
#include "facade/plane.h"

namespace facade {

/// \brief The readers' limit on the size of an image, in pixels (width × height), so that a huge or lying file fails
/// with a clear error instead of exhausting memory: a larger image is facade::InputError naming its size and the
/// limit, found from the file's header before decoding (PNG, PBM / PGM / PPM, JPEG, BMP; other formats once
/// decoded). One setting for the process (the apps' --max-pixels); 0 means no limit of ours (OpenCV's own stays).
constexpr std::size_t kDefaultMaxImagePixels = 16'000'000;
std::size_t maxImagePixels();
void setMaxImagePixels(std::size_t pixels);

/// \brief W×H of an image file from its header alone, without decoding it (PNG, PBM / PGM / PPM, JPEG, BMP);
/// nullopt for another format or a header cut short. facade::IoError when the file cannot be read.
std::optional<cv::Size> readImageSize(const std::string& path);

/// \brief An image file decoded as stored: 8- or 16-bit, 1, 3 (BGR) or 4 (BGRA) channels, as
/// cv::imread(path, cv::IMREAD_UNCHANGED) gives it. PNG through libpng and PBM / PGM / PPM through a reader of ours;
/// other formats (JPEG, BMP, TIFF, ...) through OpenCV's imgcodecs, loaded on first use (libfacade_imgcodecs.so).
/// facade::IoError when the file cannot be read or decoded, facade::InputError beyond maxImagePixels().
cv::Mat readStoredImage(const std::string& path);

/// \brief How raw disparity values in a file map to pixels: `D = raw / disparity_scale`, `raw == invalid_value`
/// (and any D <= 0) is invalid.
struct DisparityEncoding
{
  double disparity_scale = 16.0;  ///< raw units per pixel of disparity (16 = StereoSGBM's fixed point, 256 = KITTI)
  int invalid_value = 0;          ///< raw value meaning "no disparity"
};

/// \brief Reads an 8- or 16-bit image, 1, 3 or 4 channels, and returns it as CV_8UC1 gray (16-bit is scaled by 1/257).
cv::Mat readGrayImage(const std::string& path);

/// \brief What readColorImage does with a gray file.
enum class GrayImage
{
  kReplicate,  ///< its one channel three times
  kReject      ///< facade::InputError naming the file: colour was asked for and the file has none
};

/// \brief Reads an 8- or 16-bit image, 1, 3 or 4 channels, and returns it as CV_8UC3 BGR (gray as \p gray says,
/// alpha dropped, 16-bit scaled by 1/257): the input of colour features.
cv::Mat readColorImage(const std::string& path, GrayImage gray = GrayImage::kReplicate);

/// \brief One decode for both: readGrayImage(path) as \p gray and, when the file has colour (3 or 4 channels),
/// readColorImage(path) as \p color (empty for a gray file). The same pixels as the two calls, half the decoding.
struct GrayAndColorImage
{
  cv::Mat gray;   ///< CV_8UC1
  cv::Mat color;  ///< CV_8UC3 BGR, or empty
};
GrayAndColorImage readGrayAndColorImage(const std::string& path);

/// \brief Reads a 1-channel 8- or 16-bit PNG/PGM disparity map; returns CV_32F pixels with NaN where invalid.
cv::Mat readDisparity(const std::string& path, const DisparityEncoding& encoding = {});

/// \brief Writes CV_32F disparity (NaN / <= 0 invalid) as a 16-bit PNG in \p encoding; throws facade::InputError
/// when a value does not fit in 16 bits at this scale.
///
/// raw = round(D · disparity_scale). A valid disparity whose raw value would read back as invalid (0, or
/// invalid_value) is written one raw unit away from it: up, or down when invalid_value is 65535.
void writeDisparity(const std::string& path, const cv::Mat& disparity_px, const DisparityEncoding& encoding = {});

/// \brief Reads an 8- or 16-bit 1-channel label map (facade ids) as CV_16UC1.
cv::Mat readLabelMap(const std::string& path);

/// \brief Reads a 1-channel 8-bit mask as CV_8UC1 with values 0 / 255 (any non-zero value becomes 255).
cv::Mat readMask(const std::string& path);

/// \brief Reads a 1-channel 8-bit class map (e.g. Cityscapes label ids) as CV_8UC1, values unchanged.
cv::Mat readClassMap(const std::string& path);

/// \brief Reads a probability map: 8-bit p = v/255 or 16-bit p = v/65535, 1 channel; returns CV_32F in [0, 1].
cv::Mat readProbabilityMap(const std::string& path);

/// \brief Writes CV_32F probabilities in [0, 1] as an 8-bit PNG (p·255, rounded).
void writeProbabilityMap(const std::string& path, const cv::Mat& probability);

/// \brief Writes any 8-bit (1, 3 or 4 channels) or 16-bit (1 channel) image as PNG.
void writePng(const std::string& path, const cv::Mat& image);

/// \brief Throws facade::InputError "<path>: size WxH does not match ... WxH" when \p image is not \p expected in size.
void requireSize(const cv::Mat& image, const cv::Size& expected, const std::string& path,
                 const std::string& expected_what);

/// \brief Throws facade::IoError "<path>: file not found" or "<path>: not a regular file".
void requireRegularFile(const std::string& path);

/// \brief Calls \p write_temp with a temporary name beside \p path (`<path>.tmp-<pid>`), then renames that file
/// to \p path, so that \p path never holds a partial file. When \p write_temp throws a std::exception (saying what
/// failed) or the rename fails, the temporary file is removed and facade::IoError "<path>: cannot write: ..." is
/// thrown. Every writer here and in pcd_io.h writes through it.
void writeAtomically(const std::string& path, const std::function<void(const std::string& temp)>& write_temp);

/// \brief Writes \p content to \p path, byte for byte (binary content too: pcd_writer.h's files), through a
/// temporary file and a rename.
void writeTextFile(const std::string& path, const std::string& content);

/// \brief Writes to \p path, through writeAtomically, the bytes \p produce hands to the sink it is given, chunk by
/// chunk: a file written as it is made, never held in memory whole. After a failed write the sink takes no more,
/// and facade::IoError names the path and the system's reason.
using ByteSink = std::function<void(const void* data, std::size_t size)>;
void writeChunks(const std::string& path, const std::function<void(const ByteSink& put)>& produce);

/// \brief One plane of planes.json (docs/design.md, "Files"): its estimate (disparity_plane, covariance and
/// residual_rms_px, null in the file where not measured) and what the file derives from it, computed on writing
/// from the plane and the document's depth_scale and calibration (normal_uvd; normal_metric and distance_m).
struct PlaneRecord : PlaneEstimate
{
  int id = 0;
  int inliers = 0;            ///< pixels of the plane's fit (facade_planes: its support)
  std::optional<int> pixels;  ///< pixels labelled with this plane (facade_detect only)
};

/// \brief The whole planes.json document.
struct PlanesDocument
{
  int width = 0;
  int height = 0;
  DisparityEncoding encoding;
  double depth_scale = 1.0;
  std::string preset;
  unsigned seed = 0;
  std::optional<StereoCalibration> calibration;
  std::vector<PlaneRecord> planes;
};

/// \brief Writes planes.json exactly as docs/design.md ("Files") lists ("format": "facade-planes/1"); numbers are
/// printed with round-trip precision so the same result gives the same bytes.
void writePlanesJson(const std::string& path, const PlanesDocument& document);
/// \brief Reads planes.json back; throws facade::InputError naming the file and the field on malformed content.
PlanesDocument readPlanesJson(const std::string& path);

/// \brief Writes timing.json: {"format": "facade-timing/1", "stages_ms": {name: ms, ...}} in the given order.
void writeTimingJson(const std::string& path, const std::vector<std::pair<std::string, double>>& stages_ms);

}  // namespace facade
