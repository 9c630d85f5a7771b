#pragma once
// Shared pieces of the facade_* commands: the common flags, exit codes, and one error line per failure.

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <boost/program_options.hpp>

#include <Eigen/Core>

#include <opencv2/core/mat.hpp>

#include "facade/bma_classifier.h"
#include "facade/calibration.h"
#include "facade/io.h"
#include "facade/plane_candidates.h"
#include "facade/stereo_rectification.h"

namespace facade::app {

/// Exit codes of every app (docs/design.md): 0 ok, 1 usage, 2 input, 3 processing.
enum ExitCode : int
{
  kOk = 0,
  kUsage = 1,
  kInput = 2,
  kProcessing = 3
};

/// Thrown for a command-line problem; main() turns it into exit code 1.
struct UsageError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Adds --disparity-scale and --invalid (the DisparityEncoding of input and output disparity maps).
void addDisparityEncodingOptions(boost::program_options::options_description& options);
DisparityEncoding disparityEncoding(const boost::program_options::variables_map& vm);

/// \brief The comma-separated numbers \p text of \p option, each read whole (no stray characters, no hex, finite);
/// anything else is a UsageError naming the option and the item.
std::vector<double> numberList(const std::string& option, const std::string& text);

/// Adds --calib (f,B,cx,cy or a calibration file), --rectify auto|yes|no and --kitti-left 2|0.
void addCalibrationOption(boost::program_options::options_description& options);
/// The rig of --calib, if given. The value is a file when it names an existing file or has no comma (a missing file
/// is then an IoError naming it), else the numbers f,B,cx,cy (a rig with no image size and nothing to rectify);
/// malformed numbers or flags are a UsageError naming the flag.
std::optional<StereoRig> stereoRig(const boost::program_options::variables_map& vm);
/// The rectified calibration of --calib, if given (see stereoRig()).
std::optional<StereoCalibration> calibration(const boost::program_options::variables_map& vm);

/// One frame's input files: the single-frame flags, or one line of a --frames list. A path is empty when not given.
struct FrameFiles
{
  std::string image;
  std::string disparity;
  std::string right;
  std::string probability;
  std::optional<Eigen::Vector3d> up;  ///< normalised
};
/// --image, --disparity, --right, --probability (each when the app has it) and --up of \p vm.
FrameFiles frameFiles(const boost::program_options::variables_map& vm);

/// What every frame of a run shares: the disparity encoding, the camera and how a pair is taken, the model asked for.
struct FrameSettings
{
  DisparityEncoding encoding;
  std::optional<StereoRig> rig;             ///< --calib
  PairInput pair_input = PairInput::kAuto;  ///< --rectify
  std::string model;                        ///< --model; empty: the shipped model for the image's channels
  std::optional<StereoCalibration> calibration() const;
};
/// --disparity-scale, --invalid, --calib, --rectify, --kitti-left and --model (each when the app has it) of \p vm.
FrameSettings frameSettings(const boost::program_options::variables_map& vm);

/// The pair of --image and --right as the matcher takes it: 8-bit gray, of one size, rectified when --calib's file
/// says so (StereoRig::needsRectification with --rectify).
struct LoadedPair
{
  cv::Mat left;
  cv::Mat right;
  bool colour = false;                       ///< the files are colour images
  cv::Mat left_color;                        ///< the left image in colour, from the same decode (empty for gray
                                             ///< files, and when the pair was rectified: leftColorImage() then)
  std::optional<StereoRectifier> rectifier;  ///< set when the pair was rectified
};
/// Reads --image and --right; a right image of another size, bit depth or colour kind than the left, or a pair of
/// another size than --calib's file is for, is an InputError naming the files. The rectification time is appended
/// to \p timing as "rectify".
LoadedPair loadStereoPair(const FrameFiles& files, const FrameSettings& settings,
                          std::vector<std::pair<std::string, double>>* timing = nullptr);

/// Adds the classifier's training flags, shared by facade_train and facade_eval: --weak-count, --max-depth,
/// --samples-per-frame, --working-width, --variant, --color (defaults from BmaClassifier::Options).
void addTrainingOptions(boost::program_options::options_description& options);
/// BmaClassifier::Options from those flags (seed and the rest at their defaults), validated; a bad value is a
/// UsageError naming it.
BmaClassifier::Options trainingOptions(const boost::program_options::variables_map& vm);

/// What an app's --out names.
enum class OutputKind
{
  kFolder,  ///< a folder, created when missing
  kFile,    ///< one file, in a folder that exists
  kByMode   ///< one or the other by the flags given: the app calls requireWritableOutput() itself after parse()
};

/// The check parse() makes of --out: empty is a UsageError; a place the app could not write (a file where a folder
/// is needed, a missing or unwritable parent) an IoError naming it.
void requireWritableOutput(const std::string& out, OutputKind kind);

/// Parses argv against \p options. Prints \p usage and the options for --help (returns false: exit 0).
/// Throws UsageError for unknown flags, missing required ones or bad values. Then checks --out, when the app has it,
/// before any input is read: empty is a UsageError; a place the app could not write (a file where a folder is
/// needed, a missing or unwritable parent) an IoError naming it, so that no run does its work only to fail at the
/// end.
bool parse(int argc, char** argv, const boost::program_options::options_description& options, const std::string& usage,
           boost::program_options::variables_map& vm, OutputKind out = OutputKind::kFolder);

/// Throws UsageError unless \p files give a disparity map or a right image (not both), and a right image comes with
/// the left one.
void requireDisparitySource(const FrameFiles& files);

/// The frame's disparity: the disparity file read with the settings' encoding, or StereoSGBM on the pair of
/// loadStereoPair() (its time is appended to \p timing as "stereo"). An image given with a disparity map must match
/// its size, and a disparity map the rectified size of --calib's file; neither is rectified. The left image read on
/// the way (rectified with the pair) goes to \p left_image when asked (empty without an image), and from the same
/// decode its colour to \p left_color when asked (empty for a gray image, or when the pair was rectified).
cv::Mat loadDisparity(const FrameFiles& files, const FrameSettings& settings,
                      std::vector<std::pair<std::string, double>>* timing, cv::Mat* left_image = nullptr,
                      cv::Mat* left_color = nullptr);

/// The smallest frame the apps take, in pixels per side: the 5×5 window of the normals and of the matcher.
constexpr int kMinFrameSide = 5;
/// Throws InputError naming \p path when a frame of \p size is smaller than kMinFrameSide in width or height.
void requireFrameSize(const cv::Size& size, const std::string& path);

/// Throws InputError naming \p source when \p disparity_px (CV_32F, NaN invalid) holds no valid disparity, or a
/// disparity not less than the frame's width (no rectified pair of that width has it: a wrong --disparity-scale,
/// or not this frame's disparity map).
void requireUsableDisparity(const cv::Mat& disparity_px, const std::string& source);

/// A planes.json document with its header fields set and no planes.
PlanesDocument planesHeader(const cv::Size& size, const DisparityEncoding& encoding, double depth_scale,
                            const std::string& preset, unsigned seed,
                            const std::optional<StereoCalibration>& calibration);

/// planes.json of candidate planes; "inliers" is each candidate's support (pixels), "pixels" is null.
PlanesDocument planesDocument(const PlaneCandidates& candidates, const cv::Size& size,
                              const DisparityEncoding& encoding, double depth_scale, const std::string& preset,
                              unsigned seed, const std::optional<StereoCalibration>& calibration);

/// --model if given, else the shipped model for the input's channels: data/bma_default.yml (gray) or
/// data/bma_default_color.yml (colour), the installed copy first, then the source tree's this build came from.
/// IoError naming both places when neither exists.
std::string modelPath(const FrameSettings& settings, bool colour_input);

/// Whether \p image_path (empty: no image) is a colour (3- or 4-channel) image file.
bool colourImage(const std::string& image_path);

/// Adds --up x,y,z.
void addUpOption(boost::program_options::options_description& options);
/// The parsed, normalised --up, if given; three finite numbers of non-zero length, else a UsageError.
std::optional<Eigen::Vector3d> up(const boost::program_options::variables_map& vm);
/// \p text as an up direction x,y,z (normalised), a UsageError naming \p option otherwise.
Eigen::Vector3d upDirection(const std::string& option, const std::string& text);

/// The image in colour (8-bit BGR), rectified when it comes with a right image and --calib's file rectifies the pair.
cv::Mat leftColorImage(const FrameFiles& files, const FrameSettings& settings);

/// A frame's classifier and the image it classifies.
struct FrameClassifier
{
  const BmaClassifier* classifier = nullptr;
  std::string path;  ///< the model file
  cv::Mat image;     ///< the gray image, or the colour one when the model has colour features
};

/// The classifiers of a run: --model, else the shipped model for each frame's channels, each file loaded once.
class Classifiers
{
public:
  explicit Classifiers(FrameSettings settings) : settings_(std::move(settings)) {}
  /// The classifier for the frame of \p files and the image it classifies: \p gray, or the image read in colour
  /// (and rectified like the pair, see leftColorImage()) when the model has colour features; a gray image for a
  /// colour model is an InputError naming both. A model's load time is appended to \p timing as "load_model" on
  /// the frame that loads it. \p color, when not empty, is the frame's left image in colour already read (as
  /// loadDisparity() gives it), used instead of reading the file again.
  FrameClassifier forFrame(const FrameFiles& files, const cv::Mat& gray,
                           std::vector<std::pair<std::string, double>>& timing, const cv::Mat& color = cv::Mat());

private:
  FrameSettings settings_;
  std::map<std::string, BmaClassifier> loaded_;
};

/// Milliseconds since \p start.
double msSince(std::chrono::steady_clock::time_point start);

/// timing.json's first stages for a frame's inputs: "read" (reading and decoding the files: \p wall_ms, the time
/// the loaders took, less the stages they timed themselves), then those stages (\p loaders: "rectify", "stereo",
/// "load_model"). \p processing_ms is what of them is processing (all but "load_model"), the start of "total".
struct InputTiming
{
  std::vector<std::pair<std::string, double>> stages;
  double processing_ms = 0.0;
};
InputTiming inputTiming(double wall_ms, const std::vector<std::pair<std::string, double>>& loaders);

/// An exception as the apps report it: the exit code, the kind ("usage error", "input error", "processing error")
/// and the message.
struct ErrorReport
{
  int code = kProcessing;
  std::string kind;
  std::string message;
};
ErrorReport describeError(const std::exception& e);

/// \brief The apps' heap policy, which run() applies first (docs/design.md, "Process memory"): blocks up to 32 MiB
/// from the heap rather than mmap, freed memory kept for reuse, and the heap reserved 512 MiB at once and advised
/// for transparent huge pages. A short-lived process then takes about a tenth of the page faults. Nothing is done
/// when FACADE_PLAIN_HEAP is set (to anything but 0), or where malloc does not grow the heap (e.g. under a
/// sanitizer's allocator).
void useHugePageHeap();

/// Runs \p body, mapping exceptions to one line on stderr ("<app>: <kind>: ...") and the exit codes above.
int run(const std::string& app_name, const std::function<int()>& body);

}  // namespace facade::app
