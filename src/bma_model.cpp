#include "bma_model.h"

namespace facade::detail {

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

}  // namespace facade::detail

namespace facade {

void BmaClassifier::Impl::scorePixels(BmaFrame& frame, const detail::Model& model, const std::vector<int>& pixels,
                                      cv::Mat& scores, BmaTimings* timings, const std::vector<cv::Mat>* stacked,
                                      PixelValues* shared) const
{
  const detail::FlatModel& flat = model.flat;
  // The used features that are stacked columns (the last used ids) read their values from the stacked maps.
  const auto first_stacked = static_cast<int>(
      std::lower_bound(flat.used_ids.begin(), flat.used_ids.end(), imageScoreId()) - flat.used_ids.begin());
  const int stacked_used = static_cast<int>(flat.used_ids.size()) - first_stacked;
  if (stacked_used > 0 && (!stacked || static_cast<int>(stacked->size()) <= flat.used_ids.back() - imageScoreId()))
    throw InputError("BmaClassifier: the image + disparity model needs the image-only model's scores");
  const auto stackedValues = [&](int feature) {
    return (*stacked)[static_cast<std::size_t>(flat.used_ids[static_cast<std::size_t>(feature)] - imageScoreId())]
        .ptr<float>();
  };
  float* out = scores.ptr<float>();

  // A stump model's step functions split: those over a per-aggregate feature by the aggregates they are constant
  // on (one sum per aggregate, filled the first time a pixel of it is scored), the others by pixel. OpenCV's
  // models (no steps) go tree by tree over every used feature at each pixel.
  struct Level
  {
    int hierarchy = 0, level = -1;
    const int* node_of_pixel = nullptr;
    std::vector<std::pair<const float*, const detail::FlatModel::Steps*>> steps;
    std::vector<double> sum;
    std::vector<unsigned char> done;
  };
  std::vector<Level> levels;
  // A per-pixel step function reads its feature from the frame's values (the stacked score, a shared feature) or
  // from its column of `computed`.
  struct PixelStep
  {
    const detail::FlatModel::Steps* steps = nullptr;
    const float* values = nullptr;
    int column = -1;
  };
  std::vector<PixelStep> pixel_steps;
  std::vector<int> pixel_ids;                      // catalogue ids computed per pixel, the columns of `computed`
  std::vector<std::pair<int, cv::Mat*>> to_share;  // computed columns kept for the next model
  detail::Clock::time_point start = detail::Clock::now();
  if (!flat.steps.empty()) {
    for (const detail::FlatModel::Steps& st : flat.steps) {
      if (st.feature >= first_stacked) {
        pixel_steps.push_back({&st, stackedValues(st.feature)});
        continue;
      }
      const int id = flat.used_ids[static_cast<std::size_t>(st.feature)];
      const BmaFeatures::AggregateColumn column = features.aggregateColumn(frame, id);
      if (!column.values) {
        cv::Mat* listed = nullptr;
        if (shared)
          if (const auto found = shared->find(id); found != shared->end())
            listed = &found->second;
        if (listed && !listed->empty()) {
          pixel_steps.push_back({&st, listed->ptr<float>()});
          continue;
        }
        const int c = static_cast<int>(pixel_ids.size());
        pixel_steps.push_back({&st, nullptr, c});
        if (listed) {
          listed->create(scores.size(), CV_32FC1);
          to_share.emplace_back(c, listed);
        }
        pixel_ids.push_back(id);
        continue;
      }
      auto level = std::find_if(levels.begin(), levels.end(), [&](const Level& l) {
        return l.hierarchy == column.hierarchy && l.level == column.level;
      });
      if (level == levels.end()) {
        Level l;
        l.hierarchy = column.hierarchy;
        l.level = column.level;
        l.node_of_pixel = column.node_of_pixel;
        l.sum.assign(static_cast<std::size_t>(column.aggregates), 0.0);
        l.done.assign(static_cast<std::size_t>(column.aggregates), 0);
        levels.push_back(std::move(l));
        level = levels.end() - 1;
      }
      level->steps.emplace_back(column.values, &st);
    }
  } else {
    pixel_ids.assign(flat.used_ids.begin(), flat.used_ids.begin() + first_stacked);
  }
  if (timings)
    timings->features_ms += detail::msSince(start);

  cv::Mat computed, values;
  std::vector<int> band;
  std::vector<double> sum;
  for (std::size_t begin = 0; begin < pixels.size(); begin += detail::kBandPixels) {
    const std::size_t end = std::min(pixels.size(), begin + detail::kBandPixels);
    band.assign(pixels.begin() + static_cast<std::ptrdiff_t>(begin), pixels.begin() + static_cast<std::ptrdiff_t>(end));
    start = detail::Clock::now();
    if (!pixel_ids.empty())
      features.compute(frame, pixel_ids, band, computed);
    for (const auto& [c, values_of] : to_share) {
      float* keep = values_of->ptr<float>();
      for (std::size_t i = 0; i < band.size(); ++i)
        keep[band[i]] = computed.at<float>(static_cast<int>(i), c);
    }
    if (timings)
      timings->features_ms += detail::msSince(start);
    start = detail::Clock::now();
    if (flat.steps.empty()) {
      // The trees read the used features in used_ids order, the stacked columns last.
      if (stacked_used > 0) {
        values.create(static_cast<int>(band.size()), computed.cols + stacked_used, CV_32FC1);
        if (computed.cols > 0)
          computed.copyTo(values.colRange(0, computed.cols));
        for (int k = 0; k < stacked_used; ++k) {
          const float* v = stackedValues(first_stacked + k);
          for (std::size_t i = 0; i < band.size(); ++i)
            values.at<float>(static_cast<int>(i), computed.cols + k) = v[band[i]];
        }
      } else {
        values = computed;
      }
      for (std::size_t i = 0; i < band.size(); ++i)
        out[band[i]] = static_cast<float>(flat.sum(values.ptr<float>(static_cast<int>(i))));
    } else {
      // Step function by step function over the band, each pixel's sum in the same order: its per-pixel features'
      // steps, then its aggregates' sums level by level.
      sum.assign(band.size(), flat.steps_base);
      for (const PixelStep& ps : pixel_steps) {
        const detail::FlatModel::Steps& st = *ps.steps;
        if (ps.values) {
          for (std::size_t i = 0; i < band.size(); ++i)
            sum[i] += st.at(ps.values[band[i]]);
        } else {
          const float* x = computed.ptr<float>() + ps.column;
          const std::size_t step = computed.step1();
          for (std::size_t i = 0; i < band.size(); ++i)
            sum[i] += st.at(x[i * step]);
        }
      }
      for (Level& level : levels)
        for (std::size_t i = 0; i < band.size(); ++i) {
          const auto a = static_cast<std::size_t>(level.node_of_pixel[band[i]]);
          if (!level.done[a]) {
            double g = 0.0;
            for (const auto& [column, st] : level.steps)
              g += st->at(column[a]);
            level.sum[a] = g;
            level.done[a] = 1;
          }
          sum[i] += level.sum[a];
        }
      for (std::size_t i = 0; i < band.size(); ++i)
        out[band[i]] = static_cast<float>(sum[i]);
    }
    if (timings)
      timings->prediction_ms += detail::msSince(start);
  }
}

}  // namespace facade
