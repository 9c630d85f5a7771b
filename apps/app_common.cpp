#include "app_common.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <pcl/console/print.h>

#include "facade/errors.h"
#include "facade/stereo.h"
#include "facade/uvd_cloud.h"

namespace po = boost::program_options;

namespace facade::app {

void addDisparityEncodingOptions(po::options_description& options)
{
  const DisparityEncoding defaults;
  options.add_options()  //
      ("disparity-scale", po::value<double>()->default_value(defaults.disparity_scale),
       "raw disparity units per pixel (D = raw / scale; 16 = StereoSGBM, 256 = KITTI)")  //
      ("invalid", po::value<int>()->default_value(defaults.invalid_value), "raw disparity value meaning invalid");
}

DisparityEncoding disparityEncoding(const po::variables_map& vm)
{
  DisparityEncoding encoding;
  encoding.disparity_scale = vm["disparity-scale"].as<double>();
  encoding.invalid_value = vm["invalid"].as<int>();
  // Above the largest raw value (65535) every disparity of a 16-bit map would be under one pixel: a mistake.
  if (!(encoding.disparity_scale > 0.0 && encoding.disparity_scale <= 65535.0)) {
    std::ostringstream value;
    value << encoding.disparity_scale;
    throw UsageError("--disparity-scale " + value.str() +
                     ": must be > 0 and at most 65535 (raw units per pixel of disparity: 16 for StereoSGBM, 256 for "
                     "KITTI)");
  }
  if (encoding.invalid_value < 0 || encoding.invalid_value > 65535)
    throw UsageError("--invalid must be in 0..65535");
  return encoding;
}

void addUpOption(po::options_description& options)
{
  options.add_options()("up", po::value<std::string>(),
                        "the world's up direction x,y,z in the left camera frame (x right, y down, z forward), e.g. "
                        "from an IMU; default: the fitted ground's normal");
}

std::vector<double> numberList(const std::string& option, const std::string& text)
{
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !std::isfinite(x) || item.find_first_of("xXpP") != std::string::npos)
      throw UsageError(option + " '" + text + "': '" + item + "' is not a finite number");
    values.push_back(x);
  }
  if (values.empty() || text.back() == ',')
    throw UsageError(option + " '" + text + "': expected comma-separated numbers");
  return values;
}

Eigen::Vector3d upDirection(const std::string& option, const std::string& text)
{
  const std::vector<double> values = numberList(option, text);
  if (values.size() != 3)
    throw UsageError(option + " '" + text + "': expected three finite numbers x,y,z");
  const Eigen::Vector3d value(values[0], values[1], values[2]);
  if (!(value.norm() > 0.0))
    throw UsageError(option + " '" + text + "': the up direction has zero length");
  return value.normalized();
}

std::optional<Eigen::Vector3d> up(const po::variables_map& vm)
{
  if (!vm.count("up"))
    return std::nullopt;
  return upDirection("--up", vm["up"].as<std::string>());
}

void addCalibrationOption(po::options_description& options)
{
  const CalibrationFileOptions defaults;
  options.add_options()  //
      ("calib", po::value<std::string>(),
       "camera calibration: f,B,cx,cy (pixels, metres, pixels, pixels) or a calibration file (KITTI "
       "calib_cam_to_cam.txt, OpenCV YAML/XML/JSON; see docs/calibration.md): metric planes and clouds; a file can "
       "also rectify a raw --image/--right pair")  //
      ("rectify", po::value<std::string>()->default_value("auto"),
       "with --calib FILE and --right: yes = the pair comes straight from the cameras, rectify it; no = it is "
       "rectified already; auto = rectify when the file describes the raw cameras and the image is their size")  //
      ("kitti-left", po::value<int>()->default_value(defaults.kitti_left_camera),
       "KITTI file: camera of the left image, 2 (colour pair 2-3) or 0 (gray pair 0-1)");
}

namespace {

// --calib VALUE is a file when it names one or could not be numbers (no comma); "1,2,3,4" is a file only if it exists.
bool isFileValue(const std::string& value)
{
  std::error_code ec;
  return std::filesystem::exists(value, ec) || value.find(',') == std::string::npos;
}

bool calibrationFlagGiven(const po::variables_map& vm, const char* flag)
{
  return vm.count(flag) && !vm[flag].defaulted();
}

PairInput pairInput(const po::variables_map& vm)
{
  if (!vm.count("rectify"))
    return PairInput::kAuto;
  const std::string mode = vm["rectify"].as<std::string>();
  if (mode == "auto")
    return PairInput::kAuto;
  if (mode == "yes")
    return PairInput::kUnrectified;
  if (mode == "no")
    return PairInput::kRectified;
  throw UsageError("--rectify must be auto, yes or no (got '" + mode + "')");
}

// "8-bit colour" / "16-bit gray": what a pair's two files must share.
std::string imageKind(const std::string& path)
{
  // Decoded again, unchanged, only once readGrayImage has validated the file (complete, 8/16-bit, 1/3/4 channels).
  const cv::Mat image = readStoredImage(path);
  return std::string(image.depth() == CV_16U ? "16-bit " : "8-bit ") + (image.channels() == 1 ? "gray" : "colour");
}

}  // namespace

std::optional<StereoRig> stereoRig(const po::variables_map& vm)
{
  if (!vm.count("calib")) {
    for (const char* flag : {"rectify", "kitti-left"})
      if (calibrationFlagGiven(vm, flag))
        throw UsageError(std::string("--") + flag + " needs --calib FILE");
    return std::nullopt;
  }
  const std::string value = vm["calib"].as<std::string>();
  pairInput(vm);  // a bad --rectify fails before any file is read
  if (!isFileValue(value)) {
    for (const char* flag : {"rectify", "kitti-left"})
      if (calibrationFlagGiven(vm, flag))
        throw UsageError(std::string("--") + flag + " needs --calib FILE, not numbers");
    StereoRig rig;
    try {
      rig.calibration = StereoCalibration::parse(value);
    } catch (const InputError& e) {
      throw UsageError(std::string("--calib: ") + e.what() + " or the path of a calibration file");
    }
    rig.source = "--calib " + value;
    return rig;
  }
  std::error_code ec;
  if (!std::filesystem::exists(value, ec))
    throw IoError(value + ": calibration file not found (--calib takes f,B,cx,cy or the path of a calibration file)");
  CalibrationFileOptions options;
  options.kitti_left_camera = vm.count("kitti-left") ? vm["kitti-left"].as<int>() : options.kitti_left_camera;
  if (options.kitti_left_camera != 0 && options.kitti_left_camera != 2)
    throw UsageError("--kitti-left must be 2 or 0");
  return readCalibrationFile(value, options);
}

std::optional<StereoCalibration> calibration(const po::variables_map& vm)
{
  const std::optional<StereoRig> rig = stereoRig(vm);
  if (!rig)
    return std::nullopt;
  return rig->calibration;
}

FrameFiles frameFiles(const po::variables_map& vm)
{
  FrameFiles files;
  const auto text = [&](const char* flag) { return vm.count(flag) ? vm[flag].as<std::string>() : std::string(); };
  files.image = text("image");
  files.disparity = text("disparity");
  files.right = text("right");
  files.probability = text("probability");
  files.up = up(vm);
  return files;
}

std::optional<StereoCalibration> FrameSettings::calibration() const
{
  if (!rig)
    return std::nullopt;
  return rig->calibration;
}

FrameSettings frameSettings(const po::variables_map& vm)
{
  FrameSettings settings;
  settings.encoding = disparityEncoding(vm);
  settings.rig = stereoRig(vm);
  settings.pair_input = pairInput(vm);
  if (vm.count("model"))
    settings.model = vm["model"].as<std::string>();
  return settings;
}

LoadedPair loadStereoPair(const FrameFiles& files, const FrameSettings& settings,
                          std::vector<std::pair<std::string, double>>* timing)
{
  const std::string& left_path = files.image;
  const std::string& right_path = files.right;
  LoadedPair pair;
  GrayAndColorImage left = readGrayAndColorImage(left_path);
  pair.left = left.gray;
  requireFrameSize(pair.left.size(), left_path);
  pair.right = readGrayImage(right_path);
  requireSize(pair.right, pair.left.size(), right_path, "left image " + left_path);
  const std::string left_kind = imageKind(left_path);
  const std::string right_kind = imageKind(right_path);
  if (left_kind != right_kind)
    throw InputError(right_path + ": " + right_kind + " image but the left image " + left_path + " is " + left_kind +
                     " (the two images of a pair come from cameras of one kind)");
  pair.colour = left_kind.find("colour") != std::string::npos;
  const std::optional<StereoRig>& rig = settings.rig;
  if (!rig || !rig->needsRectification(pair.left.size(), "the image " + left_path, settings.pair_input)) {
    pair.left_color = left.color;
    return pair;
  }
  const auto start = std::chrono::steady_clock::now();
  pair.rectifier.emplace(*rig);
  StereoPair rectified = pair.rectifier->rectify(pair.left, pair.right);
  pair.left = rectified.left;
  pair.right = rectified.right;
  if (timing)
    timing->emplace_back("rectify", msSince(start));
  return pair;
}

cv::Mat leftColorImage(const FrameFiles& files, const FrameSettings& settings)
{
  cv::Mat colour = readColorImage(files.image);
  if (files.right.empty())
    return colour;
  // The maps are computed again here; only a colour model on a pair that needs rectifying pays for it.
  const std::optional<StereoRig>& rig = settings.rig;
  if (rig && rig->needsRectification(colour.size(), "the image " + files.image, settings.pair_input))
    colour = StereoRectifier(*rig).rectifyLeft(colour);
  return colour;
}

void addTrainingOptions(po::options_description& options)
{
  const BmaClassifier::Options defaults;
  options.add_options()                                                                                  //
      ("weak-count", po::value<int>()->default_value(defaults.weak_count), "boosting rounds per model")  //
      ("max-depth", po::value<int>()->default_value(defaults.max_depth),
       "depth of each weak tree (1: stumps, by the fast stump trainer; deeper: trained by cv::ml::Boost, many "
       "times slower)")  //
      ("samples-per-frame", po::value<int>()->default_value(defaults.samples_per_frame),
       "training pixels drawn per frame and model")  //
      ("working-width", po::value<int>()->default_value(defaults.working_width_px),
       "features are computed on frames resized to this width (px)")  //
      ("variant", po::value<std::string>()->default_value("bma+d"),
       "bma+d (two models, §3.4) | bma (appearance only) | point+haar (standard boosting)")                        //
      ("color", "add the Lab colour features (needs colour images; the model then classifies colour images)")      //
      ("balance-classes", "draw half of each frame's training pixels from building, half from the rest")           //
      ("image-model-on-all-pixels", "train the image-only model on pixels with and without disparity")             //
      ("geometry", "add the geometric features: height, tilt, planarity, validity (needs calibrated frames)")      //
      ("texture", "add the texture-structure features: gradient energy, orientation coherence, edge orientation")  //
      ("stack", "the image + disparity model also sees the image-only model's score (stacking)")                   //
      ("stack-context",
       "with --stack: and that score around the pixel (over its aggregates, above, below, beside it: auto-context)")  //
      ("image-context",
       "with --stack-context: pixels without a disparity get a second image-only model that sees that context too")  //
      ("score-level", po::value<int>()->default_value(defaults.score_aggregate_level),
       "P(building) averaged over the intensity aggregates of this level (0: per pixel)")  //
      ("label-consistency", po::value<double>()->default_value(defaults.label_consistency),
       "a training pixel's aggregates must share its label on this fraction of their pixels (1: §3.4 literally)")  //
      ("mirror-image-frames",
       "also train on the left-right mirror image of each frame without a disparity (labelled images)")  //
      ("vary-tone-frames",
       "also train on each frame without a disparity (and its mirror image) through another camera's tone curve "
       "and white balance");
}

BmaClassifier::Options trainingOptions(const po::variables_map& vm)
{
  BmaClassifier::Options options;
  options.weak_count = vm["weak-count"].as<int>();
  options.max_depth = vm["max-depth"].as<int>();
  // The stump trainer grows stumps only; deeper trees need OpenCV's.
  if (options.max_depth > 1)
    options.trainer = BmaClassifier::Trainer::OpenCv;
  options.samples_per_frame = vm["samples-per-frame"].as<int>();
  options.working_width_px = vm["working-width"].as<int>();
  options.features.color = vm.count("color") > 0;
  options.balance_classes = vm.count("balance-classes") > 0;
  options.image_model_on_all_pixels = vm.count("image-model-on-all-pixels") > 0;
  options.features.geometry = vm.count("geometry") > 0;
  options.features.texture = vm.count("texture") > 0;
  options.stack_image_score = vm.count("stack") > 0;
  options.stack_context = vm.count("stack-context") > 0;
  options.image_context_model = vm.count("image-context") > 0;
  options.label_consistency = vm["label-consistency"].as<double>();
  options.mirror_image_frames = vm.count("mirror-image-frames") > 0;
  options.vary_tone_frames = vm.count("vary-tone-frames") > 0;
  options.score_aggregate_level = vm["score-level"].as<int>();
  try {
    options.variant = variantFromString(vm["variant"].as<std::string>());
    options.validate();
  } catch (const InputError& e) {
    throw UsageError(e.what());
  }
  return options;
}

namespace {

/// Whether a file can be created in \p folder: a probe file made and removed (as root, permission bits say
/// nothing, and a read-only or virtual file system only answers an attempt).
bool canCreateIn(const std::filesystem::path& folder, std::string& why)
{
  std::string probe = (folder / ".facade-write-test-XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    why = std::strerror(errno);
    return false;
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return true;
}

}  // namespace

void requireWritableOutput(const std::string& out, OutputKind kind)
{
  namespace fs = std::filesystem;
  const char* what = kind == OutputKind::kFile ? "file" : "folder";
  if (out.empty())
    throw UsageError(std::string("--out is empty: give the output ") + what);
  std::error_code ec;
  const fs::path path(out);
  fs::path folder;
  if (kind == OutputKind::kFile) {
    if (fs::is_directory(path, ec))
      throw IoError(out + ": is a folder; --out names the file to write");
    folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(folder, ec))
      throw IoError(out + ": cannot write: the folder " + folder.string() + " does not exist");
  } else {
    if (fs::exists(path, ec) && !fs::is_directory(path, ec))
      throw IoError(out + ": exists and is not a folder");
    // The nearest folder that exists is where the output's folders get created.
    folder = path;
    while (!folder.empty() && !fs::exists(folder, ec))
      folder = folder.parent_path();
    if (folder.empty())
      folder = ".";
    if (!fs::is_directory(folder, ec))
      throw IoError(out + ": cannot create the folder: " + folder.string() + " is not a folder");
  }
  std::string why;
  if (!canCreateIn(folder, why))
    throw IoError(out + ": cannot write into " + folder.string() + ": " + why);
}

bool parse(int argc, char** argv, const po::options_description& app_options, const std::string& usage,
           po::variables_map& vm, OutputKind out)
{
  // Every app reads images through io.h's readers, which refuse one larger than this from its header.
  po::options_description limits("limits");
  limits.add_options()("max-pixels", po::value<std::size_t>()->default_value(kDefaultMaxImagePixels),
                       "largest image read, in pixels (width x height), checked from the file's header; 0: none");
  po::options_description options;
  options.add(app_options).add(limits);
  try {
    const po::parsed_options parsed = po::command_line_parser(argc, argv).options(options).run();
    // No positional arguments: a stray word is a mistake, never silently ignored.
    const std::vector<std::string> stray = po::collect_unrecognized(parsed.options, po::include_positional);
    if (!stray.empty())
      throw UsageError("unexpected argument '" + stray.front() + "' (every input is given by an option)");
    // Unsigned options read "-1" as 4294967295: refuse a sign on them.
    for (const po::option& option : parsed.options) {
      const po::option_description* described = options.find_nothrow(option.string_key, false);
      const po::value_semantic* semantic = described ? described->semantic().get() : nullptr;
      if (!dynamic_cast<const po::typed_value<unsigned>*>(semantic) &&
          !dynamic_cast<const po::typed_value<std::size_t>*>(semantic))
        continue;
      for (const std::string& value : option.value) {
        const std::size_t first = value.find_first_not_of(" \t");
        if (first != std::string::npos && value[first] == '-')
          throw UsageError("--" + option.string_key + " " + value + ": must be a non-negative integer");
      }
    }
    po::store(parsed, vm);
    if (vm.count("help")) {
      std::cout << usage << "\n\n" << options << "\n";
      return false;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  setMaxImagePixels(vm["max-pixels"].as<std::size_t>());
  if (vm.count("out") && out != OutputKind::kByMode)
    requireWritableOutput(vm["out"].as<std::string>(), out);
  return true;
}

void requireFrameSize(const cv::Size& size, const std::string& path)
{
  if (size.width < kMinFrameSide || size.height < kMinFrameSide)
    throw InputError(path + ": the frame is " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                     " px, too small: at least " + std::to_string(kMinFrameSide) + "x" + std::to_string(kMinFrameSide) +
                     " (the window of the normals and of the matcher)");
}

void requireUsableDisparity(const cv::Mat& disparity_px, const std::string& source)
{
  bool any_valid = false;
  for (int v = 0; v < disparity_px.rows; ++v) {
    const float* row = disparity_px.ptr<float>(v);
    for (int u = 0; u < disparity_px.cols; ++u) {
      if (!isValidDisparity(row[u]))
        continue;
      any_valid = true;
      if (row[u] >= static_cast<float>(disparity_px.cols)) {
        std::ostringstream what;
        what << source << ": disparity " << row[u] << " px at (" << u << ", " << v
             << ") is not less than the image width, " << disparity_px.cols
             << " px: not a disparity map of this frame, or a wrong --disparity-scale";
        throw InputError(what.str());
      }
    }
  }
  if (!any_valid)
    throw InputError(source + ": no valid disparity (every pixel is the invalid value or <= 0)");
}

void requireDisparitySource(const FrameFiles& files)
{
  if (files.disparity.empty() == files.right.empty())
    throw UsageError("give either --disparity or --image with --right");
  if (!files.right.empty() && files.image.empty())
    throw UsageError("--right needs --image (the left image)");
}

cv::Mat loadDisparity(const FrameFiles& files, const FrameSettings& settings,
                      std::vector<std::pair<std::string, double>>* timing, cv::Mat* left_image, cv::Mat* left_color)
{
  requireDisparitySource(files);
  if (!files.disparity.empty()) {
    const std::string& path = files.disparity;
    cv::Mat disparity = readDisparity(path, settings.encoding);
    requireFrameSize(disparity.size(), path);
    requireUsableDisparity(disparity, path);
    if (settings.rig)
      settings.rig->requireRectifiedSize(disparity.size(), "the disparity map " + path);
    if (!files.image.empty()) {
      GrayAndColorImage left;
      if (left_color)
        left = readGrayAndColorImage(files.image);
      else
        left.gray = readGrayImage(files.image);
      requireSize(left.gray, disparity.size(), files.image, "disparity map " + path);
      if (left_image)
        *left_image = left.gray;
      if (left_color)
        *left_color = left.color;
    }
    return disparity;
  }
  const LoadedPair pair = loadStereoPair(files, settings, timing);
  if (left_image)
    *left_image = pair.left;
  if (left_color)
    *left_color = pair.left_color;
  const auto start = std::chrono::steady_clock::now();
  const auto camera = settings.calibration();
  const StereoMatcher matcher(camera ? StereoMatcher::Options::forCalibration(*camera) : StereoMatcher::Options());
  cv::Mat disparity = matcher.compute(pair.left, pair.right);
  if (timing)
    timing->emplace_back("stereo", msSince(start));
  requireUsableDisparity(disparity, files.image + " and " + files.right + " (the disparity the matcher found)");
  return disparity;
}

PlanesDocument planesHeader(const cv::Size& size, const DisparityEncoding& encoding, double depth_scale,
                            const std::string& preset, unsigned seed,
                            const std::optional<StereoCalibration>& calibration)
{
  PlanesDocument document;
  document.width = size.width;
  document.height = size.height;
  document.encoding = encoding;
  document.depth_scale = depth_scale;
  document.preset = preset;
  document.seed = seed;
  document.calibration = calibration;
  return document;
}

PlanesDocument planesDocument(const PlaneCandidates& candidates, const cv::Size& size,
                              const DisparityEncoding& encoding, double depth_scale, const std::string& preset,
                              unsigned seed, const std::optional<StereoCalibration>& calibration)
{
  PlanesDocument document = planesHeader(size, encoding, depth_scale, preset, seed, calibration);
  for (const auto& candidate : candidates.planes) {
    PlaneRecord record;
    static_cast<PlaneEstimate&>(record) = candidate;
    record.id = candidate.id;
    record.inliers = static_cast<int>(candidate.support.indices.size());
    document.planes.push_back(record);
  }
  return document;
}

double msSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

InputTiming inputTiming(double wall_ms, const std::vector<std::pair<std::string, double>>& loaders)
{
  InputTiming timing;
  double loaders_ms = 0.0;
  for (const auto& [stage, ms] : loaders) {
    loaders_ms += ms;
    if (stage != "load_model")
      timing.processing_ms += ms;
  }
  timing.stages.emplace_back("read", wall_ms - loaders_ms);
  timing.stages.insert(timing.stages.end(), loaders.begin(), loaders.end());
  return timing;
}

std::string modelPath(const FrameSettings& settings, bool colour_input)
{
  if (!settings.model.empty())
    return settings.model;
  const std::string name = colour_input ? "bma_default_color.yml" : "bma_default.yml";
  for (const std::string folder : {FACADE_INSTALLED_MODEL_DIR, FACADE_SOURCE_MODEL_DIR})
    if (std::filesystem::is_regular_file(folder + "/" + name))
      return folder + "/" + name;
  throw IoError("no --model given and the shipped model " + name + " is in neither " + FACADE_INSTALLED_MODEL_DIR +
                " nor " + FACADE_SOURCE_MODEL_DIR);
}

bool colourImage(const std::string& image_path)
{
  return !image_path.empty() && imageKind(image_path).find("colour") != std::string::npos;
}

FrameClassifier Classifiers::forFrame(const FrameFiles& files, const cv::Mat& gray,
                                      std::vector<std::pair<std::string, double>>& timing, const cv::Mat& color)
{
  const bool colour_input = colourImage(files.image);
  FrameClassifier frame;
  frame.path = modelPath(settings_, colour_input);
  auto found = loaded_.find(frame.path);
  if (found == loaded_.end()) {
    const auto start = std::chrono::steady_clock::now();
    found = loaded_.emplace(frame.path, BmaClassifier::load(frame.path)).first;
    timing.emplace_back("load_model", msSince(start));
  }
  frame.classifier = &found->second;
  frame.image = gray;
  // A colour image given to a gray model is classified on its gray conversion; a gray image cannot give a colour
  // model the colour it was trained on.
  if (frame.classifier->needsColor()) {
    if (!colour_input)
      throw InputError(frame.path + ": a colour model (Lab colour features), but the image " + files.image +
                       " is gray; give a colour image, or a gray model (data/bma_default.yml)");
    frame.image = color.empty() ? leftColorImage(files, settings_) : color;
  }
  return frame;
}

ErrorReport describeError(const std::exception& e)
{
  if (dynamic_cast<const UsageError*>(&e))
    return {kUsage, "usage error", std::string(e.what()) + " (see --help)"};
  if (dynamic_cast<const InputError*>(&e) || dynamic_cast<const IoError*>(&e))
    return {kInput, "input error", e.what()};
  return {kProcessing, "processing error", e.what()};
}

// A short-lived app touches most of its memory once, and on a virtual machine each 4 KiB page's first touch costs
// microseconds of kernel time (a 500×312 frame given its P: 21 900 faults, 140 ms of system time against 60 ms of
// work); huge pages take a fault per 2 MiB.
void useHugePageHeap()
{
  const char* plain = std::getenv("FACADE_PLAIN_HEAP");
  if (plain != nullptr && std::strcmp(plain, "0") != 0)
    return;
  constexpr std::size_t kMiB = std::size_t{1} << 20;
  constexpr std::uintptr_t kHugePage = 2 * kMiB;
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(32 * kMiB));  // glibc's largest allowed on 64-bit
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(1024 * kMiB));
  mallopt(M_TOP_PAD, static_cast<int>(512 * kMiB));
  // Blocks larger than what the start-up heap has left make malloc extend the heap, once, by the pad; that new
  // range is advised. Only then: where the heap does not move (an allocator of its own, as under
  // AddressSanitizer), the range to sbrk(0) need not be the heap.
  const auto heap_end_before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  void* probes[8] = {};
  auto heap_end = heap_end_before;
  for (int i = 0; i < 8 && heap_end == heap_end_before; ++i) {
    probes[i] = std::malloc(4 * kMiB);
    heap_end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  }
  const auto begin = (heap_end_before + kHugePage - 1) & ~(kHugePage - 1);
  if (heap_end > heap_end_before && begin < heap_end)
    madvise(reinterpret_cast<void*>(begin), heap_end - begin, MADV_HUGEPAGE);  // advice: a failure changes nothing
  for (void* probe : probes)
    std::free(probe);
  mallopt(M_TOP_PAD, static_cast<int>(128 * 1024));  // glibc's default again
}

int run(const std::string& app_name, const std::function<int()>& body)
{
  useHugePageHeap();
  // PCL logs degenerate RANSAC samples as errors; the apps report their own errors, one line each.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  try {
    return body();
  } catch (const std::exception& e) {
    const ErrorReport report = describeError(e);
    std::cerr << app_name << ": " << report.kind << ": " << report.message << "\n";
    return report.code;
  }
}

}  // namespace facade::app
