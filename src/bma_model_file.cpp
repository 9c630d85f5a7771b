// BmaClassifier::save and load: the model file (docs/bma.md, "The model file").
#include "facade/bma_classifier.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "bma_model.h"
#include "facade/errors.h"
#include "facade/io.h"
#include "yaml_lint.h"

namespace facade {

namespace {

using detail::FlatModel;
using detail::flatten;
using detail::kFormat;
using detail::kOpenCvFormat;
using detail::Model;

void writeFeatureOptions(cv::FileStorage& fs, const BmaFeatures::Options& o)
{
  const auto aggregation = [&](const char* key, const MultilevelAggregation::Options& a) {
    fs << key << "{"
       << "levels" << a.levels << "reduction_factor" << a.reduction_factor << "statistic_scale" << a.statistic_scale
       << "scale_growth" << a.scale_growth << "relative_affinity" << a.relative_affinity << "min_affinity"
       << a.min_affinity << "min_region_px" << a.min_region_px << "}";
  };
  fs << "features"
     << "{";
  aggregation("intensity_aggregation", o.intensity_aggregation);
  aggregation("disparity_aggregation", o.disparity_aggregation);
  fs << "patch_sides_px" << o.patch_sides_px << "intensity_bins" << o.intensity_bins << "disparity_bins"
     << o.disparity_bins << "max_histogram_disparity_px" << o.max_histogram_disparity_px << "gabor_orientations"
     << o.gabor_orientations << "gabor_wavelength_px" << o.gabor_wavelength_px << "gradient_sigma_px"
     << o.gradient_sigma_px << "color" << static_cast<int>(o.color) << "color_bins" << o.color_bins << "geometry"
     << static_cast<int>(o.geometry) << "geometry_windows_px" << o.geometry_windows_px << "texture"
     << static_cast<int>(o.texture) << "texture_scales_px" << o.texture_scales_px << "}";
}

/// A required entry of a model file, or facade::InputError naming the file and the key.
cv::FileNode required(const cv::FileNode& parent, const char* key, const std::string& path)
{
  const cv::FileNode node = parent[key];
  if (node.empty())
    throw InputError(path + ": not a facade BMA model: '" + key + "' is missing");
  return node;
}

template <class T>
T readValue(const cv::FileNode& parent, const char* key, const std::string& path)
{
  const cv::FileNode node = required(parent, key, path);
  if (!node.isReal() && !node.isInt())
    throw InputError(path + ": '" + key + "' is not a number");
  T value{};
  node >> value;
  return value;
}

BmaFeatures::Options readFeatureOptions(const cv::FileNode& node, const std::string& path)
{
  BmaFeatures::Options o;
  const auto aggregation = [&](const char* key, MultilevelAggregation::Options& a) {
    const cv::FileNode n = required(node, key, path);
    a.levels = readValue<int>(n, "levels", path);
    a.reduction_factor = readValue<double>(n, "reduction_factor", path);
    a.statistic_scale = readValue<double>(n, "statistic_scale", path);
    a.scale_growth = readValue<double>(n, "scale_growth", path);
    a.relative_affinity = readValue<double>(n, "relative_affinity", path);
    a.min_affinity = readValue<double>(n, "min_affinity", path);
    a.min_region_px = readValue<double>(n, "min_region_px", path);
  };
  aggregation("intensity_aggregation", o.intensity_aggregation);
  aggregation("disparity_aggregation", o.disparity_aggregation);
  o.patch_sides_px.clear();
  const cv::FileNode sides = required(node, "patch_sides_px", path);
  for (const cv::FileNode& side : sides)
    o.patch_sides_px.push_back(static_cast<int>(side));
  o.intensity_bins = readValue<int>(node, "intensity_bins", path);
  o.disparity_bins = readValue<int>(node, "disparity_bins", path);
  o.max_histogram_disparity_px = readValue<double>(node, "max_histogram_disparity_px", path);
  o.gabor_orientations = readValue<int>(node, "gabor_orientations", path);
  o.gabor_wavelength_px = readValue<double>(node, "gabor_wavelength_px", path);
  o.gradient_sigma_px = readValue<double>(node, "gradient_sigma_px", path);
  o.color = readValue<int>(node, "color", path) != 0;
  o.color_bins = readValue<int>(node, "color_bins", path);
  // Written since the geometric features exist; a model without the keys has none.
  if (!node["geometry"].empty()) {
    o.geometry = readValue<int>(node, "geometry", path) != 0;
    o.geometry_windows_px.clear();
    for (const cv::FileNode& window : required(node, "geometry_windows_px", path))
      o.geometry_windows_px.push_back(static_cast<int>(window));
  }
  // Written since the texture features exist; a model without the keys has none.
  if (!node["texture"].empty()) {
    o.texture = readValue<int>(node, "texture", path) != 0;
    o.texture_scales_px.clear();
    for (const cv::FileNode& sigma : required(node, "texture_scales_px", path))
      o.texture_scales_px.push_back(static_cast<double>(sigma));
  }
  return o;
}

const char* modelKey(BmaClassifier::Variant variant, int m)
{
  if (variant != BmaClassifier::Variant::BmaD)
    return "model";
  return m == 2 ? "image_context_model" : m == 1 ? "disparity_model" : "image_model";
}

}  // namespace

void BmaClassifier::save(const std::string& path) const
{
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  const bool opencv = impl_->options.trainer == Trainer::OpenCv;
  fs << "format" << (opencv ? kOpenCvFormat : kFormat);
  fs << "working_width_px" << impl_->options.working_width_px;
  writeFeatureOptions(fs, impl_->options.features);
  fs << "training"
     << "{"
     << "weak_count" << impl_->options.weak_count << "max_depth" << impl_->options.max_depth << "weight_trim_rate"
     << impl_->options.weight_trim_rate << "samples_per_frame" << impl_->options.samples_per_frame
     << "label_consistency" << impl_->options.label_consistency << "seed" << static_cast<int>(impl_->options.seed)
     << "balance_classes" << static_cast<int>(impl_->options.balance_classes) << "image_model_on_all_pixels"
     << static_cast<int>(impl_->options.image_model_on_all_pixels) << "stack_image_score"
     << static_cast<int>(impl_->options.stack_image_score) << "stack_context"
     << static_cast<int>(impl_->options.stack_context) << "image_context_model"
     << static_cast<int>(impl_->options.image_context_model) << "threshold_bins" << impl_->options.threshold_bins
     << "score_aggregate_level" << impl_->options.score_aggregate_level;
  // Only when set: the models trained before the option exist stay byte for byte what their recipe gives.
  if (impl_->options.mirror_image_frames)
    fs << "mirror_image_frames" << 1;
  if (impl_->options.vary_tone_frames)
    fs << "vary_tone_frames" << 1;
  fs << "}";
  fs << "variant" << toString(impl_->options.variant);
  for (int m = impl_->lastModel(); m >= 0; --m) {
    const Model& model = impl_->models[m];
    std::vector<std::string> names;
    for (const int id : model.columns)
      names.push_back(impl_->nameOf(id));
    fs << modelKey(impl_->options.variant, m) << "{";
    fs << "columns" << names;
    if (opencv) {
      fs << "boost"
         << "{";
      model.boost->write(fs);
      fs << "}";
    } else {
      // The stumps as four parallel lists: sample column (-1: a constant), threshold (x <= t goes left), leaf values.
      std::vector<int> column;
      std::vector<double> threshold, left, right;
      for (const detail::Stump& st : model.stumps) {
        column.push_back(st.column);
        threshold.push_back(st.threshold);
        left.push_back(st.left);
        right.push_back(st.right);
      }
      fs << "stumps"
         << "{"
         << "column" << column << "threshold" << threshold << "left" << left << "right" << right << "}";
    }
    fs << "}";
  }
  writeTextFile(path, fs.releaseAndGetString());
}

BmaClassifier BmaClassifier::load(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw IoError(path + ": cannot open the model file");
  std::ostringstream content;
  content << in.rdbuf();
  if (!in.good() && !in.eof())
    throw IoError(path + ": cannot read the model file");
  const std::string text = content.str();
  if (text.rfind("%YAML", 0) != 0)
    throw InputError(path + ": not a facade BMA model (expected a YAML file written by facade_train)");
  detail::requireFileStorageYaml(text, path);  // before OpenCV's parser, which some malformed YAML hangs
  try {
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    if (!fs.isOpened())
      throw InputError(path + ": not a readable YAML model file");
    const cv::FileNode root = fs.root();
    const cv::FileNode format = required(root, "format", path);
    if (!format.isString() || (format.string() != kFormat && format.string() != kOpenCvFormat))
      throw InputError(path + ": format is '" + (format.isString() ? format.string() : std::string("?")) +
                       "', this build reads '" + kFormat + "' and '" + kOpenCvFormat + "'");
    Options options;
    options.trainer = format.string() == kOpenCvFormat ? Trainer::OpenCv : Trainer::Stumps;
    options.working_width_px = readValue<int>(root, "working_width_px", path);
    options.features = readFeatureOptions(required(root, "features", path), path);
    const cv::FileNode training = required(root, "training", path);
    options.weak_count = readValue<int>(training, "weak_count", path);
    options.max_depth = readValue<int>(training, "max_depth", path);
    options.weight_trim_rate = readValue<double>(training, "weight_trim_rate", path);
    options.samples_per_frame = readValue<int>(training, "samples_per_frame", path);
    options.label_consistency = readValue<double>(training, "label_consistency", path);
    options.seed = static_cast<unsigned>(readValue<int>(training, "seed", path));
    // Written since these options exist; a model without them was trained with both off.
    if (!training["balance_classes"].empty())
      options.balance_classes = readValue<int>(training, "balance_classes", path) != 0;
    if (!training["image_model_on_all_pixels"].empty())
      options.image_model_on_all_pixels = readValue<int>(training, "image_model_on_all_pixels", path) != 0;
    if (!training["stack_image_score"].empty())
      options.stack_image_score = readValue<int>(training, "stack_image_score", path) != 0;
    if (!training["stack_context"].empty())
      options.stack_context = readValue<int>(training, "stack_context", path) != 0;
    if (!training["image_context_model"].empty())
      options.image_context_model = readValue<int>(training, "image_context_model", path) != 0;
    if (!training["mirror_image_frames"].empty())
      options.mirror_image_frames = readValue<int>(training, "mirror_image_frames", path) != 0;
    if (!training["vary_tone_frames"].empty())
      options.vary_tone_frames = readValue<int>(training, "vary_tone_frames", path) != 0;
    if (!training["threshold_bins"].empty())
      options.threshold_bins = readValue<int>(training, "threshold_bins", path);
    if (!training["score_aggregate_level"].empty())
      options.score_aggregate_level = readValue<int>(training, "score_aggregate_level", path);
    const cv::FileNode variant = required(root, "variant", path);
    try {
      options.variant = variantFromString(variant.isString() ? variant.string() : std::string());
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
    try {
      options.validate();
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
    auto impl = std::make_shared<Impl>(Impl{options, BmaFeatures(options.features), {}});
    for (int m = impl->lastModel(); m >= 0; --m) {
      const char* key = modelKey(options.variant, m);
      const cv::FileNode node = required(root, key, path);
      Model& model = impl->models[m];
      const std::vector<std::string>& stacked_names = detail::stackedColumnNames(true);
      for (const cv::FileNode& name : required(node, "columns", path)) {
        const std::string text = static_cast<std::string>(name);
        const auto stacked = std::find(stacked_names.begin(), stacked_names.end(), text);
        const int id = stacked != stacked_names.end()
                           ? impl->imageScoreId() + static_cast<int>(stacked - stacked_names.begin())
                           : impl->features.idOf(text);
        if (id < 0)
          throw InputError(path + ": " + key + " uses feature '" + text + "', which this build does not compute");
        model.columns.push_back(id);
      }
      // The stacked columns are the last columns of a stacked image + disparity model, in their order, and nowhere
      // else.
      const int wanted = m >= 1 ? impl->stackedCount() : 0;
      const auto first_stacked =
          std::find_if(model.columns.begin(), model.columns.end(), [&](int id) { return id >= impl->imageScoreId(); });
      bool in_order = model.columns.end() - first_stacked == wanted;
      for (auto c = first_stacked; in_order && c != model.columns.end(); ++c)
        in_order = *c == impl->imageScoreId() + static_cast<int>(c - first_stacked);
      if (!in_order)
        throw InputError(path + ": " + key +
                         (wanted == 0 ? " holds stacked columns (" + stacked_names.front() + ", ...) but is not stacked"
                                      : " lacks the stacked columns " +
                                            std::string(options.stack_context ? "(the image score and its context) "
                                                                              : "(" + stacked_names.front() + ") ") +
                                            "as its last columns, in order (stack_image_score is set)"));
      if (options.trainer == Trainer::OpenCv) {
        model.boost = cv::ml::Boost::create();
        model.boost->read(required(node, "boost", path));
        if (!model.boost->isTrained() || model.boost->getRoots().empty() ||
            model.boost->getVarCount() != static_cast<int>(model.columns.size()))
          throw InputError(path + ": " + key + " holds no trained boosted model over its " +
                           std::to_string(model.columns.size()) + " columns");
        try {
          model.flat = flatten(*model.boost, model.columns);
        } catch (const InputError& e) {
          throw InputError(path + ": " + key + ": " + e.what());
        }
      } else {
        const cv::FileNode stumps = required(node, "stumps", path);
        std::vector<int> column;
        std::vector<double> threshold, left, right;
        required(stumps, "column", path) >> column;
        required(stumps, "threshold", path) >> threshold;
        required(stumps, "left", path) >> left;
        required(stumps, "right", path) >> right;
        if (column.empty() || threshold.size() != column.size() || left.size() != column.size() ||
            right.size() != column.size())
          throw InputError(path + ": " + key + ": the stumps' lists are empty or of different lengths");
        for (std::size_t k = 0; k < column.size(); ++k) {
          if (column[k] < -1 || column[k] >= static_cast<int>(model.columns.size()) || !std::isfinite(threshold[k]) ||
              !std::isfinite(left[k]) || !std::isfinite(right[k]))
            throw InputError(path + ": " + key + ": stump " + std::to_string(k) +
                             " has a column outside its model's or a non-finite value");
          model.stumps.push_back({column[k], static_cast<float>(threshold[k]), left[k], right[k]});
        }
        model.flat = flatten(model.stumps, model.columns);
      }
    }
    return BmaClassifier(std::move(impl));
  } catch (const cv::Exception& e) {
    throw InputError(path + ": corrupt model file (" + e.msg + ")");
  } catch (const std::out_of_range&) {
    throw InputError(path + ": corrupt model file (a split refers to a column that does not exist)");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // OpenCV's YAML parser throws std::length_error on some malformed input
    throw InputError(path + ": corrupt model file (" + e.what() + ")");
  }
}

}  // namespace facade
