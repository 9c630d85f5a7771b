#include "facade/io.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "facade/errors.h"
#include "image_codec.h"
#include "image_header.h"

namespace facade {
namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kPlanesFormat = "facade-planes/1";
constexpr const char* kTimingFormat = "facade-timing/1";
constexpr int kMaxRaw16 = 65535;

// ---- reading ----

std::string readFile(const std::string& path)
{
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in)
    throw IoError(path + ": cannot open file: " + std::strerror(errno));
  std::string bytes(static_cast<size_t>(in.tellg()), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
    throw IoError(path + ": cannot read file");
  return bytes;
}

std::atomic<std::size_t> max_image_pixels{kDefaultMaxImagePixels};

void requireWithinLimit(const std::string& path, const cv::Size& size, const char* when)
{
  const std::size_t limit = max_image_pixels.load();
  const auto pixels = static_cast<std::uint64_t>(size.width) * static_cast<std::uint64_t>(size.height);
  if (limit != 0 && pixels > limit)
    throw InputError(path + ": the image is " + std::to_string(size.width) + "x" + std::to_string(size.height) + " (" +
                     std::to_string(pixels) + " px" + when + "), more than the limit of " + std::to_string(limit) +
                     " px (--max-pixels)");
}

cv::Mat decodeImage(const std::string& path)
{
  std::string bytes = readFile(path);
  if (const std::optional<cv::Size> size = detail::imageSizeFromHeader(bytes))
    requireWithinLimit(path, *size, ", from its header");
  cv::Mat image;
  std::string reason;
  try {
    if (detail::isPng(bytes))
      image = detail::decodePng(bytes);
    else if (detail::isPnm(bytes))
      image = detail::decodePnm(bytes);
    else if (!bytes.empty())
      image = detail::decodeWithImgcodecs(bytes);
  } catch (const std::runtime_error& e) {
    reason = e.what();
  }
  if (image.empty())
    throw IoError(path + ": cannot decode image (" + (reason.empty() ? "not a PNG/PGM/... image" : reason) + ")");
  requireWithinLimit(path, image.size(), "");
  return image;
}

std::string formatNumber(double value)
{
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string depthName(int depth)
{
  switch (depth) {
    case CV_8U:
      return "8-bit";
    case CV_8S:
      return "signed 8-bit";
    case CV_16U:
      return "16-bit";
    case CV_16S:
      return "signed 16-bit";
    case CV_32S:
      return "32-bit integer";
    case CV_32F:
      return "32-bit float";
    case CV_64F:
      return "64-bit float";
    case CV_16F:
      return "16-bit float";
    default:
      return "depth " + std::to_string(depth);
  }
}

// What a reader accepts; `expected` is the fix shown to the user.
struct ImageKind
{
  const char* what;
  bool colour;
  bool sixteen_bit;
  const char* expected;
};

const ImageKind kGrayKind{"image", true, true, "an 8- or 16-bit image with 1, 3 or 4 channels"};
const ImageKind kDisparityKind{"disparity map", false, true, "a 1-channel 8- or 16-bit map"};
const ImageKind kLabelKind{"label map", false, true, "a 1-channel 8- or 16-bit map of facade ids"};
const ImageKind kMaskKind{"mask", false, false, "a 1-channel 8-bit mask (non-zero = set)"};
const ImageKind kClassKind{"class map", false, false, "a 1-channel 8-bit map of class ids"};
const ImageKind kProbabilityKind{"probability map", false, true, "a 1-channel 8- or 16-bit map"};

cv::Mat readImage(const std::string& path, const ImageKind& kind)
{
  cv::Mat image = decodeImage(path);
  const int channels = image.channels();
  if (!(channels == 1 || (kind.colour && (channels == 3 || channels == 4))))
    throw InputError(path + ": " + kind.what + " has " + std::to_string(channels) + " channels; expected " +
                     kind.expected);
  if (!(image.depth() == CV_8U || (kind.sixteen_bit && image.depth() == CV_16U)))
    throw InputError(path + ": " + kind.what + " has " + depthName(image.depth()) + " samples; expected " +
                     kind.expected);
  return image;
}

void validateEncoding(const DisparityEncoding& encoding, const std::string& path)
{
  if (!(std::isfinite(encoding.disparity_scale) && encoding.disparity_scale > 0.0))
    throw InputError(path + ": disparity_scale must be a finite number > 0 (got " +
                     formatNumber(encoding.disparity_scale) + ")");
  if (encoding.invalid_value < 0 || encoding.invalid_value > kMaxRaw16)
    throw InputError(path + ": invalid_value must be in 0..65535 (got " + std::to_string(encoding.invalid_value) + ")");
}

// ---- writing ----

void writeBytes(const std::string& path, const void* data, size_t size)
{
  writeChunks(path, [&](const ByteSink& put) { put(data, size); });
}

void writeEncodedPng(const std::string& path, const cv::Mat& image)
{
  std::vector<unsigned char> png;
  try {
    png = detail::encodePng(image);
  } catch (const std::runtime_error& e) {
    throw IoError(path + ": cannot encode PNG: " + e.what());
  }
  writeBytes(path, png.data(), png.size());
}

// ---- planes.json ----

// Typed access to one JSON object's fields; errors name the file and the full field path ("planes[2].id").
class FieldReader
{
public:
  FieldReader(const std::string& path, const Json& object, std::string prefix)
      : path_(path), object_(object), prefix_(std::move(prefix))
  {
  }

  bool isNull(const char* key) const { return object_.is_object() && object_.contains(key) && object_[key].is_null(); }
  bool has(const char* key) const { return object_.is_object() && object_.contains(key); }

  std::string string(const char* key) const { return get(key, &Json::is_string, "a string").get<std::string>(); }

  double number(const char* key) const { return get(key, &Json::is_number, "a number").get<double>(); }

  double positiveNumber(const char* key) const
  {
    const Json& value = find(key);
    if (!value.is_number() || !(value.get<double>() > 0.0))
      fail(key, "a number > 0");
    return value.get<double>();
  }

  std::int64_t integer(const char* key, std::int64_t min, std::int64_t max) const
  {
    const Json& value = find(key);
    const bool in_range = value.is_number_unsigned() ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(max) &&
                                                           static_cast<std::int64_t>(value.get<std::uint64_t>()) >= min
                                                     : value.is_number_integer() && value.get<std::int64_t>() >= min &&
                                                           value.get<std::int64_t>() <= max;
    if (!in_range)
      fail(key, ("an integer in " + std::to_string(min) + ".." + std::to_string(max)).c_str());
    return value.get<std::int64_t>();
  }

  Eigen::Vector3d vector3(const char* key) const
  {
    const Json& value = find(key);
    if (!isNumberTriple(value))
      fail(key, "an array of 3 numbers");
    return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
  }

  Eigen::Matrix3d matrix3(const char* key) const
  {
    const Json& value = find(key);
    if (!(value.is_array() && value.size() == 3 && isNumberTriple(value[0]) && isNumberTriple(value[1]) &&
          isNumberTriple(value[2])))
      fail(key, "a 3x3 array of numbers");
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        m(r, c) = value[r][c].get<double>();
    return m;
  }

  FieldReader object(const char* key) const
  {
    return FieldReader(path_, get(key, &Json::is_object, "an object"), prefix_ + key + ".");
  }

  size_t arraySize(const char* key) const { return get(key, &Json::is_array, "an array").size(); }

  FieldReader element(const char* key, size_t index) const
  {
    const std::string name = prefix_ + key + "[" + std::to_string(index) + "]";
    const Json& value = find(key)[index];
    if (!value.is_object())
      throw InputError(path_ + ": planes.json field '" + name + "' is not an object");
    return FieldReader(path_, value, name + ".");
  }

  std::string name(const char* key) const { return prefix_ + key; }

private:
  static bool isNumberTriple(const Json& value)
  {
    return value.is_array() && value.size() == 3 && value[0].is_number() && value[1].is_number() &&
           value[2].is_number();
  }

  const Json& find(const char* key) const
  {
    static const Json missing;
    return object_.is_object() && object_.contains(key) ? object_[key] : missing;
  }

  const Json& get(const char* key, bool (Json::*is_kind)() const noexcept, const char* expected) const
  {
    const Json& value = find(key);
    if (!(value.*is_kind)())
      fail(key, expected);
    return value;
  }

  [[noreturn]] void fail(const char* key, const char* expected) const
  {
    throw InputError(path_ + ": planes.json field '" + name(key) + "' missing or not " + expected);
  }

  const std::string& path_;
  const Json& object_;
  std::string prefix_;
};

Json parseJsonFile(const std::string& path)
{
  const std::string text = readFile(path);
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {  // a syntax error, or a number beyond a double's range
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

// nlohmann prints NaN and inf as null, which would not read back: refuse them instead.
class JsonNumbers
{
public:
  explicit JsonNumbers(const std::string& path) : path_(path) {}

  double number(double value, const std::string& name) const
  {
    if (!std::isfinite(value))
      throw InputError(path_ + ": cannot write non-finite value " + formatNumber(value) + " in field '" + name + "'");
    return value;
  }

  Json vector3(const Eigen::Vector3d& v, const std::string& name) const
  {
    return Json::array({number(v[0], name), number(v[1], name), number(v[2], name)});
  }

private:
  const std::string& path_;
};

void writeJson(const std::string& path, const Json& document)
{
  const std::string text = document.dump(2) + "\n";
  writeBytes(path, text.data(), text.size());
}

}  // namespace

namespace {

/// An 8-bit image of \p channels (1 or 3) from a decoded 8- or 16-bit image with 1, 3 or 4 channels.
cv::Mat toEightBit(cv::Mat image, int channels)
{
  // cvtColor codes by [channels in file][channels wanted / 2]: 1 → {none, gray to BGR}, 3 → {BGR to gray, none}, ...
  static const int kCodes[5][2] = {{-1, -1},
                                   {-1, cv::COLOR_GRAY2BGR},
                                   {-1, -1},
                                   {cv::COLOR_BGR2GRAY, -1},
                                   {cv::COLOR_BGRA2GRAY, cv::COLOR_BGRA2BGR}};
  const int code = kCodes[image.channels()][channels / 2];
  if (code >= 0)
    cv::cvtColor(image, image, code);
  if (image.depth() == CV_16U)
    image.convertTo(image, CV_8U, 1.0 / 257.0);
  return image;
}

/// An 8-bit image of \p channels (1 or 3) from any 8- or 16-bit image file with 1, 3 or 4 channels.
cv::Mat readEightBit(const std::string& path, int channels, GrayImage gray = GrayImage::kReplicate)
{
  cv::Mat image = readImage(path, kGrayKind);
  if (channels == 3 && image.channels() == 1 && gray == GrayImage::kReject)
    throw InputError(path + ": a gray image where a colour one is needed (a colour model's features read colour)");
  return toEightBit(std::move(image), channels);
}

}  // namespace

std::size_t maxImagePixels()
{
  return max_image_pixels.load();
}

void setMaxImagePixels(std::size_t pixels)
{
  max_image_pixels.store(pixels);
}

std::optional<cv::Size> readImageSize(const std::string& path)
{
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw IoError(path + ": cannot open file: " + std::strerror(errno));
  // Enough for every header read here but a JPEG's behind a large EXIF block.
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return detail::imageSizeFromHeader(head);
}

cv::Mat readStoredImage(const std::string& path)
{
  return decodeImage(path);
}

cv::Mat readGrayImage(const std::string& path)
{
  return readEightBit(path, 1);
}

cv::Mat readColorImage(const std::string& path, GrayImage gray)
{
  return readEightBit(path, 3, gray);
}

GrayAndColorImage readGrayAndColorImage(const std::string& path)
{
  const cv::Mat image = readImage(path, kGrayKind);
  GrayAndColorImage result;
  // toEightBit never writes into the decoded pixels (each conversion makes a new buffer): no copy needed.
  result.gray = toEightBit(image, 1);
  if (image.channels() > 1)
    result.color = toEightBit(image, 3);
  return result;
}

cv::Mat readDisparity(const std::string& path, const DisparityEncoding& encoding)
{
  validateEncoding(encoding, path);
  cv::Mat raw = readImage(path, kDisparityKind);
  raw.convertTo(raw, CV_32S);
  cv::Mat disparity_px(raw.size(), CV_32FC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < raw.rows; ++v) {
    const int* in = raw.ptr<int>(v);
    float* out = disparity_px.ptr<float>(v);
    for (int u = 0; u < raw.cols; ++u) {
      const double d = in[u] / encoding.disparity_scale;
      out[u] = in[u] == encoding.invalid_value || d <= 0.0 ? nan : static_cast<float>(d);
    }
  }
  return disparity_px;
}

void writeDisparity(const std::string& path, const cv::Mat& disparity_px, const DisparityEncoding& encoding)
{
  validateEncoding(encoding, path);
  if (disparity_px.empty() || disparity_px.type() != CV_32FC1)
    throw InputError(path + ": disparity to write must be a non-empty CV_32FC1 map in pixels (got " +
                     cv::typeToString(disparity_px.type()) + ")");
  cv::Mat raw(disparity_px.size(), CV_16UC1);
  for (int v = 0; v < raw.rows; ++v) {
    const float* in = disparity_px.ptr<float>(v);
    uint16_t* out = raw.ptr<uint16_t>(v);
    for (int u = 0; u < raw.cols; ++u) {
      if (!(std::isfinite(in[u]) && in[u] > 0.0f)) {
        out[u] = static_cast<uint16_t>(encoding.invalid_value);
        continue;
      }
      const double scaled = in[u] * encoding.disparity_scale;
      if (!(scaled < kMaxRaw16 + 0.5))
        throw InputError(path + ": disparity " + formatNumber(in[u]) + " px at (" + std::to_string(u) + ", " +
                         std::to_string(v) + ") exceeds 65535 raw units at disparity_scale " +
                         formatNumber(encoding.disparity_scale) + "; use a smaller scale");
      // Keep valid pixels valid: raw 0 and raw invalid_value would both read back as invalid.
      long value = std::max(1L, std::lround(scaled));
      if (value == encoding.invalid_value)
        value += value < kMaxRaw16 ? 1 : -1;
      out[u] = static_cast<uint16_t>(value);
    }
  }
  writeEncodedPng(path, raw);
}

cv::Mat readLabelMap(const std::string& path)
{
  cv::Mat labels = readImage(path, kLabelKind);
  labels.convertTo(labels, CV_16U);
  return labels;
}

cv::Mat readMask(const std::string& path)
{
  const cv::Mat mask = readImage(path, kMaskKind);
  return mask != 0;
}

cv::Mat readClassMap(const std::string& path)
{
  return readImage(path, kClassKind);
}

cv::Mat readProbabilityMap(const std::string& path)
{
  const cv::Mat image = readImage(path, kProbabilityKind);
  cv::Mat probability;
  image.convertTo(probability, CV_32F, image.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0);
  return probability;
}

void writeProbabilityMap(const std::string& path, const cv::Mat& probability)
{
  if (probability.empty() || probability.type() != CV_32FC1)
    throw InputError(path + ": probability map to write must be a non-empty CV_32FC1 map (got " +
                     cv::typeToString(probability.type()) + ")");
  cv::Mat quantised(probability.size(), CV_8UC1);
  for (int v = 0; v < probability.rows; ++v) {
    const float* in = probability.ptr<float>(v);
    uchar* out = quantised.ptr<uchar>(v);
    for (int u = 0; u < probability.cols; ++u) {
      if (!(in[u] >= 0.0f && in[u] <= 1.0f))
        throw InputError(path + ": probability " + formatNumber(in[u]) + " at (" + std::to_string(u) + ", " +
                         std::to_string(v) + ") is not in [0, 1]");
      out[u] = static_cast<uchar>(std::lround(in[u] * 255.0f));
    }
  }
  writeEncodedPng(path, quantised);
}

void writePng(const std::string& path, const cv::Mat& image)
{
  const bool writable =
      (image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3 || image.channels() == 4)) ||
      image.type() == CV_16UC1;
  if (image.empty() || !writable)
    throw InputError(path + ": cannot write a " + (image.empty() ? "empty" : cv::typeToString(image.type())) +
                     " image as PNG; expected 8-bit with 1, 3 or 4 channels or 16-bit with 1 channel");
  writeEncodedPng(path, image);
}

void requireSize(const cv::Mat& image, const cv::Size& expected, const std::string& path,
                 const std::string& expected_what)
{
  if (image.size() == expected)
    return;
  const auto size = [](const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); };
  throw InputError(path + ": size " + size(image.size()) + " does not match the " + expected_what + " (" +
                   size(expected) + ")");
}

void requireRegularFile(const std::string& path)
{
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw IoError(path + ": file not found");
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError(path + ": not a regular file");
}

void writeAtomically(const std::string& path, const std::function<void(const std::string& temp)>& write_temp)
{
  const std::string temp = path + ".tmp-" + std::to_string(::getpid());
  std::error_code ec;
  try {
    write_temp(temp);
    std::filesystem::rename(temp, path, ec);
    if (ec)
      throw std::runtime_error("cannot rename the temporary file into place: " + ec.message());
  } catch (const std::exception& e) {
    std::filesystem::remove(temp, ec);
    throw IoError(path + ": cannot write: " + e.what());
  }
}

void writeChunks(const std::string& path, const std::function<void(const ByteSink& put)>& produce)
{
  writeAtomically(path, [&](const std::string& temp) {
    std::FILE* file = std::fopen(temp.c_str(), "wb");
    if (!file)
      throw std::runtime_error(std::strerror(errno));
    bool written = true;
    int write_errno = 0;
    const ByteSink put = [&](const void* data, std::size_t size) {
      if (written && std::fwrite(data, 1, size, file) != size) {
        written = false;
        write_errno = errno;
      }
    };
    try {
      produce(put);
    } catch (...) {
      std::fclose(file);
      throw;
    }
    if (std::fclose(file) != 0 || !written)
      throw std::runtime_error(std::strerror(written ? errno : write_errno));
  });
}

void writeTextFile(const std::string& path, const std::string& content)
{
  writeBytes(path, content.data(), content.size());
}

void writePlanesJson(const std::string& path, const PlanesDocument& document)
{
  validateEncoding(document.encoding, path);
  if (!(std::isfinite(document.depth_scale) && document.depth_scale > 0.0))
    throw InputError(path + ": depth_scale must be a finite number > 0 (got " + formatNumber(document.depth_scale) +
                     ")");
  const JsonNumbers numbers(path);

  Json calibration = nullptr;
  if (document.calibration) {
    const StereoCalibration& c = *document.calibration;
    calibration = {{"f", numbers.number(c.focal_px, "calibration.f")},
                   {"B", numbers.number(c.baseline_m, "calibration.B")},
                   {"cx", numbers.number(c.cx_px, "calibration.cx")},
                   {"cy", numbers.number(c.cy_px, "calibration.cy")}};
  }

  Json planes = Json::array();
  for (size_t i = 0; i < document.planes.size(); ++i) {
    const PlaneRecord& record = document.planes[i];
    const std::string prefix = "planes[" + std::to_string(i) + "].";
    Json plane;
    plane["id"] = record.id;
    plane["disparity_plane"] = numbers.vector3(record.plane.coefficients(), prefix + "disparity_plane");
    plane["normal_uvd"] = numbers.vector3(record.plane.uvdNormal(document.depth_scale), prefix + "normal_uvd");
    plane["inliers"] = record.inliers;
    plane["pixels"] = record.pixels ? Json(*record.pixels) : Json(nullptr);
    std::optional<MetricPlane> metric;
    if (document.calibration) {
      try {
        metric = record.plane.metric(*document.calibration);
      } catch (const InputError&) {
        // a plane without a finite metric form (D ≡ 0): null, as without a calibration
      }
    }
    plane["normal_metric"] = metric ? numbers.vector3(metric->normal, prefix + "normal_metric") : Json(nullptr);
    plane["distance_m"] = metric ? Json(numbers.number(metric->distance_m, prefix + "distance_m")) : Json(nullptr);
    Json covariance = nullptr;
    if (record.hasCovariance()) {
      covariance = Json::array();
      for (int r = 0; r < 3; ++r)
        covariance.push_back(numbers.vector3(record.covariance.row(r).transpose(), prefix + "covariance"));
    }
    plane["covariance"] = std::move(covariance);
    plane["residual_rms_px"] = std::isfinite(record.residual_rms_px)
                                   ? Json(numbers.number(record.residual_rms_px, prefix + "residual_rms_px"))
                                   : Json(nullptr);
    planes.push_back(std::move(plane));
  }

  Json root;
  root["format"] = kPlanesFormat;
  root["width"] = document.width;
  root["height"] = document.height;
  root["disparity_scale"] = document.encoding.disparity_scale;
  root["invalid_value"] = document.encoding.invalid_value;
  root["depth_scale"] = document.depth_scale;
  root["preset"] = document.preset;
  root["seed"] = document.seed;
  root["calibration"] = std::move(calibration);
  root["planes"] = std::move(planes);
  writeJson(path, root);
}

PlanesDocument readPlanesJson(const std::string& path)
{
  const Json root = parseJsonFile(path);
  const FieldReader top(path, root, "");
  const std::string format = top.string("format");
  if (format != kPlanesFormat)
    throw InputError(path + ": format is '" + format + "'; expected '" + kPlanesFormat + "' (a facade planes.json)");

  PlanesDocument document;
  document.width = static_cast<int>(top.integer("width", 0, INT_MAX));
  document.height = static_cast<int>(top.integer("height", 0, INT_MAX));
  document.encoding.disparity_scale = top.positiveNumber("disparity_scale");
  document.encoding.invalid_value = static_cast<int>(top.integer("invalid_value", 0, kMaxRaw16));
  document.depth_scale = top.positiveNumber("depth_scale");
  document.preset = top.string("preset");
  document.seed = static_cast<unsigned>(top.integer("seed", 0, UINT_MAX));
  if (!top.isNull("calibration")) {
    const FieldReader c = top.object("calibration");
    StereoCalibration calibration;
    calibration.focal_px = c.number("f");
    calibration.baseline_m = c.number("B");
    calibration.cx_px = c.number("cx");
    calibration.cy_px = c.number("cy");
    calibration.validate(path + ": planes.json field 'calibration'");
    document.calibration = calibration;
  }

  const size_t count = top.arraySize("planes");
  for (size_t i = 0; i < count; ++i) {
    const FieldReader p = top.element("planes", i);
    PlaneRecord record;
    record.id = static_cast<int>(p.integer("id", 0, INT_MAX));
    const Eigen::Vector3d abc = p.vector3("disparity_plane");
    record.plane = Plane(abc[0], abc[1], abc[2]);
    p.vector3("normal_uvd");  // derived from disparity_plane, but part of the format
    record.inliers = static_cast<int>(p.integer("inliers", 0, INT_MAX));
    if (!p.isNull("pixels"))
      record.pixels = static_cast<int>(p.integer("pixels", 0, INT_MAX));
    // Derived from disparity_plane and the calibration, but part of the format: read to check them.
    const bool has_normal = !p.isNull("normal_metric");
    if (has_normal != !p.isNull("distance_m"))
      throw InputError(path + ": planes.json fields '" + p.name("normal_metric") + "' and '" + p.name("distance_m") +
                       "' must be both null or both given");
    if (has_normal) {
      p.vector3("normal_metric");
      p.number("distance_m");
    }
    if (!p.isNull("covariance"))
      record.covariance = p.matrix3("covariance");
    if (p.has("residual_rms_px") && !p.isNull("residual_rms_px")) {  // absent from files written before it was
      record.residual_rms_px = p.number("residual_rms_px");
      if (!(record.residual_rms_px >= 0.0))
        throw InputError(path + ": planes.json field '" + p.name("residual_rms_px") + "' must be >= 0 (got " +
                         formatNumber(record.residual_rms_px) + ")");
    }
    document.planes.push_back(std::move(record));
  }
  return document;
}

void writeTimingJson(const std::string& path, const std::vector<std::pair<std::string, double>>& stages_ms)
{
  const JsonNumbers numbers(path);
  Json stages = Json::object();
  for (const auto& [name, ms] : stages_ms) {
    if (stages.contains(name))
      throw InputError(path + ": timing stage '" + name + "' given twice");
    stages[name] = numbers.number(ms, "stages_ms." + name);
  }
  Json root;
  root["format"] = kTimingFormat;
  root["stages_ms"] = std::move(stages);
  writeJson(path, root);
}

}  // namespace facade
