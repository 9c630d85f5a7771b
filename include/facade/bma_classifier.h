#pragma once
/// \file bma_classifier.h
/// \brief BMA+D (§3.4): two boosted models over the BmaFeatures of a frame, one on image and disparity features for
/// pixels with valid disparity, one on image features alone for the rest, giving P(building) per pixel.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/bma_features.h"

namespace cv::ml {
class Boost;
}  // namespace cv::ml

namespace facade {

/// \brief One labelled frame to train on.
struct BmaTrainingFrame
{
  cv::Mat image;         ///< CV_8UC1 gray or CV_8UC3 BGR
  cv::Mat disparity_px;  ///< CV_32FC1, NaN or <= 0 invalid
  cv::Mat building;      ///< CV_8UC1, non-zero = building
  std::string name;      ///< for messages
  /// The frame's camera (at its own resolution) and ground: needed by geometric features when the frame has a
  /// valid disparity.
  std::optional<SceneGeometry> geometry;
  /// The frame draws this many times Options::samples_per_frame training pixels per model (e.g. more for the few
  /// real stereo frames among many synthetic ones); > 0.
  double sample_weight = 1.0;
};

/// \brief What training did.
struct BmaTrainingStats
{
  int frames = 0;                       ///< trained on, the mirror images of Options::mirror_image_frames included
  long long suitable_disparity_px = 0;  ///< consistent in both hierarchies, valid disparity (Fig. 4), all frames
  long long suitable_image_px = 0;      ///< consistent in both hierarchies, invalid disparity (the one-model
                                        ///< variants: every pixel they may train on)
  int samples_disparity = 0;            ///< drawn from them to train the image + disparity model
  int samples_image = 0;                ///< drawn to train the image-only model (or the one-model variants' model)
  int building_samples_disparity = 0;   ///< of samples_disparity, those on building
  int building_samples_image = 0;       ///< of samples_image, those on building
  double features_ms = 0.0;
  double training_ms = 0.0;
};

/// \brief Timings of one prediction.
struct BmaTimings
{
  double resize_ms = 0.0;
  double coarsening_ms = 0.0;  ///< both hierarchies
  double features_ms = 0.0;    ///< the tables and values of the features the trees use
  double prediction_ms = 0.0;  ///< walking the trees
  double total_ms = 0.0;
};

/// \brief The BMA+D classifier: train, predict, save, load.
///
/// Resolution policy: features are computed on the frame resized to Options::working_width_px (the paper's 500 px;
/// the image by area averaging, the disparity and labels by nearest neighbour with disparities scaled by the same
/// factor, since disparity is proportional to the focal length in pixels); the probabilities are resized back.
/// Every pixel-unit parameter of BmaFeatures::Options is therefore in working pixels, whatever the input width.
///
/// Prediction evaluates the trees on the features they use only (read back from the trained cv::ml::Boost models),
/// a band of rows at a time: it never holds a per-pixel matrix of every feature.
///
/// \code
/// facade::BmaClassifier classifier = facade::BmaClassifier::load("data/bma_default.yml");
/// const cv::Mat probability = classifier.predict(image, disparity_px);  // CV_32F in [0, 1]
/// \endcode
class BmaClassifier
{
public:
  /// \brief The three classifiers of the paper's Table 1.
  enum class Variant
  {
    BmaD,      ///< BMA+D: the two models above (the default)
    Bma,       ///< appearance-only BMA: one model on the image features, trained on intensity-consistent pixels
    PointHaar  ///< standard boosting on point (x, y) and patch Haar features of the image, trained on all pixels
  };

  /// \brief How the boosted models are trained.
  enum class Trainer
  {
    Stumps,  ///< Real AdaBoost with stumps on pre-binned features (fast; max_depth 1, no weight trimming)
    OpenCv   ///< cv::ml::Boost, Real AdaBoost (slow: re-sorts every feature at every node; any depth, trimming)
  };

  struct Options
  {
    Variant variant = Variant::BmaD;
    Trainer trainer = Trainer::Stumps;
    int threshold_bins = 64;  ///< Stumps: candidate thresholds per feature (at quantiles of its values), 2-256
    BmaFeatures::Options features = BmaFeatures::Options::defaults();
    int working_width_px = 500;
    int weak_count = 100;  ///< boosting rounds per model
    int max_depth = 1;     ///< of each weak tree (1: stumps, OpenCV's default)
    /// OpenCV's weight trimming (its default 0.95) is off: on 40 synthetic frames it left point + Haar boosting
    /// splitting on 2 features and scoring F 0.12 (docs/bma.md).
    double weight_trim_rate = 0.0;
    int samples_per_frame = 500;  ///< training pixels drawn per frame and per model, uniformly from the suitable
    /// Draw half of a frame's samples from its building pixels and half from the rest (the larger class fills in
    /// when one is short): real street frames hold 0-40 % building, and uniform samples would teach the models
    /// that building is rare.
    bool balance_classes = false;
    /// The image-only model trains on the suitable pixels whatever their disparity (§3.4 trains it on the invalid
    /// ones only): appearance is the same with or without a match, and frames without disparity (labelled images)
    /// then teach it as much as stereo frames. Its pixels need only be consistent in the intensity hierarchy.
    bool image_model_on_all_pixels = false;
    /// BMA+D only: the image + disparity model also sees the image-only model's score F at the pixel (stacking), so
    /// that what the image-only model learnt from labelled images without disparity (real streets) reaches the
    /// pixels with a disparity too. Its training pixels are scored by image-only models trained on the other half of
    /// the frames, so that it learns how far the score is to be trusted on frames the image model has not seen.
    bool stack_image_score = false;
    /// With stack_image_score: the image + disparity model also sees the image-only model's F around the pixel
    /// (auto-context, Tu and Bai 2010): its mean over the pixel's aggregates of levels 2, 4 and 6 of the intensity
    /// and of the disparity hierarchy and over squares of 8, 24 and 64 working pixels above, below, left and right
    /// of it, so that a pixel's call can follow what the image model thinks of its region and its surroundings (a
    /// wall above the cars, below the sky). Its training pixels get the context of image-only models trained on the
    /// other half of the frames, as the score.
    bool stack_context = false;
    /// With stack_context: the pixels without a disparity are scored by a second image-only model that sees the
    /// image-only model's score and its context too, as the image + disparity model does (trained on the image-only
    /// model's samples with the same cross-fitted context); the first image-only model then only gives the score.
    bool image_context_model = false;
    /// Prediction: each pixel's score F is replaced by the mean F over its aggregate at this level of the intensity
    /// hierarchy (1-based; 0: off), so that P(building) follows the regions the image is made of instead of
    /// changing from pixel to pixel inside one of them. Saved with the model.
    int score_aggregate_level = 0;
    /// An aggregate's label is consistent with a pixel's when at least this fraction of the aggregate's pixels share
    /// it; 1 is the paper's "consistent class label in all of the associated aggregates" literally.
    double label_consistency = 1.0;
    /// Each training frame without a valid disparity (a labelled image, e.g. of kitti2015-semantic) is also trained
    /// on as its left-right mirror image: a street seen in a mirror is still a street, and the image features see
    /// twice the walls, trees and poles. Frames with a disparity are not mirrored: the matcher's occlusion band and
    /// left border lie on the left of what they hide, and a mirror would move them to the other side. A frame and
    /// its mirror share a stacking fold.
    bool mirror_image_frames = false;
    /// Each training frame without a valid disparity (and each mirror image of one) is also trained on with its
    /// image through another camera's tone: every other such frame brighter (a gamma of 0.6 on the gray levels,
    /// as an over-exposed or log-like camera gives them), the others darker (gamma 1.6); a colour image also with
    /// its white balance moved (the blue and red channels' gains 1.08 / 0.92 on the brighter copies, 0.92 / 1.08 on
    /// the darker). Real frames are few and come from one camera; a model should not learn that camera's look.
    /// The synthetic scenes vary their exposure already. A copy shares its source frame's stacking fold.
    bool vary_tone_frames = false;
    unsigned seed = 1;

    /// \brief Throws facade::InputError naming the first bad field.
    void validate() const;
  };

  /// \brief Called after each frame's features are computed and after each model is trained.
  using Progress = std::function<void(const std::string& stage, int done, int total)>;

  /// \brief Trains the models (two for BMA+D, three with image_context_model). Throws facade::InputError when a frame
  /// is malformed or a model would see a single class (say which).
  static BmaClassifier train(const std::vector<BmaTrainingFrame>& frames, const Options& options,
                             BmaTrainingStats* stats = nullptr, const Progress& progress = {});

  /// \brief Reads a model file written by save(). Throws facade::IoError when it cannot be read and
  /// facade::InputError when it is not a facade BMA model, has another version or does not match its features.
  static BmaClassifier load(const std::string& path);
  /// \brief Writes the models, the feature configuration and the format version (temporary name, then rename).
  void save(const std::string& path) const;

  /// \brief P(building) per pixel, CV_32FC1 of the image's size. \p image: CV_8UC1 or CV_8UC3; \p disparity_px:
  /// CV_32FC1 of the same size, NaN or <= 0 invalid; \p geometry: the camera (at the image's resolution) and the
  /// ground, which a model with geometric features needs (needsGeometry(); facade::InputError without it).
  /// \p representative_level k > 0 scores each aggregate of level k of the intensity hierarchy once, at its member
  /// pixel nearest its centroid, and gives that F to all its pixels (a level-2 aggregate holds ~13 pixels: the
  /// features' values and the models' sums are that many times fewer; their tables and the coarsening are not);
  /// 0 scores every pixel. It replaces the model's own score_aggregate_level averaging when given.
  cv::Mat predict(const cv::Mat& image, const cv::Mat& disparity_px,
                  const std::optional<SceneGeometry>& geometry = std::nullopt, BmaTimings* timings = nullptr,
                  int representative_level = 0) const;

  /// \brief The boosted score F per pixel of one model (before P = 1 / (1 + e^(-2F))), at the working resolution.
  /// \p disparity_model: true for the image + disparity model, false for the model of the pixels without a disparity
  /// (the image context model when there is one, else the image-only model); every pixel is scored by it.
  cv::Mat score(const cv::Mat& image, const cv::Mat& disparity_px, bool disparity_model,
                const std::optional<SceneGeometry>& geometry = std::nullopt) const;

  /// \brief Whether the model's features include the geometric ones (predict() then needs a SceneGeometry).
  bool needsGeometry() const;
  /// \brief Whether the model's features include colour (it then expects a CV_8UC3 image).
  bool needsColor() const;

  const Options& options() const;
  const BmaFeatures& features() const;
  /// \brief Names of the features a model's trees split on, in the order of the catalogue (the stacked columns
  /// last). \p disparity_model chooses the model as for score().
  std::vector<std::string> usedFeatures(bool disparity_model) const;
  /// \brief The trained OpenCV model (sample columns: columns(disparity_model)), for inspection; do not retrain it.
  /// The one-model variants answer with their model for both values of \p disparity_model. Empty for a model trained
  /// by Trainer::Stumps.
  cv::Ptr<cv::ml::Boost> boost(bool disparity_model) const;
  /// \brief Catalogue ids of a model's sample columns: every feature for the image + disparity model, the image
  /// features for the other (each with the stacked columns, ids from features().specs().size() on, when stacked).
  const std::vector<int>& columns(bool disparity_model) const;

  /// \brief §3.4's training pixels: CV_8UC1, 255 where every aggregate containing the pixel, at every level of
  /// \p hierarchy, has the pixel's label on at least \p consistency of its pixels.
  static cv::Mat consistentPixels(const AggregateHierarchy& hierarchy, const cv::Mat& building,
                                  double consistency = 1.0);

  /// \brief The frame at the working width (see the class comment); identity when it is that wide already.
  static void toWorkingResolution(int working_width_px, const cv::Mat& image, const cv::Mat& disparity_px,
                                  cv::Mat& image_out, cv::Mat& disparity_out);

  BmaClassifier(BmaClassifier&&) noexcept;
  BmaClassifier& operator=(BmaClassifier&&) noexcept;
  BmaClassifier(const BmaClassifier&);
  BmaClassifier& operator=(const BmaClassifier&);
  ~BmaClassifier();

private:
  struct Impl;
  explicit BmaClassifier(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;  // immutable once trained or loaded: copies share it
};

/// \brief "bma+d", "bma" or "point+haar" (the names model files and the apps use).
std::string toString(BmaClassifier::Variant variant);
/// \brief The inverse of toString(); facade::InputError for another name.
BmaClassifier::Variant variantFromString(const std::string& name);

}  // namespace facade
