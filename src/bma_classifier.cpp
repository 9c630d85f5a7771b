#include "facade/bma_classifier.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "bma_model.h"
#include "facade/errors.h"
#include "facade/io.h"
#include "facade/uvd_cloud.h"
#include "real_adaboost.h"
#include "stopwatch.h"

namespace facade {

namespace {

using detail::Clock;
using detail::flatten;
using detail::kStackFolds;
using detail::Model;
using detail::msSince;

cv::Mat resizedNearest(const cv::Mat& in, cv::Size size)
{
  cv::Mat out;
  cv::resize(in, out, size, 0.0, 0.0, cv::INTER_NEAREST);
  return out;
}

/// The geometry of a frame resized from \p width_px to \p working_width_px wide: the calibration scales with it.
std::optional<SceneGeometry> workingGeometry(const std::optional<SceneGeometry>& geometry, int width_px,
                                             int working_width_px)
{
  if (!geometry)
    return std::nullopt;
  SceneGeometry g = *geometry;
  g.calibration = g.calibration.scaled(static_cast<double>(working_width_px) / width_px);
  return g;
}

void checkFrame(const cv::Mat& image, const cv::Mat& disparity_px, const std::string& what)
{
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw InputError(what + ": the image must be a non-empty 8-bit gray or BGR image");
  if (disparity_px.type() != CV_32FC1 || disparity_px.size() != image.size())
    throw InputError(what + ": the disparity must be CV_32FC1 of the image's size " + std::to_string(image.cols) + "x" +
                     std::to_string(image.rows));
}

/// \p wanted of the suitable pixels (background, building), in pixel order: half of each class with \p balance
/// (the other class fills in what one lacks), else uniformly over both; each a uniform sample without replacement
/// (partial Fisher-Yates).
std::vector<int> drawSamples(std::vector<int> (&suitable)[2], std::size_t wanted, bool balance, std::mt19937& rng)
{
  const auto draw = [&](std::vector<int>& from, std::size_t take) {
    take = std::min(take, from.size());
    for (std::size_t i = 0; i < take; ++i)
      std::swap(from[i], from[std::uniform_int_distribution<std::size_t>(i, from.size() - 1)(rng)]);
    from.resize(take);
  };
  if (balance) {
    const std::size_t background_short = wanted / 2 > suitable[0].size() ? wanted / 2 - suitable[0].size() : 0;
    const std::size_t building_take = std::min(suitable[1].size(), wanted - wanted / 2 + background_short);
    draw(suitable[1], building_take);
    draw(suitable[0], wanted - building_take);
  } else {
    std::vector<int> all = suitable[0];
    all.insert(all.end(), suitable[1].begin(), suitable[1].end());
    std::sort(all.begin(), all.end());
    draw(all, wanted);
    suitable[0] = std::move(all);
    suitable[1].clear();
  }
  std::vector<int> chosen = suitable[0];
  chosen.insert(chosen.end(), suitable[1].begin(), suitable[1].end());
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

}  // namespace

std::string toString(BmaClassifier::Variant variant)
{
  switch (variant) {
    case BmaClassifier::Variant::BmaD:
      return "bma+d";
    case BmaClassifier::Variant::Bma:
      return "bma";
    case BmaClassifier::Variant::PointHaar:
      return "point+haar";
  }
  return "?";
}

BmaClassifier::Variant variantFromString(const std::string& name)
{
  for (const BmaClassifier::Variant v :
       {BmaClassifier::Variant::BmaD, BmaClassifier::Variant::Bma, BmaClassifier::Variant::PointHaar})
    if (toString(v) == name)
      return v;
  throw InputError("classifier variant '" + name + "' is none of bma+d, bma, point+haar");
}

void BmaClassifier::Options::validate() const
{
  features.validate();
  if (working_width_px < 16 || working_width_px > 8192)
    throw InputError("BmaClassifier::Options: working_width_px = " + std::to_string(working_width_px) +
                     ", expected 16-8192");
  if (weak_count < 1 || weak_count > 10000)
    throw InputError("BmaClassifier::Options: weak_count must be 1-10000");
  if (max_depth < 1 || max_depth > 16)
    throw InputError("BmaClassifier::Options: max_depth must be 1-16");
  if (!(weight_trim_rate >= 0.0 && weight_trim_rate <= 1.0))
    throw InputError("BmaClassifier::Options: weight_trim_rate must be in [0, 1]");
  if (samples_per_frame < 1)
    throw InputError("BmaClassifier::Options: samples_per_frame must be positive");
  if (trainer == Trainer::Stumps && (max_depth != 1 || weight_trim_rate != 0.0))
    throw InputError(
        "BmaClassifier::Options: the stump trainer needs max_depth 1 and weight_trim_rate 0 (use "
        "Trainer::OpenCv for deeper trees or trimming)");
  if (threshold_bins < 2 || threshold_bins > 256)
    throw InputError("BmaClassifier::Options: threshold_bins must be 2-256");
  if (score_aggregate_level < 0 || score_aggregate_level > features.intensity_aggregation.levels)
    throw InputError("BmaClassifier::Options: score_aggregate_level must be 0 (off) to the hierarchy's " +
                     std::to_string(features.intensity_aggregation.levels) + " levels");
  if (stack_context && !(stack_image_score && variant == Variant::BmaD))
    throw InputError("BmaClassifier::Options: stack_context needs stack_image_score (and the bma+d variant)");
  if (image_context_model && !stack_context)
    throw InputError("BmaClassifier::Options: image_context_model needs stack_context");
  if (!(label_consistency > 0.5 && label_consistency <= 1.0))
    throw InputError("BmaClassifier::Options: label_consistency must be in (0.5, 1]");
}

BmaClassifier::BmaClassifier(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
BmaClassifier::BmaClassifier(BmaClassifier&&) noexcept = default;
BmaClassifier& BmaClassifier::operator=(BmaClassifier&&) noexcept = default;
BmaClassifier::BmaClassifier(const BmaClassifier&) = default;
BmaClassifier& BmaClassifier::operator=(const BmaClassifier&) = default;
BmaClassifier::~BmaClassifier() = default;

const BmaClassifier::Options& BmaClassifier::options() const
{
  return impl_->options;
}
const BmaFeatures& BmaClassifier::features() const
{
  return impl_->features;
}

cv::Ptr<cv::ml::Boost> BmaClassifier::boost(bool disparity_model) const
{
  return impl_->model(disparity_model).boost;
}

const std::vector<int>& BmaClassifier::columns(bool disparity_model) const
{
  return impl_->model(disparity_model).columns;
}

std::vector<std::string> BmaClassifier::usedFeatures(bool disparity_model) const
{
  std::vector<std::string> names;
  for (const int id : impl_->model(disparity_model).flat.used_ids)
    names.push_back(impl_->nameOf(id));
  return names;
}

cv::Mat BmaClassifier::consistentPixels(const AggregateHierarchy& hierarchy, const cv::Mat& building,
                                        double consistency)
{
  if (building.type() != CV_8UC1 || building.cols != hierarchy.width || building.rows != hierarchy.height)
    throw InputError("BmaClassifier::consistentPixels: the labels must be CV_8UC1 of the hierarchy's size");
  const int n = hierarchy.width * hierarchy.height;
  cv::Mat labels = building != 0;
  cv::Mat consistent(building.size(), CV_8UC1, cv::Scalar(255));
  const std::uint8_t* label = labels.ptr<std::uint8_t>();
  std::uint8_t* out = consistent.ptr<std::uint8_t>();
  // A tolerance for the fraction, so that "all pixels" (1.0) is not lost to rounding.
  const double needed = consistency - 1e-12;
  for (const AggregateLevel& level : hierarchy.levels) {
    std::vector<double> positive(level.size(), 0.0);
    const int* node = level.node_of_pixel.ptr<int>();
    for (int p = 0; p < n; ++p)
      if (label[p])
        positive[node[p]] += 1.0;
    for (int p = 0; p < n; ++p) {
      const double share = positive[node[p]] / level.mass[node[p]];
      if ((label[p] ? share : 1.0 - share) < needed)
        out[p] = 0;
    }
  }
  return consistent;
}

void BmaClassifier::toWorkingResolution(int working_width_px, const cv::Mat& image, const cv::Mat& disparity_px,
                                        cv::Mat& image_out, cv::Mat& disparity_out)
{
  checkFrame(image, disparity_px, "BmaClassifier");
  if (image.cols == working_width_px) {
    image_out = image;
    disparity_out = disparity_px;
    return;
  }
  const double factor = static_cast<double>(working_width_px) / image.cols;
  const cv::Size size(working_width_px, std::max(1, static_cast<int>(std::lround(image.rows * factor))));
  cv::resize(image, image_out, size, 0.0, 0.0, factor < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  // Nearest neighbour keeps invalid pixels invalid; disparity is proportional to the focal length in pixels.
  disparity_out = resizedNearest(disparity_px, size) * factor;
}

namespace {

/// Whether \p disparity_px holds no valid disparity (a labelled image without a match); a map of another type is
/// left to checkFrame() to refuse.
bool withoutDisparity(const cv::Mat& disparity_px)
{
  if (disparity_px.type() != CV_32FC1)
    return false;
  for (int v = 0; v < disparity_px.rows; ++v) {
    const float* row = disparity_px.ptr<float>(v);
    for (int u = 0; u < disparity_px.cols; ++u)
      if (isValidDisparity(row[u]))
        return false;
  }
  return true;
}

/// \p frame's image through another camera's tone (Options::vary_tone_frames): brighter when \p brighter, else
/// darker; in fresh buffers.
BmaTrainingFrame toned(const BmaTrainingFrame& frame, bool brighter)
{
  const double gamma = brighter ? 0.6 : 1.6;
  const double blue = brighter ? 1.08 : 0.92, red = brighter ? 0.92 : 1.08;
  const int channels = frame.image.channels();
  // One table per channel: BGR order for a colour image.
  cv::Mat tables(1, 256, CV_8UC(channels));
  for (int i = 0; i < 256; ++i) {
    const double level = 255.0 * std::pow(i / 255.0, gamma);
    for (int c = 0; c < channels; ++c) {
      const double gain = channels == 1 ? 1.0 : c == 0 ? blue : c == 2 ? red : 1.0;
      tables.ptr<std::uint8_t>()[i * channels + c] = cv::saturate_cast<std::uint8_t>(gain * level);
    }
  }
  BmaTrainingFrame out = frame;
  cv::Mat image;
  cv::LUT(frame.image, tables, image);
  out.image = image;
  out.name = frame.name + (brighter ? " (brighter)" : " (darker)");  // an unnamed frame's copy: its kind alone
  return out;
}

/// The frames train() learns from: \p given and, with \p mirror, after each frame without a disparity its
/// left-right mirror image; with \p tone, after each frame without a disparity and each mirror image its toned
/// copy (toned()). \p fold_of[f] is frame f's stacking fold: its source frame's, so that no fold's model scores a
/// frame whose mirror image or toned copy it trained on.
std::vector<BmaTrainingFrame> trainingFrames(const std::vector<BmaTrainingFrame>& given, bool mirror, bool tone,
                                             std::vector<int>& fold_of)
{
  std::vector<BmaTrainingFrame> frames;
  fold_of.clear();
  std::size_t toned_count = 0;
  const auto add = [&](BmaTrainingFrame frame, int fold, bool image_only) {
    frames.push_back(std::move(frame));
    fold_of.push_back(fold);
    if (!tone || !image_only)
      return;
    frames.push_back(toned(frames.back(), toned_count++ % 2 == 0));
    fold_of.push_back(fold);
  };
  for (std::size_t f = 0; f < given.size(); ++f) {
    // A frame's disparity is scanned only when a copy may follow it.
    const bool image_only = (mirror || tone) && withoutDisparity(given[f].disparity_px);
    const int fold = static_cast<int>(f) % kStackFolds;
    const std::string name = given[f].name.empty() ? std::to_string(f) : given[f].name;
    add(given[f], fold, image_only);
    if (!mirror || !image_only)
      continue;
    // Into fresh buffers: a copied frame's maps share the given frame's pixels, which a flip into them would
    // overwrite.
    BmaTrainingFrame mirrored = given[f];
    for (cv::Mat* map : {&mirrored.image, &mirrored.disparity_px, &mirrored.building}) {
      cv::Mat flipped;
      cv::flip(*map, flipped, 1);
      *map = flipped;
    }
    mirrored.name = name + " (mirrored)";
    add(std::move(mirrored), fold, true);
  }
  return frames;
}

}  // namespace

BmaClassifier BmaClassifier::train(const std::vector<BmaTrainingFrame>& given, const Options& options,
                                   BmaTrainingStats* stats, const Progress& progress)
{
  options.validate();
  if (given.empty())
    throw InputError("BmaClassifier::train: no training frames");
  std::vector<int> fold_of;
  const std::vector<BmaTrainingFrame> frames =
      trainingFrames(given, options.mirror_image_frames, options.vary_tone_frames, fold_of);
  auto impl = std::make_shared<Impl>(Impl{options, BmaFeatures(options.features), {}});
  const int model_count = impl->twoModels() ? 2 : 1;
  for (int m = 0; m <= impl->lastModel(); ++m)
    impl->models[m].columns = impl->columnsOf(m);

  BmaTrainingStats local;
  BmaTrainingStats& s = stats ? *stats : local;
  s = BmaTrainingStats{};
  std::mt19937 rng(options.seed);
  cv::Mat samples[3], responses[2];  // samples[2]: the image context model's, samples[0] with the stacked columns
  // With stacking: each image + disparity sample's values over the image-only model's columns (the score alone) or
  // where its frame's samples are (the score with its context, computed again from the frame), and the frame of
  // every sample of both models (for the stacking folds).
  const bool stacking = impl->twoModels() && options.stack_image_score;
  const bool context = stacking && options.stack_context;
  const int stacked_count = impl->stackedCount();
  cv::Mat stack_values;
  std::vector<int> frame_of[2];
  struct FrameSamples
  {
    int first_row = 0;
    std::vector<int> pixels;
  };
  // Per frame, the samples whose stacked columns the context fills: of samples[1] (the image + disparity model) and
  // samples[2] (the image context model: samples[0]'s rows).
  std::vector<FrameSamples> context_samples[3];
  context_samples[1].resize(frames.size());
  context_samples[2].resize(frames.size());
  // A frame at the working resolution, its features prepared, and its labels.
  const auto prepareFrame = [&](std::size_t f, cv::Mat& building) {
    const BmaTrainingFrame& frame = frames[f];
    const std::string what = "BmaClassifier::train: frame " + (frame.name.empty() ? std::to_string(f) : frame.name);
    checkFrame(frame.image, frame.disparity_px, what);
    if (frame.building.type() != CV_8UC1 || frame.building.size() != frame.image.size())
      throw InputError(what + ": the building labels must be CV_8UC1 of the image's size");
    if (!(frame.sample_weight > 0.0) || !std::isfinite(frame.sample_weight))
      throw InputError(what + ": sample_weight must be finite and positive");
    cv::Mat image, disparity;
    toWorkingResolution(options.working_width_px, frame.image, frame.disparity_px, image, disparity);
    building = resizedNearest(frame.building, image.size());
    try {
      return impl->features.prepare(image, disparity,
                                    workingGeometry(frame.geometry, frame.image.cols, options.working_width_px));
    } catch (const InputError& e) {
      throw InputError(what + ": " + e.what());
    }
  };
  const Clock::time_point features_start = Clock::now();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    cv::Mat building;
    BmaFrame prepared = prepareFrame(f, building);
    const cv::Size size = building.size();
    // §3.4: BMA+D trains on pixels consistent up both hierarchies, split by valid disparity; appearance-only BMA on
    // pixels consistent up the intensity hierarchy; point + Haar boosting, which has no aggregates, on all pixels.
    cv::Mat consistent(size, CV_8UC1, cv::Scalar(255));
    if (options.variant != Variant::PointHaar)
      consistent = consistentPixels(prepared.intensityHierarchy(), building, options.label_consistency);
    cv::Mat intensity_consistent = consistent.clone();
    if (options.variant == Variant::BmaD)
      consistent &= consistentPixels(prepared.disparityHierarchy(), building, options.label_consistency);
    const cv::Mat& valid = prepared.validDisparity();
    for (int m = 0; m < model_count; ++m) {
      std::vector<int> suitable[2];  // background, building
      const bool any_disparity = model_count == 2 && options.image_model_on_all_pixels && m == 0;
      const std::uint8_t* c = (any_disparity ? intensity_consistent : consistent).ptr<std::uint8_t>();
      const std::uint8_t* ok = valid.ptr<std::uint8_t>();
      const std::uint8_t* label = building.ptr<std::uint8_t>();
      for (int p = 0; p < static_cast<int>(consistent.total()); ++p)
        if (c[p] && (model_count == 1 || any_disparity || (ok[p] != 0) == (m == 1)))
          suitable[label[p] ? 1 : 0].push_back(p);
      (m == 1 ? s.suitable_disparity_px : s.suitable_image_px) +=
          static_cast<long long>(suitable[0].size() + suitable[1].size());
      const std::size_t wanted =
          static_cast<std::size_t>(std::lround(options.samples_per_frame * frames[f].sample_weight));
      const std::vector<int> chosen = drawSamples(suitable, wanted, options.balance_classes, rng);
      if (chosen.empty())
        continue;
      cv::Mat values;
      std::vector<int> columns = impl->models[m].columns;
      if (stacking && m == 1) {
        // The stacked columns, filled in once the image-only models exist.
        columns.resize(columns.size() - static_cast<std::size_t>(stacked_count));
        if (context) {
          context_samples[1][f] = {samples[1].rows, chosen};
        } else {
          cv::Mat image_values;
          impl->features.compute(prepared, impl->models[0].columns, chosen, image_values);
          stack_values.push_back(image_values);
        }
      }
      if (m == 0 && impl->imageContextModel())
        context_samples[2][f] = {samples[0].rows, chosen};
      impl->features.compute(prepared, columns, chosen, values);
      if (stacking && m == 1)
        cv::hconcat(values, cv::Mat::zeros(values.rows, stacked_count, CV_32FC1), values);
      cv::Mat labels(static_cast<int>(chosen.size()), 1, CV_32SC1);
      for (std::size_t i = 0; i < chosen.size(); ++i)
        labels.at<int>(static_cast<int>(i)) = label[chosen[i]] ? 1 : 0;
      samples[m].push_back(values);
      responses[m].push_back(labels);
      frame_of[m].insert(frame_of[m].end(), chosen.size(), static_cast<int>(f));
    }
    ++s.frames;
    if (progress)
      progress("features", static_cast<int>(f + 1), static_cast<int>(frames.size()));
  }
  s.features_ms = msSince(features_start);
  s.samples_image = samples[0].rows;
  s.samples_disparity = samples[1].rows;
  s.building_samples_image = responses[0].empty() ? 0 : cv::countNonZero(responses[0]);
  s.building_samples_disparity = responses[1].empty() ? 0 : cv::countNonZero(responses[1]);

  const Clock::time_point training_start = Clock::now();
  // A model over the given columns trained on (x, y), by the chosen trainer.
  const auto trainModel = [&](const cv::Mat& x, const cv::Mat& y, const std::vector<int>& columns) {
    Model model;
    model.columns = columns;
    if (options.trainer == Trainer::OpenCv) {
      model.boost = cv::ml::Boost::create();
      model.boost->setBoostType(cv::ml::Boost::REAL);
      model.boost->setWeakCount(options.weak_count);
      model.boost->setMaxDepth(options.max_depth);
      model.boost->setWeightTrimRate(options.weight_trim_rate);
      model.boost->setUseSurrogates(false);
      model.boost->train(cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y));
      model.flat = flatten(*model.boost, columns);
    } else {
      model.stumps = detail::trainRealAdaBoost(x, y, {options.weak_count, options.threshold_bins});
      model.flat = flatten(model.stumps, columns);
    }
    return model;
  };
  const auto twoClasses = [](const cv::Mat& y) {
    return !y.empty() && cv::countNonZero(y) > 0 && cv::countNonZero(y) < y.rows;
  };
  // The image-only model first: the stacked score of the other model comes from it.
  for (int m = 0; m < model_count; ++m) {
    const char* name = m == 1 ? "image + disparity" : model_count == 2 ? "image-only" : "single";
    if (!twoClasses(responses[m]))
      throw InputError(std::string("BmaClassifier::train: the ") + name +
                       " model has training pixels of one class only (or none): it needs building and background "
                       "pixels" +
                       (model_count == 1 || (m == 0 && options.image_model_on_all_pixels) ? ""
                        : m == 1                                                          ? " with valid disparity"
                                                                                          : " with invalid disparity") +
                       " among the frames");
    if (m == 1 && stacking) {
      // Each image + disparity sample (and with an image context model each image-only sample) gets the score (and
      // its context) of an image-only model trained without its frame's fold (the final model where a fold's
      // complement has one class only).
      const int score_column = samples[1].cols - stacked_count;
      if (impl->imageContextModel())
        cv::hconcat(samples[0], cv::Mat::zeros(samples[0].rows, stacked_count, CV_32FC1), samples[2]);
      for (int fold = 0; fold < kStackFolds; ++fold) {
        cv::Mat x, y;
        for (int i = 0; i < samples[0].rows; ++i)
          if (fold_of[static_cast<std::size_t>(frame_of[0][static_cast<std::size_t>(i)])] != fold) {
            x.push_back(samples[0].row(i));
            y.push_back(responses[0].row(i));
          }
        const Model other = twoClasses(y) ? trainModel(x, y, impl->models[0].columns) : impl->models[0];
        if (!context) {
          for (int i = 0; i < samples[1].rows; ++i)
            if (fold_of[static_cast<std::size_t>(frame_of[1][static_cast<std::size_t>(i)])] == fold)
              samples[1].at<float>(i, score_column) = static_cast<float>(other.score(stack_values.row(i)));
          continue;
        }
        for (std::size_t f = 0; f < frames.size(); ++f) {
          if (fold_of[f] != fold || (context_samples[1][f].pixels.empty() && context_samples[2][f].pixels.empty()))
            continue;
          cv::Mat building;
          BmaFrame prepared = prepareFrame(f, building);
          std::vector<int> every(building.total());
          std::iota(every.begin(), every.end(), 0);
          cv::Mat image_f(building.size(), CV_32FC1);
          impl->scorePixels(prepared, other, every, image_f, nullptr);
          const std::vector<cv::Mat> maps =
              detail::stackedColumns(image_f, prepared.intensityHierarchy(), prepared.disparityHierarchy(), true);
          for (const int into : {1, 2}) {
            const FrameSamples& own = context_samples[into][f];
            const int first = samples[into].cols - stacked_count;
            for (std::size_t i = 0; i < own.pixels.size(); ++i)
              for (int k = 0; k < stacked_count; ++k)
                samples[into].at<float>(own.first_row + static_cast<int>(i), first + k) =
                    maps[static_cast<std::size_t>(k)].ptr<float>()[own.pixels[i]];
          }
        }
      }
    }
    impl->models[m] = trainModel(samples[m], responses[m], impl->models[m].columns);
    if (progress)
      progress(std::string("model ") + name, m + 1, model_count);
  }
  if (impl->imageContextModel()) {
    impl->models[2] = trainModel(samples[2], responses[0], impl->models[2].columns);
    if (progress)
      progress("model image-only with context", 3, 3);
  }
  s.training_ms = msSince(training_start);
  return BmaClassifier(std::move(impl));
}

bool BmaClassifier::needsGeometry() const
{
  return impl_->options.features.geometry;
}

bool BmaClassifier::needsColor() const
{
  return impl_->options.features.color;
}

cv::Mat BmaClassifier::score(const cv::Mat& image, const cv::Mat& disparity_px, bool disparity_model,
                             const std::optional<SceneGeometry>& geometry) const
{
  cv::Mat working_image, working_disparity;
  toWorkingResolution(impl_->options.working_width_px, image, disparity_px, working_image, working_disparity);
  BmaFrame frame = impl_->features.prepare(working_image, working_disparity,
                                           workingGeometry(geometry, image.cols, impl_->options.working_width_px));
  std::vector<int> pixels(working_image.total());
  for (std::size_t p = 0; p < pixels.size(); ++p)
    pixels[p] = static_cast<int>(p);
  cv::Mat scores(working_image.size(), CV_32FC1);
  std::vector<cv::Mat> stacked;
  if ((disparity_model || impl_->imageContextModel()) && impl_->stackedCount() > 0) {
    cv::Mat image_scores(working_image.size(), CV_32FC1);
    impl_->scorePixels(frame, impl_->models[0], pixels, image_scores, nullptr);
    stacked = detail::stackedColumns(image_scores, frame.intensityHierarchy(), frame.disparityHierarchy(),
                                     impl_->options.stack_context);
  }
  impl_->scorePixels(frame, impl_->model(disparity_model), pixels, scores, nullptr,
                     stacked.empty() ? nullptr : &stacked);
  return scores;
}

namespace {

/// Each pixel of \p f (CV_32FC1) takes the value at its aggregate's representative in \p level (a representative is
/// its own aggregate's member, so its value stays).
void spreadRepresentatives(const AggregateLevel& level, const std::vector<int>& representative, cv::Mat& f)
{
  const int* node = level.node_of_pixel.ptr<int>();
  float* v = f.ptr<float>();
  for (int p = 0; p < static_cast<int>(f.total()); ++p)
    v[p] = v[representative[static_cast<std::size_t>(node[p])]];
}

/// For each aggregate of \p level, its member pixel nearest its centroid (the first in row-major order on a tie).
std::vector<int> nearestToCentroids(const AggregateLevel& level, int width)
{
  std::vector<int> nearest(static_cast<std::size_t>(level.size()), -1);
  std::vector<double> best(nearest.size(), std::numeric_limits<double>::infinity());
  const int* node = level.node_of_pixel.ptr<int>();
  const int n = static_cast<int>(level.node_of_pixel.total());
  for (int p = 0; p < n; ++p) {
    const auto a = static_cast<std::size_t>(node[p]);
    const double dx = p % width - level.x[a], dy = p / width - level.y[a], d2 = dx * dx + dy * dy;
    if (d2 < best[a]) {
      best[a] = d2;
      nearest[a] = p;
    }
  }
  return nearest;
}

}  // namespace

cv::Mat BmaClassifier::predict(const cv::Mat& image, const cv::Mat& disparity_px,
                               const std::optional<SceneGeometry>& geometry, BmaTimings* timings,
                               int representative_level) const
{
  if (representative_level < 0)
    throw InputError("BmaClassifier::predict: representative_level must be >= 0 (got " +
                     std::to_string(representative_level) + ")");
  const Clock::time_point start = Clock::now();
  BmaTimings local;
  BmaTimings& t = timings ? *timings : local;
  t = BmaTimings{};
  cv::Mat working_image, working_disparity;
  toWorkingResolution(impl_->options.working_width_px, image, disparity_px, working_image, working_disparity);
  t.resize_ms = msSince(start);

  Clock::time_point stage = Clock::now();
  BmaFrame frame = impl_->features.prepare(working_image, working_disparity,
                                           workingGeometry(geometry, image.cols, impl_->options.working_width_px));
  t.coarsening_ms = msSince(stage);

  // The pixels scored, in pixel order (the features are looked up so): every pixel, or with a representative level
  // each aggregate's member nearest its centroid; split by whether they have a disparity.
  const AggregateLevel* rep = nullptr;
  std::vector<int> representative, scored;
  if (representative_level > 0 && frame.intensityHierarchy().levelCount() > 0) {
    rep = &frame.intensityHierarchy().levelOrTop(representative_level);
    representative = nearestToCentroids(*rep, working_image.cols);
    scored = representative;
    std::sort(scored.begin(), scored.end());
  } else {
    scored.resize(working_image.total());
    std::iota(scored.begin(), scored.end(), 0);
  }
  std::vector<int> pixels[2];
  const std::uint8_t* valid = frame.validDisparity().ptr<std::uint8_t>();
  for (const int p : scored)
    pixels[valid[p] ? 1 : 0].push_back(p);
  cv::Mat scores(working_image.size(), CV_32FC1, cv::Scalar(0));
  if (impl_->twoModels() && impl_->options.stack_image_score) {
    // The image-only model's F on every pixel; the image + disparity model's replaces it where there is a disparity,
    // the image context model's where there is none. The per-pixel features the image-only model shares with the
    // others are computed once, on every pixel scored, for the image-only model.
    cv::Mat image_scores(working_image.size(), CV_32FC1);
    Impl::PixelValues shared;
    const std::vector<int>& image_ids = impl_->models[0].flat.used_ids;
    for (int m = 1; m <= impl_->lastModel(); ++m)
      for (const int id : impl_->models[m].flat.used_ids)
        if (id < impl_->imageScoreId() &&
            impl_->features.specs()[static_cast<std::size_t>(id)].source == FeatureSource::Pixel &&
            std::binary_search(image_ids.begin(), image_ids.end(), id))
          shared.emplace(id, cv::Mat());
    impl_->scorePixels(frame, impl_->models[0], scored, image_scores, &t, nullptr, &shared);
    image_scores.copyTo(scores);
    if (impl_->options.stack_context && rep)
      spreadRepresentatives(*rep, representative, image_scores);  // the context is a mean over every pixel's F
    const Clock::time_point context_start = Clock::now();
    const std::vector<cv::Mat> stacked = detail::stackedColumns(
        image_scores, frame.intensityHierarchy(), frame.disparityHierarchy(), impl_->options.stack_context);
    t.features_ms += msSince(context_start);
    impl_->scorePixels(frame, impl_->models[1], pixels[1], scores, &t, &stacked, &shared);
    if (impl_->imageContextModel())
      impl_->scorePixels(frame, impl_->models[2], pixels[0], scores, &t, &stacked, &shared);
  } else if (impl_->twoModels()) {
    for (int m = 0; m < 2; ++m)
      impl_->scorePixels(frame, impl_->models[m], pixels[m], scores, &t);
  } else {
    impl_->scorePixels(frame, impl_->models[0], scored, scores, &t);
  }

  if (rep) {
    spreadRepresentatives(*rep, representative, scores);
  } else if (impl_->options.score_aggregate_level > 0 && frame.intensityHierarchy().levelCount() > 0) {
    scores = frame.intensityHierarchy().meanOverAggregates(scores, impl_->options.score_aggregate_level);
  }
  // P = 1 / (1 + e^(-2F)) for Real AdaBoost's F (Friedman, Hastie, Tibshirani 2000).
  cv::Mat probability;
  cv::exp(scores * -2.0, probability);
  probability = 1.0 / (1.0 + probability);
  if (probability.size() != image.size()) {
    stage = Clock::now();
    cv::resize(probability, probability, image.size(), 0.0, 0.0, cv::INTER_LINEAR);
    cv::min(cv::max(probability, 0.0), 1.0, probability);
    t.resize_ms += msSince(stage);
  }
  t.total_ms = msSince(start);
  return probability;
}

}  // namespace facade
