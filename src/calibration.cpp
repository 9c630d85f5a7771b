#include "facade/calibration.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "yaml_lint.h"

namespace facade {

namespace {

constexpr double kMaxFocalPx = 1e6;
constexpr double kMaxBaselineM = 1e3;

}  // namespace

void StereoCalibration::validate(const std::string& what) const
{
  const bool finite =
      std::isfinite(focal_px) && std::isfinite(baseline_m) && std::isfinite(cx_px) && std::isfinite(cy_px);
  // Bounds far beyond any camera, so that a typo (1e308) is named here rather than as a plane "at infinity" later.
  const bool plausible = focal_px <= kMaxFocalPx && baseline_m <= kMaxBaselineM && std::abs(cx_px) <= kMaxFocalPx &&
                         std::abs(cy_px) <= kMaxFocalPx;
  if (!finite || focal_px <= 0.0 || baseline_m <= 0.0 || !plausible) {
    std::ostringstream msg;
    msg << what << ": invalid calibration f=" << focal_px << " B=" << baseline_m << " cx=" << cx_px << " cy=" << cy_px
        << " (need finite values, 0 < f <= " << kMaxFocalPx << " px, 0 < B <= " << kMaxBaselineM
        << " m, |cx|, |cy| <= " << kMaxFocalPx << " px)";
    throw InputError(msg.str());
  }
}

StereoCalibration StereoCalibration::parse(const std::string& text)
{
  std::vector<double> values;
  std::stringstream stream(text);
  std::string field;
  while (std::getline(stream, field, ',')) {
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(field, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    // Decimal numbers only: std::stod also reads hex ("0x10"), "inf" and "nan".
    if (used == 0 || field.find_first_not_of(" \t", used) != std::string::npos ||
        field.find_first_of("xXpPiInN") != std::string::npos)
      throw InputError("calibration '" + text + "': '" + field + "' is not a number (expected f,B,cx,cy)");
    values.push_back(value);
  }
  if (values.size() != 4 || (!text.empty() && text.back() == ','))
    throw InputError("calibration '" + text + "': expected four comma-separated numbers f,B,cx,cy");
  StereoCalibration calibration{values[0], values[1], values[2], values[3]};
  calibration.validate("calibration '" + text + "'");
  return calibration;
}

StereoCalibration StereoCalibration::scaled(double factor) const
{
  // Pixel centres sit at integer coordinates, so the principal point scales about -0.5.
  return {focal_px * factor, baseline_m, (cx_px + 0.5) * factor - 0.5, (cy_px + 0.5) * factor - 0.5};
}

namespace {

// Two rectified cameras must share f, cx and cy for D = f·B/Z to hold; a hundredth of a pixel is far below what a
// matcher resolves (StereoSGBM: 1/16 px) and tolerates files written with a few decimals.
constexpr double kSamePixelTolerancePx = 0.01;

std::string sizeText(const cv::Size& size)
{
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

std::string number(double value)
{
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string readText(const std::string& path)
{
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw IoError(path + ": calibration file not found");
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw IoError(path + ": cannot open calibration file: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
    throw IoError(path + ": cannot read calibration file");
  return text.str();
}

void requireFinite(const cv::Mat& m, const std::string& path, const std::string& name)
{
  if (!cv::checkRange(m))
    throw InputError(path + ": " + name + " has a non-finite value");
}

cv::Matx33d leftBlock(const cv::Matx34d& p)
{
  return cv::Matx33d(p(0, 0), p(0, 1), p(0, 2), p(1, 0), p(1, 1), p(1, 2), p(2, 0), p(2, 1), p(2, 2));
}

// The rectified calibration of two rectified projections P_left, P_right = K [I | t_k] that share K: f, cx, cy from
// P_left and B from the difference of their x translations, (P_left(0,3) - P_right(0,3)) / f. OpenCV's P1 has no
// translation (B = -P2(0,3) / f); KITTI's P_rect_02 does, since its frame is camera 0's.
StereoCalibration fromProjections(const cv::Matx34d& pl, const cv::Matx34d& pr, const std::string& path,
                                  const std::string& left_name, const std::string& right_name)
{
  const double f = pl(0, 0);
  if (!(f > 0.0) || !(pl(1, 1) > 0.0))
    throw InputError(path + ": " + left_name + " has a focal length <= 0 (f = " + number(f) + ")");
  const auto differ = [](double a, double b) { return std::abs(a - b) > kSamePixelTolerancePx; };
  if (differ(pl(0, 0), pl(1, 1)))
    throw InputError(path + ": " + left_name + " has fx = " + number(pl(0, 0)) + " but fy = " + number(pl(1, 1)) +
                     " (a rectified camera has square pixels)");
  if (differ(pr(0, 0), pl(0, 0)) || differ(pr(1, 1), pl(1, 1)) || differ(pr(1, 2), pl(1, 2)))
    throw InputError(path + ": " + left_name + " and " + right_name +
                     " have different focal lengths or cy: they are not one rectified pair");
  if (std::abs(pr(1, 3) - pl(1, 3)) > std::abs(pr(0, 3) - pl(0, 3)))
    throw InputError(path + ": " + right_name + " is shifted vertically from " + left_name +
                     ": vertical stereo rigs are not supported");
  if (differ(pr(0, 2), pl(0, 2)))
    throw InputError(path + ": " + left_name + " and " + right_name + " have different cx (" + number(pl(0, 2)) +
                     " and " + number(pr(0, 2)) +
                     "): disparities would be offset by their difference; rectify with CALIB_ZERO_DISPARITY");
  const double baseline = (pl(0, 3) - pr(0, 3)) / f;
  if (baseline < 0.0)
    throw InputError(path + ": the baseline from " + left_name + " and " + right_name + " is negative (" +
                     number(baseline) + "): the second camera is left of the first; swap the cameras");
  StereoCalibration calibration{f, baseline, pl(0, 2), pl(1, 2)};
  calibration.validate(path);
  return calibration;
}

void checkCameraMatrix(const cv::Matx33d& k, const std::string& path, const std::string& name)
{
  if (!(k(0, 0) > 0.0) || !(k(1, 1) > 0.0) || k(2, 2) != 1.0 || k(2, 0) != 0.0 || k(2, 1) != 0.0)
    throw InputError(path + ": " + name + " is not a camera matrix [fx 0 cx; 0 fy cy; 0 0 1] with fx, fy > 0");
}

// Files print rotations to about 7 digits (KITTI), so orthonormality holds to ~1e-6 only.
constexpr double kRotationTolerance = 1e-4;

void checkRotation(const cv::Matx33d& r, const std::string& path, const std::string& name)
{
  if (cv::norm(r.t() * r - cv::Matx33d::eye(), cv::NORM_INF) > kRotationTolerance || cv::determinant(r) <= 0.0)
    throw InputError(path + ": " + name + " is not a rotation matrix (orthonormal, determinant +1)");
}

void checkImageSize(const cv::Size& size, const std::string& path, const std::string& name)
{
  if (size.width <= 0 || size.height <= 0)
    throw InputError(path + ": " + name + " " + sizeText(size) + " is not a positive image size");
}

void checkDistortion(const std::vector<double>& d, const std::string& path, const std::string& name)
{
  if (!(d.empty() || d.size() == 4 || d.size() == 5 || d.size() == 8 || d.size() == 12 || d.size() == 14))
    throw InputError(path + ": " + name + " has " + std::to_string(d.size()) +
                     " coefficients; OpenCV takes 4, 5, 8, 12 or 14");
}

// ---- KITTI calib_cam_to_cam.txt ----

// The `KEY: values` lines of the file (the values still as text: calib_time holds a date).
std::map<std::string, std::string> kittiFields(const std::string& text)
{
  std::map<std::string, std::string> fields;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos)
      continue;
    std::string key = line.substr(0, colon);
    const size_t first = key.find_first_not_of(" \t");
    const size_t last = key.find_last_not_of(" \t\r");
    if (first == std::string::npos)
      continue;
    fields[key.substr(first, last - first + 1)] = line.substr(colon + 1);
  }
  return fields;
}

bool looksLikeKitti(const std::string& text)
{
  for (const auto& [key, values] : kittiFields(text))
    if (key.rfind("P_rect_", 0) == 0)
      return true;
  return false;
}

class KittiFile
{
public:
  KittiFile(const std::string& path, const std::string& text) : path_(path), fields_(kittiFields(text)) {}

  bool has(const std::string& key) const { return fields_.count(key) > 0; }

  std::vector<double> numbers(const std::string& key, size_t count) const
  {
    const auto it = fields_.find(key);
    if (it == fields_.end())
      throw InputError(path_ + ": no " + key + " line (a KITTI calib_cam_to_cam.txt has one per camera)");
    std::istringstream in(it->second);
    std::vector<double> values;
    std::string word;
    while (in >> word) {
      size_t used = 0;
      double value = 0.0;
      try {
        value = std::stod(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size())
        throw InputError(path_ + ": " + key + ": '" + word + "' is not a number");
      if (!std::isfinite(value))
        throw InputError(path_ + ": " + key + " has a non-finite value");
      values.push_back(value);
    }
    if (values.size() != count)
      throw InputError(path_ + ": " + key + " has " + std::to_string(values.size()) + " numbers, expected " +
                       std::to_string(count));
    return values;
  }

  cv::Size size(const std::string& key) const
  {
    const std::vector<double> v = numbers(key, 2);
    const cv::Size size(static_cast<int>(std::lround(v[0])), static_cast<int>(std::lround(v[1])));
    if (v[0] != size.width || v[1] != size.height)
      throw InputError(path_ + ": " + key + " is not a whole number of pixels");
    checkImageSize(size, path_, key);
    return size;
  }

  cv::Matx33d matrix33(const std::string& key) const
  {
    const std::vector<double> v = numbers(key, 9);
    return cv::Matx33d(v.data());
  }

  cv::Matx34d matrix34(const std::string& key) const
  {
    const std::vector<double> v = numbers(key, 12);
    return cv::Matx34d(v.data());
  }

private:
  std::string path_;
  std::map<std::string, std::string> fields_;
};

StereoRig readKitti(const std::string& path, const std::string& text, int left_camera)
{
  if (left_camera != 0 && left_camera != 2)
    throw InputError(path + ": KITTI left camera must be 2 (colour pair 2, 3) or 0 (gray pair 0, 1), not " +
                     std::to_string(left_camera));
  const int right_camera = left_camera + 1;
  const KittiFile file(path, text);
  const auto key = [](const char* prefix, int camera) { return std::string(prefix) + "0" + std::to_string(camera); };

  StereoRig rig;
  rig.source = path;
  const std::string pl_name = key("P_rect_", left_camera);
  const std::string pr_name = key("P_rect_", right_camera);
  const cv::Matx34d pl = file.matrix34(pl_name);
  const cv::Matx34d pr = file.matrix34(pr_name);
  rig.calibration = fromProjections(pl, pr, path, pl_name, pr_name);
  const std::string sl_rect = key("S_rect_", left_camera);
  const std::string sr_rect = key("S_rect_", right_camera);
  if (file.has(sl_rect)) {
    rig.rectified_size = file.size(sl_rect);
    if (file.has(sr_rect) && file.size(sr_rect) != rig.rectified_size)
      throw InputError(path + ": " + sl_rect + " and " + sr_rect + " differ");
  }

  // The raw cameras, when every key is there: camera x is rectified by R_rect_0x into the common rectified frame
  // and projected with P_rect_0x's left 3x3 block (shared by both cameras, checked above).
  bool complete = !rig.rectified_size.empty();
  for (int camera : {left_camera, right_camera})
    for (const char* prefix : {"S_", "K_", "D_", "R_rect_"})
      complete = complete && file.has(key(prefix, camera));
  if (complete) {
    UnrectifiedRig raw;
    raw.image_size = file.size(key("S_", left_camera));
    if (file.size(key("S_", right_camera)) != raw.image_size)
      throw InputError(path + ": " + key("S_", left_camera) + " and " + key("S_", right_camera) + " differ");
    const auto camera = [&](int index) {
      UnrectifiedCamera c;
      c.camera_matrix = file.matrix33(key("K_", index));
      checkCameraMatrix(c.camera_matrix, path, key("K_", index));
      c.distortion = file.numbers(key("D_", index), 5);
      c.rectifying_rotation = file.matrix33(key("R_rect_", index));
      checkRotation(c.rectifying_rotation, path, key("R_rect_", index));
      return c;
    };
    raw.left = camera(left_camera);
    raw.right = camera(right_camera);
    raw.rectified_camera_matrix = leftBlock(pl);
    raw.rectified_size = rig.rectified_size;
    rig.unrectified = raw;
  }
  return rig;
}

// ---- OpenCV FileStorage ----

class OpenCvFile
{
public:
  OpenCvFile(const std::string& path, const std::string& text) : path_(path)
  {
    if (text.rfind("%YAML", 0) == 0)
      detail::requireFileStorageYaml(text, path);  // before OpenCV's parser, which some malformed YAML hangs
    try {
      storage_.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    } catch (const cv::Exception& e) {
      throw InputError(path + ": not a valid OpenCV FileStorage file: " + e.err);
    } catch (const std::exception& e) {  // OpenCV's parsers throw std::length_error on some malformed input
      throw InputError(path + ": not a valid OpenCV FileStorage file: " + e.what());
    }
    if (!storage_.isOpened())
      throw InputError(path + ": not a valid OpenCV FileStorage file");
    if (!storage_.root().isMap())
      throw InputError(path + ": not a calibration file (its top level is not a map of named entries)");
  }

  /// The node of the first of \p names present; none when absent; an error when two aliases are both given.
  std::optional<std::pair<std::string, cv::FileNode>> find(std::initializer_list<const char*> names) const
  {
    std::optional<std::pair<std::string, cv::FileNode>> found;
    for (const char* name : names) {
      cv::FileNode node = storage_[name];
      if (node.empty() || node.isNone())
        continue;
      if (found)
        throw InputError(path_ + ": both " + found->first + " and " + name + " are given; keep one");
      found.emplace(name, node);
    }
    return found;
  }

  /// A rows x cols matrix as CV_64F; with rows = cols = 0, any shape, flattened to one row.
  std::optional<cv::Mat> matrix(std::initializer_list<const char*> names, int rows, int cols) const
  {
    const auto node = find(names);
    if (!node)
      return std::nullopt;
    const std::string& name = node->first;
    cv::Mat m;
    if (node->second.isSeq()) {
      std::vector<double> values;
      flatten(node->second, name, values);
      m = cv::Mat(values, true);
    } else {
      try {
        node->second >> m;
      } catch (const cv::Exception& e) {
        throw InputError(path_ + ": " + name + " is not a matrix: " + e.err);
      }
      if (m.empty())
        throw InputError(path_ + ": " + name + " is not a matrix (expected !!opencv-matrix or a list of numbers)");
      if (m.channels() != 1)
        m = m.reshape(1, static_cast<int>(m.total()));
    }
    m.convertTo(m, CV_64F);
    const bool any_shape = rows == 0 && cols == 0;
    if (!any_shape && m.total() != static_cast<size_t>(rows) * cols)
      throw InputError(path_ + ": " + name + " is " + std::to_string(m.rows) + "x" + std::to_string(m.cols) +
                       ", expected " + std::to_string(rows) + "x" + std::to_string(cols));
    requireFinite(m, path_, name);
    return m.reshape(1, any_shape ? 1 : rows).clone();
  }

  std::optional<cv::Size> imageSize() const
  {
    if (const auto node = find({"image_size", "imageSize"})) {
      std::vector<double> values;
      if (node->second.isSeq())
        flatten(node->second, node->first, values);
      if (values.size() != 2)
        throw InputError(path_ + ": " + node->first + " is not [width, height]");
      return toSize(values[0], values[1], node->first);
    }
    const auto width = find({"image_width"});
    const auto height = find({"image_height"});
    if (!width && !height)
      return std::nullopt;
    if (!width || !height)
      throw InputError(path_ + ": " +
                       (width ? "image_width given without image_height" : "image_height given without image_width"));
    return toSize(scalar(width->second, "image_width"), scalar(height->second, "image_height"), "image size");
  }

private:
  void flatten(const cv::FileNode& node, const std::string& name, std::vector<double>& values, int depth = 0) const
  {
    if (depth > 4)
      throw InputError(path_ + ": " + name + " nests lists deeper than a matrix's");
    for (const cv::FileNode& item : node) {
      if (item.isSeq())
        flatten(item, name, values, depth + 1);
      else
        values.push_back(scalar(item, name));
    }
  }

  double scalar(const cv::FileNode& node, const std::string& name) const
  {
    if (!node.isInt() && !node.isReal())
      throw InputError(path_ + ": " + name + " holds something that is not a number");
    return node.real();
  }

  cv::Size toSize(double width, double height, const std::string& name) const
  {
    const cv::Size size(static_cast<int>(std::lround(width)), static_cast<int>(std::lround(height)));
    if (!(std::isfinite(width) && std::isfinite(height)) || width != size.width || height != size.height)
      throw InputError(path_ + ": " + name + " is not a whole number of pixels");
    checkImageSize(size, path_, name);
    return size;
  }

  std::string path_;
  cv::FileStorage storage_;
};

cv::Matx33d toMatx33(const cv::Mat& m)
{
  return cv::Matx33d(m.ptr<double>());
}

cv::Matx34d toMatx34(const cv::Mat& m)
{
  return cv::Matx34d(m.ptr<double>());
}

std::vector<double> toVector(const std::optional<cv::Mat>& m)
{
  return m ? std::vector<double>(m->begin<double>(), m->end<double>()) : std::vector<double>();
}

StereoRig readOpenCv(const std::string& path, const std::string& text, double rectify_alpha)
{
  const OpenCvFile file(path, text);
  const auto k1 = file.matrix({"K1", "M1", "cameraMatrix1"}, 3, 3);
  const auto k2 = file.matrix({"K2", "M2", "cameraMatrix2"}, 3, 3);
  const auto d1 = file.matrix({"D1", "distCoeffs1"}, 0, 0);
  const auto d2 = file.matrix({"D2", "distCoeffs2"}, 0, 0);
  auto r = file.matrix({"R"}, 0, 0);
  const auto t = file.matrix({"T"}, 0, 0);
  const auto r1 = file.matrix({"R1"}, 3, 3);
  const auto r2 = file.matrix({"R2"}, 3, 3);
  const auto p1 = file.matrix({"P1"}, 3, 4);
  const auto p2 = file.matrix({"P2"}, 3, 4);
  const auto q = file.matrix({"Q"}, 4, 4);
  const std::optional<cv::Size> image_size = file.imageSize();

  UnrectifiedCamera left, right;
  if (k1) {
    left.camera_matrix = toMatx33(*k1);
    checkCameraMatrix(left.camera_matrix, path, "K1");
  }
  if (k2) {
    right.camera_matrix = toMatx33(*k2);
    checkCameraMatrix(right.camera_matrix, path, "K2");
  }
  left.distortion = toVector(d1);
  right.distortion = toVector(d2);
  checkDistortion(left.distortion, path, "D1");
  checkDistortion(right.distortion, path, "D2");
  if (r && r->total() == 3) {
    cv::Mat rotation;
    cv::Rodrigues(*r, rotation);
    r = rotation;
  } else if (r && r->total() == 9) {
    r = r->reshape(1, 3);
  } else if (r) {
    throw InputError(path + ": R has " + std::to_string(r->total()) +
                     " numbers, expected a 3x3 rotation or a Rodrigues vector of 3");
  }
  if (t && t->total() != 3)
    throw InputError(path + ": T has " + std::to_string(t->total()) + " numbers, expected 3");
  if (p1.has_value() != p2.has_value())
    throw InputError(path + ": " + (p1 ? "P1 is given without P2" : "P2 is given without P1"));
  if (r1.has_value() != r2.has_value())
    throw InputError(path + ": " + (r1 ? "R1 is given without R2" : "R2 is given without R1"));
  if (r)
    checkRotation(toMatx33(*r), path, "R");
  if (r1) {
    checkRotation(toMatx33(*r1), path, "R1");
    checkRotation(toMatx33(*r2), path, "R2");
  }

  StereoRig rig;
  rig.source = path;
  rig.rectified_size = image_size.value_or(cv::Size());
  cv::Matx33d rectified_k;
  if (p1) {
    rig.calibration = fromProjections(toMatx34(*p1), toMatx34(*p2), path, "P1", "P2");
    rectified_k = leftBlock(toMatx34(*p1));
  } else if (q) {
    // Q = [1 0 0 -cx; 0 1 0 -cy; 0 0 0 f; 0 0 -1/Tx (cx - cx')/Tx] with Tx = -B (cv::stereoRectify).
    const cv::Matx44d m(q->ptr<double>());
    if (m(0, 0) != 1.0 || m(1, 1) != 1.0 || m(2, 2) != 0.0 || m(3, 0) != 0.0 || m(3, 1) != 0.0)
      throw InputError(path + ": Q is not cv::stereoRectify's disparity-to-depth matrix of a horizontal rig");
    if (!(m(3, 2) > 0.0))
      throw InputError(path + ": Q(3,2) = -1/Tx is " + number(m(3, 2)) +
                       " (need > 0: the second camera right of the first)");
    const double offset_px = m(3, 3) / m(3, 2);
    if (std::abs(offset_px) > kSamePixelTolerancePx)
      throw InputError(path + ": Q(3,3) says the rectified principal points differ by " + number(offset_px) +
                       " px: disparities would be offset by that; rectify with CALIB_ZERO_DISPARITY");
    rig.calibration = StereoCalibration{m(2, 3), 1.0 / m(3, 2), -m(0, 3), -m(1, 3)};
    rig.calibration.validate(path + ": Q");
    rectified_k = cv::Matx33d(m(2, 3), 0, -m(0, 3), 0, m(2, 3), -m(1, 3), 0, 0, 1);
  } else {
    rig.rectified_projections = false;
    if (!(k1 && k2 && r && t && image_size)) {
      const std::pair<bool, const char*> needed[] = {{k1.has_value(), "K1"},
                                                     {k2.has_value(), "K2"},
                                                     {r.has_value(), "R"},
                                                     {t.has_value(), "T"},
                                                     {image_size.has_value(), "image_size"}};
      std::string missing;
      for (const auto& [given, name] : needed)
        if (!given)
          missing += std::string(missing.empty() ? "" : ", ") + name;
      throw InputError(path + ": no rectified projections (P1 and P2, or Q) and no unrectified rig: missing " +
                       missing + " (see docs/calibration.md)");
    }
    cv::Mat r1_out, r2_out, p1_out, p2_out, q_out;
    try {
      cv::stereoRectify(*k1, left.distortion, *k2, right.distortion, *image_size, *r, t->reshape(1, 3), r1_out, r2_out,
                        p1_out, p2_out, q_out, cv::CALIB_ZERO_DISPARITY, rectify_alpha, *image_size);
    } catch (const cv::Exception& e) {
      throw InputError(path + ": cv::stereoRectify failed: " + e.err);
    }
    if (!cv::checkRange(p1_out) || !cv::checkRange(p2_out))
      throw InputError(path + ": cv::stereoRectify gave non-finite projections (degenerate R, T?)");
    rig.calibration =
        fromProjections(cv::Matx34d(p1_out), cv::Matx34d(p2_out), path, "the computed P1", "the computed P2");
    rectified_k = leftBlock(cv::Matx34d(p1_out));
    left.rectifying_rotation = cv::Matx33d(r1_out);
    right.rectifying_rotation = cv::Matx33d(r2_out);
  }

  const bool have_rotations = r1.has_value() || !rig.rectified_projections;
  if (k1 && k2 && have_rotations && image_size) {
    if (r1) {
      left.rectifying_rotation = toMatx33(*r1);
      right.rectifying_rotation = toMatx33(*r2);
    }
    // Both images are resampled with the left rectified camera matrix: the rectified pair then has the same cx, so
    // D = f·B / Z holds exactly even where a file's P2 rounds cx differently.
    rig.unrectified = UnrectifiedRig{*image_size, left, right, rectified_k, *image_size};
  }
  return rig;
}

std::string trimmedStart(const std::string& text)
{
  size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // UTF-8 byte order mark
  start = text.find_first_not_of(" \t\r\n", start);
  return start == std::string::npos ? std::string() : text.substr(start, 16);
}

bool looksLikeFileStorage(const std::string& text)
{
  const std::string start = trimmedStart(text);
  return start.rfind("%YAML", 0) == 0 || start.rfind("<?xml", 0) == 0 || start.rfind("<opencv_storage", 0) == 0 ||
         start.rfind("{", 0) == 0;
}

}  // namespace

bool StereoRig::needsRectification(const cv::Size& image_size, const std::string& image_what, PairInput input) const
{
  const auto mismatch = [&](const std::string& expected) {
    return InputError(source + ": image size " + expected + " but " + image_what + " is " + sizeText(image_size));
  };
  switch (input) {
    case PairInput::kRectified:
      if (!rectified_projections)
        throw InputError(source +
                         ": the file gives no rectified projections (P1 and P2, or Q), only the cameras before "
                         "rectification: give the images as the cameras took them");
      if (!rectified_size.empty() && image_size != rectified_size)
        throw mismatch(sizeText(rectified_size));
      return false;
    case PairInput::kUnrectified:
      if (!unrectified)
        throw InputError(source +
                         ": the file does not describe the cameras before rectification (K1, D1, K2, D2, R1 and R2 "
                         "or R and T, and the image size; KITTI: S_xx, K_xx, D_xx, R_rect_xx): cannot rectify");
      if (image_size != unrectified->image_size)
        throw mismatch(sizeText(unrectified->image_size));
      return true;
    case PairInput::kAuto:
      break;
  }
  if (unrectified && image_size == unrectified->image_size)
    return true;
  if (rectified_projections && (rectified_size.empty() || image_size == rectified_size))
    return false;
  if (unrectified && rectified_projections && rectified_size != unrectified->image_size)
    throw mismatch(sizeText(rectified_size) + " (rectified) or " + sizeText(unrectified->image_size) +
                   " (unrectified)");
  throw mismatch(sizeText(unrectified ? unrectified->image_size : rectified_size));
}

void StereoRig::requireRectifiedSize(const cv::Size& size, const std::string& what) const
{
  if (!rectified_size.empty() && size != rectified_size)
    throw InputError(source + ": rectified image size " + sizeText(rectified_size) + " but " + what + " is " +
                     sizeText(size));
}

StereoRig readKittiCalibration(const std::string& path, int left_camera)
{
  return readKitti(path, readText(path), left_camera);
}

StereoRig readOpenCvCalibration(const std::string& path, double rectify_alpha)
{
  return readOpenCv(path, readText(path), rectify_alpha);
}

StereoRig readCalibrationFile(const std::string& path, const CalibrationFileOptions& options)
{
  const std::string text = readText(path);
  if (looksLikeFileStorage(text))
    return readOpenCv(path, text, options.rectify_alpha);
  if (looksLikeKitti(text))
    return readKitti(path, text, options.kitti_left_camera);
  throw InputError(path +
                   ": neither a KITTI calib_cam_to_cam.txt (KEY: numbers lines with P_rect_xx) nor an OpenCV "
                   "FileStorage file (YAML starting with %YAML:1.0, XML, JSON)");
}

}  // namespace facade
