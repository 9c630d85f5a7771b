#pragma once
// The size of an image file from its header alone (private to libfacade; io.h's readImageSize and the readers'
// pixel limit use it): PNG, PBM / PGM / PPM, JPEG and BMP.

#include <optional>
#include <string>

#include <opencv2/core/types.hpp>

namespace facade::detail {

/// W×H from the first bytes of an image file, or nullopt for another format or a header cut short or malformed.
/// Sizes that do not fit an int are clamped to INT_MAX (still over any limit).
std::optional<cv::Size> imageSizeFromHeader(const std::string& bytes);

/// Whether \p bytes start as a PBM / PGM / PPM file: "P1".."P6" and a whitespace byte.
bool isPnm(const std::string& bytes);

}  // namespace facade::detail
