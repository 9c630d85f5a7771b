#include "facade/bma_classifier.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "facade/errors.h"
#include "facade/io.h"
#include "real_adaboost.h"
#include "stopwatch.h"

namespace facade {

namespace {

using detail::Clock;
using detail::msSince;

// Version 2 holds stumps of the library's own trainer; version 1 (still read and written for Trainer::OpenCv)
// OpenCV's cv::ml::Boost models.
constexpr const char* kFormat = "facade-bma/2";
constexpr const char* kOpenCvFormat = "facade-bma/1";
// The stacked column of the image + disparity model: the image-only model's F at the pixel
// (Options::stack_image_score).
constexpr const char* kImageScoreName = "image_model.score";
// Frames are split into this many groups to give the stacked column scores of models that did not see the frame.
constexpr int kStackFolds = 2;
// Pixels scored per call to BmaFeatures::compute: the used features of this many pixels stay in cache.
constexpr int kBandPixels = 4096;

/// One trained model flattened for evaluation: its trees over the catalogue features it uses.
struct FlatModel
{
  struct Node
  {
    int feature = -1;  // index into used_ids; -1 = leaf
    float threshold = 0.0f;
    int left = -1;
    int right = -1;
    double value = 0.0;
  };
  /// A tree of depth ≤ 1 (the default weak learner), laid out for a branch-free walk.
  struct Stump
  {
    int feature = 0;  // index into used_ids, or -1 for a single leaf (left == right)
    float threshold = 0.0f;
    double left = 0.0;
    double right = 0.0;
  };
  std::vector<Node> nodes;
  std::vector<int> roots;
  std::vector<int> used_ids;  // catalogue ids, ascending
  std::vector<Stump> stumps;  // one per tree when every tree is a stump or a leaf, else empty
  /// The stump trainer's models as a sum of step functions, one per used feature: the stumps on feature k add
  /// Σ right + Σ_{thresholds ≥ x} (left − right), found by one binary search instead of one comparison per stump.
  /// Empty for OpenCV's models, which are summed stump by stump in tree order to match OpenCV to the bit.
  struct Steps
  {
    int feature = 0;
    std::vector<float> thresholds;  // ascending
    std::vector<double> suffix;     // suffix[i] = Σ_{j ≥ i} (left_j − right_j); suffix.back() = 0
  };
  std::vector<Steps> steps;
  double steps_base = 0.0;  // Σ right over the stumps, and the constant stumps' values

  void buildSteps()
  {
    steps.clear();
    steps_base = 0.0;
    std::vector<std::vector<std::pair<float, double>>> by_feature(used_ids.size());
    for (const Stump& t : stumps) {
      if (t.feature < 0) {
        steps_base += t.left;
        continue;
      }
      steps_base += t.right;
      by_feature[static_cast<std::size_t>(t.feature)].emplace_back(t.threshold, t.left - t.right);
    }
    for (std::size_t k = 0; k < by_feature.size(); ++k) {
      auto& list = by_feature[k];
      if (list.empty())
        continue;
      std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      Steps st;
      st.feature = static_cast<int>(k);
      st.suffix.assign(list.size() + 1, 0.0);
      for (std::size_t i = list.size(); i-- > 0;)
        st.suffix[i] = st.suffix[i + 1] + list[i].second;
      for (const auto& [threshold, delta] : list)
        st.thresholds.push_back(threshold);
      steps.push_back(std::move(st));
    }
  }

  /// F = Σ over trees of the leaf reached, the sum cv::ml::Boost::predict(..., PREDICT_SUM) returns: an ordered
  /// split sends x <= c to the left child (a NaN would go right; features are always finite here). Summed in double
  /// in tree order, as OpenCV does, so the two agree to the bit.
  double sum(const float* x) const
  {
    double f = 0.0;
    if (!steps.empty()) {
      f = steps_base;
      for (const Steps& st : steps) {
        // x <= t for every threshold from the first t >= x on: its index is the count of thresholds below x,
        // counted without branches when there are few (most features carry one to three stumps).
        const float v = x[st.feature];
        const std::size_t n = st.thresholds.size();
        std::size_t below = 0;
        if (n <= 16) {
          for (std::size_t i = 0; i < n; ++i)
            below += st.thresholds[i] < v;
        } else {
          below = static_cast<std::size_t>(std::lower_bound(st.thresholds.begin(), st.thresholds.end(), v) -
                                           st.thresholds.begin());
        }
        f += st.suffix[below];
      }
      return f;
    }
    if (!stumps.empty()) {
      for (const Stump& t : stumps)
        f += t.feature < 0 || x[t.feature] <= t.threshold ? t.left : t.right;
      return f;
    }
    for (const int root : roots) {
      int n = root;
      while (nodes[n].feature >= 0)
        n = x[nodes[n].feature] <= nodes[n].threshold ? nodes[n].left : nodes[n].right;
      f += nodes[n].value;
    }
    return f;
  }
};

/// The trees of \p boost, whose sample columns are the catalogue ids \p columns.
FlatModel flatten(const cv::ml::Boost& boost, const std::vector<int>& columns)
{
  FlatModel flat;
  const std::vector<cv::ml::DTrees::Node>& nodes = boost.getNodes();
  const std::vector<cv::ml::DTrees::Split>& splits = boost.getSplits();
  std::vector<int> used;
  for (const cv::ml::DTrees::Node& node : nodes)
    if (node.split >= 0)
      used.push_back(columns.at(splits.at(node.split).varIdx));
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  flat.used_ids = used;
  flat.roots = boost.getRoots();
  flat.nodes.resize(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    FlatModel::Node& out = flat.nodes[i];
    out.value = nodes[i].value;
    out.left = nodes[i].left;
    out.right = nodes[i].right;
    if (nodes[i].split < 0)
      continue;
    const cv::ml::DTrees::Split& split = splits[nodes[i].split];
    // OpenCV 4's training never sets `inversed`, and every variable here is ordered (no categorical subsets): a
    // model that has either was not written by facade_train.
    if (split.inversed || !boost.getSubsets().empty())
      throw InputError(
          "BmaClassifier: a tree holds an inverted or categorical split, which this reader does not evaluate");
    const int id = columns.at(split.varIdx);
    out.feature = static_cast<int>(std::lower_bound(used.begin(), used.end(), id) - used.begin());
    out.threshold = split.c;
  }
  for (const int root : flat.roots) {
    const FlatModel::Node& r = flat.nodes[root];
    if (r.feature < 0) {
      flat.stumps.push_back({-1, 0.0f, r.value, r.value});
      continue;
    }
    const FlatModel::Node& left = flat.nodes[r.left];
    const FlatModel::Node& right = flat.nodes[r.right];
    if (left.feature >= 0 || right.feature >= 0) {
      flat.stumps.clear();  // a deeper tree: walk the nodes
      break;
    }
    flat.stumps.push_back({r.feature, r.threshold, left.value, right.value});
  }
  return flat;
}

/// Stumps over sample columns laid out as flatten() lays out an OpenCV model's.
FlatModel flatten(const std::vector<detail::Stump>& stumps, const std::vector<int>& columns)
{
  FlatModel flat;
  for (const detail::Stump& s : stumps)
    if (s.column >= 0)
      flat.used_ids.push_back(columns.at(static_cast<std::size_t>(s.column)));
  std::sort(flat.used_ids.begin(), flat.used_ids.end());
  flat.used_ids.erase(std::unique(flat.used_ids.begin(), flat.used_ids.end()), flat.used_ids.end());
  for (const detail::Stump& s : stumps) {
    if (s.column < 0) {
      flat.stumps.push_back({-1, 0.0f, s.left, s.left});
      continue;
    }
    const int id = columns.at(static_cast<std::size_t>(s.column));
    const int feature =
        static_cast<int>(std::lower_bound(flat.used_ids.begin(), flat.used_ids.end(), id) - flat.used_ids.begin());
    flat.stumps.push_back({feature, s.threshold, s.left, s.right});
  }
  flat.buildSteps();
  return flat;
}

struct Model
{
  cv::Ptr<cv::ml::Boost> boost;       // Trainer::OpenCv
  std::vector<detail::Stump> stumps;  // Trainer::Stumps
  std::vector<int> columns;           // catalogue id of each sample column
  FlatModel flat;

  /// F of one sample row over the model's columns.
  double score(const cv::Mat& row) const
  {
    return boost ? boost->predict(row, cv::noArray(), cv::ml::DTrees::PREDICT_SUM)
                 : detail::stumpSum(stumps, row.ptr<float>());
  }
};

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
     << static_cast<int>(o.geometry) << "geometry_windows_px" << o.geometry_windows_px << "}";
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
  return o;
}

const char* modelKey(BmaClassifier::Variant variant, int m)
{
  if (variant != BmaClassifier::Variant::BmaD)
    return "model";
  return m == 1 ? "disparity_model" : "image_model";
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

struct BmaClassifier::Impl
{
  Options options;
  BmaFeatures features;
  Model models[2];  // BmaD: [0] image only, [1] image + disparity; the other variants: [0] only

  bool twoModels() const { return options.variant == Variant::BmaD; }
  const Model& model(bool disparity_model) const { return models[disparity_model && twoModels() ? 1 : 0]; }

  /// The sample columns of model \p m.
  std::vector<int> columnsOf(int m) const
  {
    std::vector<int> columns;
    for (std::size_t id = 0; id < features.specs().size(); ++id) {
      const FeatureSpec& spec = features.specs()[id];
      const bool wanted = options.variant == Variant::PointHaar
                              ? spec.source == FeatureSource::Pixel && !spec.uses_disparity
                              : m == 1 || !spec.uses_disparity;
      if (wanted)
        columns.push_back(static_cast<int>(id));
    }
    if (m == 1 && options.stack_image_score)
      columns.push_back(imageScoreId());
    return columns;
  }

  /// The id that stands for the stacked image score among a model's columns: one past the catalogue's.
  int imageScoreId() const { return static_cast<int>(features.specs().size()); }
  std::string nameOf(int id) const
  {
    return id == imageScoreId() ? std::string(kImageScoreName) : features.specs()[static_cast<std::size_t>(id)].name;
  }

  /// F of \p model at \p pixels of \p frame into \p scores (indexed like the frame's pixels). A model that uses the
  /// stacked image score (the last of its used ids) reads it from \p image_scores, the image-only model's F.
  void scorePixels(BmaFrame& frame, const Model& model, const std::vector<int>& pixels, cv::Mat& scores,
                   BmaTimings* timings, const cv::Mat* image_scores = nullptr) const
  {
    const bool stacked = !model.flat.used_ids.empty() && model.flat.used_ids.back() == imageScoreId();
    if (stacked && !image_scores)
      throw InputError("BmaClassifier: the image + disparity model needs the image-only model's scores");
    const std::vector<int> catalogue_ids(model.flat.used_ids.begin(), model.flat.used_ids.end() - (stacked ? 1 : 0));
    cv::Mat values;
    std::vector<int> band;
    float* out = scores.ptr<float>();
    for (std::size_t begin = 0; begin < pixels.size(); begin += kBandPixels) {
      const std::size_t end = std::min(pixels.size(), begin + kBandPixels);
      band.assign(pixels.begin() + static_cast<std::ptrdiff_t>(begin),
                  pixels.begin() + static_cast<std::ptrdiff_t>(end));
      Clock::time_point start = Clock::now();
      if (stacked) {
        cv::Mat computed;
        features.compute(frame, catalogue_ids, band, computed);
        values.create(computed.rows, computed.cols + 1, CV_32FC1);
        computed.copyTo(values.colRange(0, computed.cols));
        const float* f = image_scores->ptr<float>();
        for (std::size_t i = 0; i < band.size(); ++i)
          values.at<float>(static_cast<int>(i), computed.cols) = f[band[i]];
      } else {
        features.compute(frame, catalogue_ids, band, values);
      }
      if (timings)
        timings->features_ms += msSince(start);
      start = Clock::now();
      for (std::size_t i = 0; i < band.size(); ++i)
        out[band[i]] = static_cast<float>(model.flat.sum(values.ptr<float>(static_cast<int>(i))));
      if (timings)
        timings->prediction_ms += msSince(start);
    }
  }
};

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

BmaClassifier BmaClassifier::train(const std::vector<BmaTrainingFrame>& frames, const Options& options,
                                   BmaTrainingStats* stats, const Progress& progress)
{
  options.validate();
  if (frames.empty())
    throw InputError("BmaClassifier::train: no training frames");
  auto impl = std::make_shared<Impl>(Impl{options, BmaFeatures(options.features), {}});
  const int model_count = impl->twoModels() ? 2 : 1;
  for (int m = 0; m < model_count; ++m)
    impl->models[m].columns = impl->columnsOf(m);

  BmaTrainingStats local;
  BmaTrainingStats& s = stats ? *stats : local;
  s = BmaTrainingStats{};
  std::mt19937 rng(options.seed);
  cv::Mat samples[2], responses[2];
  // With stacking: each image + disparity sample's values over the image-only model's columns, and the frame of every
  // sample of both models (for the stacking folds).
  const bool stacking = impl->twoModels() && options.stack_image_score;
  cv::Mat stack_values;
  std::vector<int> frame_of[2];
  const Clock::time_point features_start = Clock::now();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const BmaTrainingFrame& frame = frames[f];
    const std::string what = "BmaClassifier::train: frame " + (frame.name.empty() ? std::to_string(f) : frame.name);
    checkFrame(frame.image, frame.disparity_px, what);
    if (frame.building.type() != CV_8UC1 || frame.building.size() != frame.image.size())
      throw InputError(what + ": the building labels must be CV_8UC1 of the image's size");
    if (!(frame.sample_weight > 0.0) || !std::isfinite(frame.sample_weight))
      throw InputError(what + ": sample_weight must be finite and positive");
    cv::Mat image, disparity;
    toWorkingResolution(options.working_width_px, frame.image, frame.disparity_px, image, disparity);
    const cv::Mat building = resizedNearest(frame.building, image.size());
    BmaFrame prepared = [&] {
      try {
        return impl->features.prepare(image, disparity,
                                      workingGeometry(frame.geometry, frame.image.cols, options.working_width_px));
      } catch (const InputError& e) {
        throw InputError(what + ": " + e.what());
      }
    }();
    // §3.4: BMA+D trains on pixels consistent up both hierarchies, split by valid disparity; appearance-only BMA on
    // pixels consistent up the intensity hierarchy; point + Haar boosting, which has no aggregates, on all pixels.
    cv::Mat consistent(image.size(), CV_8UC1, cv::Scalar(255));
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
      // A uniform sample without replacement (partial Fisher-Yates) of each class, in pixel order.
      const auto draw = [&](std::vector<int>& from, std::size_t take) {
        take = std::min(take, from.size());
        for (std::size_t i = 0; i < take; ++i)
          std::swap(from[i], from[std::uniform_int_distribution<std::size_t>(i, from.size() - 1)(rng)]);
        from.resize(take);
      };
      const std::size_t wanted =
          static_cast<std::size_t>(std::lround(options.samples_per_frame * frames[f].sample_weight));
      if (options.balance_classes) {
        // Half each; the other class fills in what one lacks.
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
      if (chosen.empty())
        continue;
      cv::Mat values;
      std::vector<int> columns = impl->models[m].columns;
      if (stacking && m == 1) {
        columns.pop_back();  // the stacked score, filled in once the image-only models exist
        cv::Mat image_values;
        impl->features.compute(prepared, impl->models[0].columns, chosen, image_values);
        stack_values.push_back(image_values);
      }
      impl->features.compute(prepared, columns, chosen, values);
      if (stacking && m == 1)
        cv::hconcat(values, cv::Mat::zeros(values.rows, 1, CV_32FC1), values);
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
      // Each image + disparity sample gets the score of an image-only model trained without its frame's fold (the
      // final model where a fold's complement has one class only).
      const int score_column = samples[1].cols - 1;
      for (int fold = 0; fold < kStackFolds; ++fold) {
        cv::Mat x, y;
        for (int i = 0; i < samples[0].rows; ++i)
          if (frame_of[0][static_cast<std::size_t>(i)] % kStackFolds != fold) {
            x.push_back(samples[0].row(i));
            y.push_back(responses[0].row(i));
          }
        const Model other = twoClasses(y) ? trainModel(x, y, impl->models[0].columns) : impl->models[0];
        for (int i = 0; i < samples[1].rows; ++i)
          if (frame_of[1][static_cast<std::size_t>(i)] % kStackFolds == fold)
            samples[1].at<float>(i, score_column) = static_cast<float>(other.score(stack_values.row(i)));
      }
    }
    impl->models[m] = trainModel(samples[m], responses[m], impl->models[m].columns);
    if (progress)
      progress(std::string("model ") + name, m + 1, model_count);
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
  cv::Mat image_scores;
  if (disparity_model && impl_->twoModels() && impl_->options.stack_image_score) {
    image_scores.create(working_image.size(), CV_32FC1);
    impl_->scorePixels(frame, impl_->models[0], pixels, image_scores, nullptr);
  }
  impl_->scorePixels(frame, impl_->model(disparity_model), pixels, scores, nullptr,
                     image_scores.empty() ? nullptr : &image_scores);
  return scores;
}

cv::Mat BmaClassifier::predict(const cv::Mat& image, const cv::Mat& disparity_px,
                               const std::optional<SceneGeometry>& geometry, BmaTimings* timings) const
{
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

  std::vector<int> pixels[2];
  const std::uint8_t* valid = frame.validDisparity().ptr<std::uint8_t>();
  for (int p = 0; p < static_cast<int>(working_image.total()); ++p)
    pixels[valid[p] ? 1 : 0].push_back(p);
  cv::Mat scores(working_image.size(), CV_32FC1);
  if (impl_->twoModels() && impl_->options.stack_image_score) {
    // The image-only model's F on every pixel; the image + disparity model's replaces it where there is a disparity.
    std::vector<int> every(working_image.total());
    for (std::size_t p = 0; p < every.size(); ++p)
      every[p] = static_cast<int>(p);
    cv::Mat image_scores(working_image.size(), CV_32FC1);
    impl_->scorePixels(frame, impl_->models[0], every, image_scores, &t);
    image_scores.copyTo(scores);
    impl_->scorePixels(frame, impl_->models[1], pixels[1], scores, &t, &image_scores);
  } else if (impl_->twoModels()) {
    for (int m = 0; m < 2; ++m)
      impl_->scorePixels(frame, impl_->models[m], pixels[m], scores, &t);
  } else {
    pixels[0].insert(pixels[0].end(), pixels[1].begin(), pixels[1].end());
    impl_->scorePixels(frame, impl_->models[0], pixels[0], scores, &t);
  }

  if (impl_->options.score_aggregate_level > 0 && frame.intensityHierarchy().levelCount() > 0) {
    // The mean F over each aggregate of the chosen level.
    // A frame whose coarsening stopped early (a small or flat image) uses its top level.
    const AggregateHierarchy& hierarchy = frame.intensityHierarchy();
    const AggregateLevel& level = hierarchy.levels[static_cast<std::size_t>(
        std::min(impl_->options.score_aggregate_level, hierarchy.levelCount()) - 1)];
    std::vector<double> sum(static_cast<std::size_t>(level.size()), 0.0);
    const int* node = level.node_of_pixel.ptr<int>();
    float* f = scores.ptr<float>();
    const int n = static_cast<int>(scores.total());
    for (int p = 0; p < n; ++p)
      sum[static_cast<std::size_t>(node[p])] += f[p];
    for (int p = 0; p < n; ++p)
      f[p] = static_cast<float>(sum[static_cast<std::size_t>(node[p])] / level.mass[node[p]]);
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
     << static_cast<int>(impl_->options.stack_image_score) << "threshold_bins" << impl_->options.threshold_bins
     << "score_aggregate_level" << impl_->options.score_aggregate_level << "}";
  fs << "variant" << toString(impl_->options.variant);
  for (int m = impl_->twoModels() ? 1 : 0; m >= 0; --m) {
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
    for (int m = impl->twoModels() ? 1 : 0; m >= 0; --m) {
      const char* key = modelKey(options.variant, m);
      const cv::FileNode node = required(root, key, path);
      Model& model = impl->models[m];
      for (const cv::FileNode& name : required(node, "columns", path)) {
        const std::string text = static_cast<std::string>(name);
        const int id = text == kImageScoreName ? impl->imageScoreId() : impl->features.idOf(text);
        if (id < 0)
          throw InputError(path + ": " + key + " uses feature '" + text + "', which this build does not compute");
        model.columns.push_back(id);
      }
      // The stacked score is the last column of a stacked image + disparity model, and nowhere else.
      const bool wants_score = m == 1 && impl->twoModels() && options.stack_image_score;
      const auto score_at = std::find(model.columns.begin(), model.columns.end(), impl->imageScoreId());
      if (wants_score ? (model.columns.empty() || score_at != model.columns.end() - 1)
                      : score_at != model.columns.end())
        throw InputError(path + ": " + key + (wants_score ? " lacks " : " holds ") + "the column " + kImageScoreName +
                         (wants_score ? " as its last column (stack_image_score is set)" : " but is not stacked"));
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
  }
}

}  // namespace facade
