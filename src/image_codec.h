#pragma once
// PNG and PBM / PGM / PPM decoding and PNG encoding without OpenCV's imgcodecs (private to libfacade; io.cpp's
// readers and writers use it). imgcodecs pulls in ~140 shared libraries (GDAL, GDCM, ...) whose loading costs an
// app 100+ ms before main(); PNG goes through libpng directly, PNM through a small reader, and the other formats
// OpenCV reads (JPEG, BMP, TIFF, ...) through imgcodecs loaded on first use (imgcodecs_plugin.cpp).

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace facade::detail {

/// A PNG file decoded as cv::imdecode(..., cv::IMREAD_UNCHANGED) decodes it: 8- or 16-bit samples (1, 2 and 4-bit
/// gray expanded to 8), gray as 1 channel, gray + alpha as BGRA, RGB and palette as BGR (BGRA with a tRNS chunk),
/// RGBA as BGRA. Throws std::runtime_error with libpng's message when the data is not a complete PNG.
cv::Mat decodePng(const std::string& bytes);

/// A PBM / PGM / PPM file (P1-P6) decoded as OpenCV's PxM decoder does: PBM as 8-bit 0 / 255, PGM as 1 channel and
/// PPM as BGR, 8-bit up to a maxval of 255 and 16-bit above it (binary samples big-endian), the values as stored
/// but for ASCII 8-bit samples, scaled to 0..255 (v · 255 / maxval, rounded down) as OpenCV scales them.
/// Throws std::runtime_error naming what is wrong (a malformed header, a sample above maxval, data cut short).
cv::Mat decodePnm(const std::string& bytes);

/// \p image (8- or 16-bit; 1, 3 = BGR or 4 = BGRA channels) as a PNG file, with the settings of OpenCV's encoder
/// (zlib level 1, run-length strategy, the Sub filter). Throws std::runtime_error for another type.
std::vector<unsigned char> encodePng(const cv::Mat& image);

/// Any other image format OpenCV reads, by cv::imdecode in the imgcodecs plugin (libfacade_imgcodecs.so, next to
/// libfacade), loaded on the first call. An empty Mat when OpenCV cannot decode the bytes; std::runtime_error when
/// the plugin cannot be loaded.
cv::Mat decodeWithImgcodecs(const std::string& bytes);

}  // namespace facade::detail
