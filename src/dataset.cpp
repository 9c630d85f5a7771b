#include "facade/dataset.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/stereo.h"

namespace facade {

namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kDatasetFormat = "facade-dataset/1";

/// A field of dataset.json of the given kind, or facade::InputError naming the file and the field.
const Json& field(const Json& object, const char* key, bool (Json::*is_kind)() const noexcept, const char* kind,
                  const std::string& path)
{
  const auto found = object.find(key);
  if (found == object.end() || !((*found).*is_kind)())
    throw InputError(path + ": field '" + key + "' missing or not " + kind);
  return *found;
}

/// The JSON object in \p path: facade::IoError (with \p hint) when it cannot be read, facade::InputError when it is
/// not a JSON object.
Json readJsonObject(const std::string& path, const std::string& hint)
{
  std::ifstream in(path);
  if (!in)
    throw IoError(path + ": cannot open" + hint);
  std::stringstream text;
  text << in.rdbuf();
  Json root;
  try {
    root = Json::parse(text.str());
  } catch (const Json::exception& e) {  // a syntax error, or a number beyond a double's range
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  if (!root.is_object())
    throw InputError(path + ": not a JSON object");
  return root;
}

/// The exact planes of NAME_truth.json ("facade-truth/1", written by facade_synth).
std::map<int, Plane> readTruthPlanes(const std::string& path)
{
  const Json root = readJsonObject(path, "");
  const Json& format = field(root, "format", &Json::is_string, "a string", path);
  if (format.get<std::string>() != "facade-truth/1")
    throw InputError(path + ": format is '" + format.get<std::string>() + "'; expected 'facade-truth/1'");
  std::map<int, Plane> planes;
  for (const Json& facade : field(root, "facades", &Json::is_array, "an array", path)) {
    if (!facade.is_object())
      throw InputError(path + ": field 'facades' holds something other than an object");
    const Json& id = field(facade, "id", &Json::is_number_integer, "an integer", path);
    const Json& plane = field(facade, "disparity_plane", &Json::is_array, "an array of 3 numbers", path);
    if (plane.size() != 3 || !std::all_of(plane.begin(), plane.end(), [](const Json& x) { return x.is_number(); }))
      throw InputError(path + ": field 'disparity_plane' must hold 3 numbers");
    if (id.get<int>() < 1 || id.get<int>() > 65535 || planes.count(id.get<int>()))
      throw InputError(path + ": facade id " + id.dump() + " is out of 1-65535 or listed twice");
    planes[id.get<int>()] = Plane(plane[0].get<double>(), plane[1].get<double>(), plane[2].get<double>());
  }
  return planes;
}

std::string existing(const fs::path& path)
{
  return fs::is_regular_file(path) ? path.string() : std::string();
}

}  // namespace

Dataset Dataset::load(const std::string& folder)
{
  const std::string path = (fs::path(folder) / "dataset.json").string();
  if (!fs::is_directory(folder))
    throw IoError(folder + ": not a folder");
  const Json root = readJsonObject(path, " (a dataset folder holds dataset.json; see docs/dataset.md)");
  const std::string format = field(root, "format", &Json::is_string, "a string", path).get<std::string>();
  if (format != kDatasetFormat)
    throw InputError(path + ": format is '" + format + "'; expected '" + kDatasetFormat + "'");

  Dataset dataset;
  dataset.folder = folder;
  dataset.encoding.disparity_scale = field(root, "disparity_scale", &Json::is_number, "a number", path).get<double>();
  if (!(dataset.encoding.disparity_scale > 0.0))
    throw InputError(path + ": field 'disparity_scale' must be positive");
  const Json& invalid = field(root, "invalid_value", &Json::is_number_integer, "an integer", path);
  dataset.encoding.invalid_value = invalid.get<int>();
  if (dataset.encoding.invalid_value < 0 || dataset.encoding.invalid_value > 65535)
    throw InputError(path + ": field 'invalid_value' must be 0-65535");
  const auto calibration = root.find("calibration");
  if (calibration == root.end())
    throw InputError(path + ": field 'calibration' missing (null for an uncalibrated camera)");
  if (!calibration->is_null()) {
    if (!calibration->is_object())
      throw InputError(path + ": field 'calibration' must be {f, B, cx, cy} or null");
    StereoCalibration c;
    c.focal_px = field(*calibration, "f", &Json::is_number, "a number", path).get<double>();
    c.baseline_m = field(*calibration, "B", &Json::is_number, "a number", path).get<double>();
    c.cx_px = field(*calibration, "cx", &Json::is_number, "a number", path).get<double>();
    c.cy_px = field(*calibration, "cy", &Json::is_number, "a number", path).get<double>();
    c.validate(path + ": field 'calibration'");
    dataset.calibration = c;
  }
  if (const auto only = root.find("appearance_only"); only != root.end()) {
    if (!only->is_boolean())
      throw InputError(path + ": field 'appearance_only' must be true or false");
    dataset.appearance_only = only->get<bool>();
  }
  if (const auto scale = root.find("truth_disparity_scale"); scale != root.end()) {
    if (!scale->is_number() || !(scale->get<double>() > 0.0))
      throw InputError(path + ": field 'truth_disparity_scale' must be a positive number");
    dataset.truth_encoding.disparity_scale = scale->get<double>();
  }
  const Json& frames = field(root, "frames", &Json::is_array, "an array of names", path);
  if (frames.empty())
    throw InputError(path + ": field 'frames' is empty");
  std::set<std::string> seen;
  for (const Json& name : frames) {
    if (!name.is_string() || name.get<std::string>().empty())
      throw InputError(path + ": field 'frames' holds something other than a frame name");
    DatasetFrameFiles files;
    files.name = name.get<std::string>();
    if (!seen.insert(files.name).second)
      throw InputError(path + ": frame '" + files.name + "' is listed twice");
    const fs::path prefix = fs::path(folder) / files.name;
    const auto file = [&](const char* suffix) { return prefix.string() + suffix; };
    files.image = existing(file("_image.png"));
    files.disparity = existing(file("_disparity.png"));
    files.right = existing(file("_right.png"));
    files.building = existing(file("_building.png"));
    files.facades = existing(file("_facades.png"));
    files.truth = existing(file("_truth.json"));
    files.classes = existing(file("_classes.png"));
    files.disparity_truth = existing(file("_disparity_truth.png"));
    if (files.image.empty())
      throw InputError(file("_image.png") + ": missing (frame '" + files.name + "' of " + path + ")");
    if (dataset.appearance_only) {
      files.disparity.clear();
      files.right.clear();
    } else if (files.disparity.empty() && files.right.empty())
      throw InputError(file("_disparity.png") + ": missing, and no " + files.name + "_right.png to compute it from");
    dataset.frames.push_back(std::move(files));
  }
  return dataset;
}

DatasetFrame Dataset::readFrame(std::size_t index, bool color) const
{
  if (index >= frames.size())
    throw InputError("Dataset::readFrame: frame " + std::to_string(index) + " of " + std::to_string(frames.size()));
  const DatasetFrameFiles& files = frames[index];
  DatasetFrame frame;
  frame.name = files.name;
  frame.image = color ? readColorImage(files.image, GrayImage::kReject) : readGrayImage(files.image);
  const std::string against = "image " + files.image;
  if (appearance_only) {
    frame.disparity_px = cv::Mat(frame.image.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  } else if (!files.disparity.empty()) {
    frame.disparity_px = readDisparity(files.disparity, encoding);
    requireSize(frame.disparity_px, frame.image.size(), files.disparity, against);
  } else {
    const cv::Mat right = readGrayImage(files.right);
    requireSize(right, frame.image.size(), files.right, against);
    const StereoMatcher matcher(calibration ? StereoMatcher::Options::forCalibration(*calibration)
                                            : StereoMatcher::Options());
    frame.disparity_px = matcher.compute(color ? readGrayImage(files.image) : frame.image, right);
  }
  if (!files.building.empty()) {
    frame.building = readMask(files.building);
    requireSize(frame.building, frame.image.size(), files.building, against);
  }
  if (!files.facades.empty()) {
    frame.facades = readLabelMap(files.facades);
    requireSize(frame.facades, frame.image.size(), files.facades, against);
  }
  if (!files.classes.empty()) {
    frame.classes = readClassMap(files.classes);
    requireSize(frame.classes, frame.image.size(), files.classes, against);
  }
  if (!files.disparity_truth.empty()) {
    frame.disparity_truth_px = readDisparity(files.disparity_truth, truth_encoding);
    requireSize(frame.disparity_truth_px, frame.image.size(), files.disparity_truth, against);
  }
  if (!files.truth.empty()) {
    frame.exact_planes = readTruthPlanes(files.truth);
    if (!frame.facades.empty()) {
      double max_id = 0.0;
      cv::minMaxLoc(frame.facades, nullptr, &max_id);
      std::vector<bool> present(static_cast<std::size_t>(max_id) + 1, false);
      for (auto it = frame.facades.begin<std::uint16_t>(); it != frame.facades.end<std::uint16_t>(); ++it)
        present[*it] = true;
      for (std::size_t id = 1; id < present.size(); ++id)
        if (present[id] && !frame.exact_planes.count(static_cast<int>(id)))
          throw InputError(files.truth + ": no plane for facade id " + std::to_string(id) + " of " + files.facades);
    }
  }
  return frame;
}

void Dataset::requireBuildingLabels() const
{
  for (const DatasetFrameFiles& files : frames)
    if (files.building.empty())
      throw InputError((fs::path(folder) / (files.name + "_building.png")).string() +
                       ": missing (building labels are needed to train or score the classifier)");
}

void writeDatasetJson(const std::string& folder, const DisparityEncoding& encoding,
                      const std::optional<StereoCalibration>& calibration, const std::vector<std::string>& frames,
                      bool appearance_only, std::optional<double> truth_disparity_scale)
{
  nlohmann::ordered_json root{{"format", kDatasetFormat},
                              {"disparity_scale", encoding.disparity_scale},
                              {"invalid_value", encoding.invalid_value},
                              {"calibration", nullptr},
                              {"frames", frames}};
  if (calibration)
    root["calibration"] = {{"f", calibration->focal_px},
                           {"B", calibration->baseline_m},
                           {"cx", calibration->cx_px},
                           {"cy", calibration->cy_px}};
  if (appearance_only)
    root["appearance_only"] = true;
  if (truth_disparity_scale)
    root["truth_disparity_scale"] = *truth_disparity_scale;
  writeTextFile((fs::path(folder) / "dataset.json").string(), root.dump(2) + "\n");
}

StereoCalibration kittiCalibration()
{
  return StereoCalibration{721.5377, 0.5327, 609.5593, 172.854};
}

std::vector<std::string> convertKitti(const std::string& kitti_folder, const std::string& out_folder,
                                      const KittiConversion& conversion)
{
  conversion.calibration.validate("convertKitti: calibration");
  if (!fs::is_directory(kitti_folder))
    throw IoError(kitti_folder + ": not a folder");
  const auto endsWith = [](const std::string& text, const std::string& suffix) {
    return text.size() > suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  std::set<std::string> found;
  for (const fs::directory_entry& entry : fs::directory_iterator(kitti_folder)) {
    const std::string file = entry.path().filename().string();
    for (const std::string suffix : {"_left_rgb.png", "_left_gray.png"})
      if (endsWith(file, suffix))
        found.insert(file.substr(0, file.size() - suffix.size()));
  }
  if (found.empty())
    throw InputError(kitti_folder + ": no KITTI frames (NAME_left_rgb.png or NAME_left_gray.png)");
  for (const std::vector<std::string>* list : {&conversion.only, &conversion.exclude})
    for (const std::string& name : *list)
      if (!found.count(name))
        throw InputError(kitti_folder + ": no frame '" + name + "' (named in the frames to " +
                         (list == &conversion.only ? "take" : "leave out") + ")");
  std::vector<std::string> names;
  for (const std::string& name : found) {
    const auto listed = [&](const std::vector<std::string>& list) {
      return std::find(list.begin(), list.end(), name) != list.end();
    };
    if ((conversion.only.empty() || listed(conversion.only)) && !listed(conversion.exclude))
      names.push_back(name);
  }
  if (names.empty())
    throw InputError(kitti_folder + ": every frame is left out");

  // Every frame's files found and checked before anything is written.
  struct Source
  {
    std::string name, image, right, mask, classes, truth;
  };
  std::vector<Source> sources;
  const auto present = [](const std::string& file) { return fs::is_regular_file(file) ? file : std::string(); };
  for (const std::string& name : names) {
    const std::string in = (fs::path(kitti_folder) / name).string();
    Source source{name, present(in + "_left_rgb.png"), "", in + "_building_mask.png",
                  present(in + "_semantic_approx.png"), present(in + "_disp_gt_u16.png")};
    if (source.image.empty())
      source.image = in + "_left_gray.png";
    const bool colour = endsWith(source.image, "_left_rgb.png");
    source.right = present(in + (colour ? "_right_rgb.png" : "_right_gray.png"));
    if (source.right.empty() && colour)
      source.right = present(in + "_right_gray.png");
    if (!fs::is_regular_file(source.mask))
      throw InputError(source.mask + ": missing (frame " + name + ")");
    sources.push_back(source);
  }
  const bool appearance_only = std::all_of(sources.begin(), sources.end(), [](const Source& s) { return s.right.empty(); });
  for (const Source& source : sources)
    if (!appearance_only && source.right.empty())
      throw InputError((fs::path(kitti_folder) / source.name).string() +
                       "_right_rgb.png / _right_gray.png: missing, while other frames have their right image (a "
                       "folder is either stereo frames or images only)");
  std::error_code ec;
  fs::create_directories(out_folder, ec);
  if (ec)
    throw IoError(out_folder + ": cannot create the folder: " + ec.message());
  const bool any_truth = std::any_of(sources.begin(), sources.end(), [](const Source& s) { return !s.truth.empty(); });
  for (const Source& source : sources) {
    const std::string out = (fs::path(out_folder) / source.name).string();
    const cv::Mat image = readColorImage(source.image);
    const std::string against = "left image " + source.image;
    const bool colour = endsWith(source.image, "_left_rgb.png");
    writePng(out + "_image.png", colour ? image : readGrayImage(source.image));
    if (!source.right.empty()) {
      const cv::Mat right = colour && endsWith(source.right, "_rgb.png") ? readColorImage(source.right)
                                                                         : readGrayImage(source.right);
      requireSize(right, image.size(), source.right, against);
      writePng(out + "_right.png", right);
    }
    const cv::Mat building = readMask(source.mask);
    requireSize(building, image.size(), source.mask, against);
    writePng(out + "_building.png", building);
    if (!source.classes.empty()) {
      const cv::Mat classes = readClassMap(source.classes);
      requireSize(classes, image.size(), source.classes, against);
      writePng(out + "_classes.png", classes);
    }
    if (!source.truth.empty()) {
      const DisparityEncoding kitti_truth{256.0, 0};
      const cv::Mat truth = readDisparity(source.truth, kitti_truth);
      requireSize(truth, image.size(), source.truth, against);
      writeDisparity(out + "_disparity_truth.png", truth, kitti_truth);
    }
  }
  writeDatasetJson(out_folder, DisparityEncoding{16.0, 0}, conversion.calibration, names, appearance_only,
                   any_truth ? std::optional<double>(256.0) : std::nullopt);
  return names;
}

}  // namespace facade
