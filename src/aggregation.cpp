#include "facade/aggregation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/io.h"

namespace facade {

namespace {

/// The fine nodes coarsen() reads: an aggregate level of the hierarchy...
struct LevelNodes
{
  const AggregateLevel& level;

  int size() const { return level.size(); }
  double statistic(int v) const { return level.statistic[static_cast<std::size_t>(v)]; }
  double mass(int v) const { return level.mass[static_cast<std::size_t>(v)]; }
  double x(int v) const { return level.x[static_cast<std::size_t>(v)]; }
  double y(int v) const { return level.y[static_cast<std::size_t>(v)]; }
  /// f(t) for each neighbour t of v, ascending.
  template <class F>
  void forEachNeighbour(int v, const F& f) const
  {
    for (int k = level.neighbour_offsets[static_cast<std::size_t>(v)]; k < level.neighbour_offsets[v + 1]; ++k)
      f(level.neighbours[static_cast<std::size_t>(k)]);
  }
};

/// ...or the pixels of a CV_32F statistic image, the level below level 1: every pixel a node of mass 1 at its own
/// position, 4-connected, without adjacency lists.
class PixelNodes
{
public:
  explicit PixelNodes(const cv::Mat& statistic)
      : values_(statistic.ptr<float>()),
        width_(statistic.cols),
        count_(static_cast<int>(statistic.total())),
        column_(statistic.total()),
        row_(statistic.total())
  {
    for (int v = 0, i = 0; v < statistic.rows; ++v)
      for (int u = 0; u < width_; ++u, ++i) {
        column_[static_cast<std::size_t>(i)] = u;
        row_[static_cast<std::size_t>(i)] = v;
      }
  }

  int size() const { return count_; }
  double statistic(int v) const { return values_[v]; }
  double mass(int) const { return 1.0; }
  double x(int v) const { return column_[static_cast<std::size_t>(v)]; }
  double y(int v) const { return row_[static_cast<std::size_t>(v)]; }
  template <class F>
  void forEachNeighbour(int v, const F& f) const
  {
    // Ascending, as every level's adjacency is kept.
    const int u = column_[static_cast<std::size_t>(v)];
    if (v >= width_)
      f(v - width_);
    if (u > 0)
      f(v - 1);
    if (u + 1 < width_)
      f(v + 1);
    if (v + width_ < count_)
      f(v + width_);
  }

private:
  const float* values_;
  int width_, count_;
  std::vector<int> column_, row_;
};

/// Sorts [first, last) ascending: an insertion sort, since an aggregate has a handful of neighbours.
void sortFew(int* first, int* last)
{
  for (int* i = first; i != last; ++i) {
    const int value = *i;
    int* j = i;
    for (; j > first && *(j - 1) > value; --j)
      *j = *(j - 1);
    *j = value;
  }
}

/// One coarsening step of \p fine (LevelNodes or PixelNodes) into \p level (children, mass, statistics, adjacency);
/// returns each fine node's aggregate.
template <class Nodes>
std::vector<int> coarsen(const Nodes& fine, const MultilevelAggregation::Options& options, double scale,
                         AggregateLevel& level)
{
  const int n = fine.size();
  // w(u, v) = exp(-|s_u - s_v| / scale) >= max(min_affinity, β max_t w(v, t)) compares differences, no exp():
  // |s_u - s_v| <= min(floor, min_t |s_v - s_t| + scale · ln(1/β)).
  const double floor = -scale * std::log(options.min_affinity);
  const double slack = options.relative_affinity > 0.0 ? -scale * std::log(options.relative_affinity)
                                                       : std::numeric_limits<double>::infinity();
  const auto difference = [&](int a, int b) { return std::abs(fine.statistic(a) - fine.statistic(b)); };
  std::vector<double> relative_allowed(n), allowed(n);
  for (int v = 0; v < n; ++v) {
    double closest = std::numeric_limits<double>::infinity();
    fine.forEachNeighbour(v, [&](int t) { closest = std::min(closest, difference(v, t)); });
    relative_allowed[v] = closest + slack;
    allowed[v] = std::min(floor, relative_allowed[v]);
  }

  // Growth: each unassigned node in index order seeds an aggregate that takes its most similar qualifying
  // neighbour until it is full. Equal differences (flat regions) go to the candidate nearest the seed, so flat
  // regions form compact blobs rather than strips along the rows; then to the lower index.
  const int max_children = options.maxChildren();
  std::vector<int> aggregate_of(n, -1);
  std::vector<int> size;
  std::vector<int> members;
  for (int seed = 0; seed < n; ++seed) {
    if (aggregate_of[seed] >= 0)
      continue;
    const int id = static_cast<int>(size.size());
    aggregate_of[seed] = id;
    members.assign(1, seed);
    const double seed_x = fine.x(seed), seed_y = fine.y(seed);
    while (static_cast<int>(members.size()) < max_children) {
      int best = -1;
      double best_difference = std::numeric_limits<double>::infinity();
      double best_distance = 0.0;
      for (const int u : members)
        fine.forEachNeighbour(u, [&](int v) {
          if (aggregate_of[v] >= 0)
            return;
          const double d = difference(u, v);
          if (d > allowed[v] || d > best_difference)
            return;
          const double dx = fine.x(v) - seed_x, dy = fine.y(v) - seed_y;
          const double distance = dx * dx + dy * dy;
          if (d < best_difference || distance < best_distance || (distance == best_distance && v < best)) {
            best = v;
            best_difference = d;
            best_distance = distance;
          }
        });
      if (best < 0)
        break;
      aggregate_of[best] = id;
      members.push_back(best);
    }
    size.push_back(static_cast<int>(members.size()));
  }

  // A node left alone (its similar neighbours all taken first) joins the most similar qualifying aggregate beside
  // it that has room; without this, such nodes would be carried up level after level and stall the reduction. A
  // node of fewer than min_region_px pixels is noise rather than a region: it needs only the relative affinity.
  for (int v = 0; v < n; ++v) {
    const int own = aggregate_of[v];
    if (size[own] != 1)
      continue;
    const double limit = fine.mass(v) < options.min_region_px ? relative_allowed[v] : allowed[v];
    int best = -1;
    double best_difference = std::numeric_limits<double>::infinity();
    fine.forEachNeighbour(v, [&](int t) {
      const int target = aggregate_of[t];
      const double d = difference(v, t);
      if (target == own || size[target] >= max_children || d > limit)
        return;
      if (d < best_difference || (d == best_difference && target < best)) {
        best = target;
        best_difference = d;
      }
    });
    if (best >= 0) {
      size[own] = 0;
      ++size[best];
      aggregate_of[v] = best;
    }
  }

  // Renumber the aggregates that kept children, in seed order, and list their children.
  std::vector<int> renumbered(size.size(), -1);
  int count = 0;
  for (std::size_t a = 0; a < size.size(); ++a)
    if (size[a] > 0)
      renumbered[a] = count++;
  level.children_offsets.assign(count + 1, 0);
  for (int v = 0; v < n; ++v) {
    aggregate_of[v] = renumbered[aggregate_of[v]];
    ++level.children_offsets[aggregate_of[v] + 1];
  }
  for (int a = 0; a < count; ++a)
    level.children_offsets[a + 1] += level.children_offsets[a];
  level.children.resize(n);
  std::vector<int> next(level.children_offsets.begin(), level.children_offsets.end() - 1);
  for (int v = 0; v < n; ++v)
    level.children[next[aggregate_of[v]]++] = v;

  level.mass.assign(count, 0.0);
  level.statistic.assign(count, 0.0);
  level.x.assign(count, 0.0);
  level.y.assign(count, 0.0);
  level.neighbour_offsets.clear();
  level.neighbour_offsets.reserve(static_cast<std::size_t>(count) + 1);
  level.neighbour_offsets.push_back(0);
  level.neighbours.clear();
  std::vector<int> seen_by(count, -1);
  for (int a = 0; a < count; ++a) {
    double mass = 0.0, statistic = 0.0, x = 0.0, y = 0.0;
    const std::size_t begin = level.neighbours.size();
    for (int c = level.children_offsets[a]; c < level.children_offsets[a + 1]; ++c) {
      const int child = level.children[c];
      const double m = fine.mass(child);
      mass += m;
      statistic += m * fine.statistic(child);
      x += m * fine.x(child);
      y += m * fine.y(child);
      fine.forEachNeighbour(child, [&](int t) {
        const int b = aggregate_of[t];
        if (b != a && seen_by[b] != a) {
          seen_by[b] = a;
          level.neighbours.push_back(b);
        }
      });
    }
    sortFew(level.neighbours.data() + begin, level.neighbours.data() + level.neighbours.size());
    level.neighbour_offsets.push_back(static_cast<int>(level.neighbours.size()));
    level.mass[a] = mass;
    level.statistic[a] = statistic / mass;
    level.x[a] = x / mass;
    level.y[a] = y / mass;
  }
  return aggregate_of;
}

cv::Mat toFloatStatistic(const cv::Mat& statistic)
{
  if (statistic.empty())
    throw InputError("MultilevelAggregation: the statistic image is empty");
  if (statistic.channels() != 1)
    throw InputError("MultilevelAggregation: the statistic image has " + std::to_string(statistic.channels()) +
                     " channels, expected 1");
  const int depth = statistic.depth();
  if (depth != CV_8U && depth != CV_16U && depth != CV_32F)
    throw InputError("MultilevelAggregation: the statistic image must be CV_8U, CV_16U or CV_32F");
  cv::Mat out;
  statistic.convertTo(out, CV_32F);
  if (!cv::checkRange(out))
    throw InputError("MultilevelAggregation: the statistic image holds a NaN or infinite value");
  return out;
}

}  // namespace

const AggregateLevel& AggregateHierarchy::levelOrTop(int level) const
{
  if (levels.empty() || level < 1)
    throw InputError("AggregateHierarchy::levelOrTop: level " + std::to_string(level) + " of a hierarchy of " +
                     std::to_string(levels.size()) + " levels");
  return levels[static_cast<std::size_t>(std::min(level, levelCount()) - 1)];
}

cv::Mat AggregateHierarchy::meanOverAggregates(const cv::Mat& values, int level) const
{
  if (values.type() != CV_32FC1 || values.cols != width || values.rows != height)
    throw InputError("AggregateHierarchy::meanOverAggregates: the values must be CV_32FC1 of the hierarchy's size");
  const AggregateLevel& l = levelOrTop(level);
  std::vector<double> sum(static_cast<std::size_t>(l.size()), 0.0);
  const int* node = l.node_of_pixel.ptr<int>();
  const float* f = values.ptr<float>();
  const int n = width * height;
  for (int p = 0; p < n; ++p)
    sum[static_cast<std::size_t>(node[p])] += f[p];
  cv::Mat mean(values.size(), CV_32FC1);
  float* out = mean.ptr<float>();
  for (int p = 0; p < n; ++p)
    out[p] = static_cast<float>(sum[static_cast<std::size_t>(node[p])] / l.mass[node[p]]);
  return mean;
}

cv::Mat AggregateHierarchy::levelImage(int level) const
{
  if (level < 0 || level >= levelCount())
    throw InputError("AggregateHierarchy::levelImage: level " + std::to_string(level) + " outside 0.." +
                     std::to_string(levelCount() - 1));
  const cv::Mat& nodes = levels[level].node_of_pixel;
  cv::Mat image(nodes.size(), CV_8UC1);
  for (int v = 0; v < nodes.rows; ++v) {
    const int* in = nodes.ptr<int>(v);
    auto* out = image.ptr<std::uint8_t>(v);
    for (int u = 0; u < nodes.cols; ++u) {
      // A multiplicative hash of the index: neighbouring aggregates (close indices) get distant grays.
      const std::uint32_t hash = static_cast<std::uint32_t>(in[u]) * 2654435761u;
      out[u] = static_cast<std::uint8_t>(32 + (hash >> 24) % 224);
    }
  }
  return image;
}

void MultilevelAggregation::Options::validate() const
{
  if (levels < 1 || levels > 32)
    throw InputError("MultilevelAggregation::Options: levels = " + std::to_string(levels) + ", expected 1-32");
  if (!(reduction_factor > 0.0 && reduction_factor <= 0.5))
    throw InputError("MultilevelAggregation::Options: reduction_factor (τ) = " + std::to_string(reduction_factor) +
                     ", expected in (0, 0.5] (at least two children per aggregate)");
  if (!(statistic_scale > 0.0) || !std::isfinite(statistic_scale))
    throw InputError("MultilevelAggregation::Options: statistic_scale must be positive and finite");
  if (!(min_region_px >= 0.0) || !std::isfinite(min_region_px))
    throw InputError("MultilevelAggregation::Options: min_region_px must be finite and >= 0");
  if (!(scale_growth >= 1.0) || !std::isfinite(scale_growth))
    throw InputError("MultilevelAggregation::Options: scale_growth must be finite and >= 1");
  if (!(relative_affinity >= 0.0 && relative_affinity <= 1.0))
    throw InputError("MultilevelAggregation::Options: relative_affinity (β) must be in [0, 1]");
  if (!(min_affinity >= 0.0 && min_affinity < 1.0))
    throw InputError("MultilevelAggregation::Options: min_affinity must be in [0, 1)");
}

int MultilevelAggregation::Options::maxChildren() const
{
  return std::max(2, static_cast<int>(std::lround(1.0 / reduction_factor)));
}

MultilevelAggregation::Options MultilevelAggregation::Options::intensity()
{
  return Options{};
}

MultilevelAggregation::Options MultilevelAggregation::Options::disparity()
{
  Options options;
  options.statistic_scale = 0.5;
  return options;
}

MultilevelAggregation::MultilevelAggregation() : MultilevelAggregation(Options{}) {}

MultilevelAggregation::MultilevelAggregation(const Options& options) : options_(options)
{
  options_.validate();
}

void MultilevelAggregation::setOptions(const Options& options)
{
  options.validate();
  options_ = options;
}

AggregateHierarchy MultilevelAggregation::compute(const cv::Mat& statistic) const
{
  const cv::Mat values = toFloatStatistic(statistic);
  AggregateHierarchy hierarchy;
  hierarchy.width = values.cols;
  hierarchy.height = values.rows;
  hierarchy.levels.resize(options_.levels);

  const std::size_t n = values.total();
  double scale = options_.statistic_scale;
  for (int l = 0; l < options_.levels; ++l, scale *= options_.scale_growth) {
    AggregateLevel& level = hierarchy.levels[l];
    const std::vector<int> aggregate_of = l == 0 ? coarsen(PixelNodes(values), options_, scale, level)
                                                 : coarsen(LevelNodes{hierarchy.levels[l - 1]}, options_, scale, level);
    level.node_of_pixel.create(values.size(), CV_32SC1);
    int* to = level.node_of_pixel.ptr<int>();
    if (l == 0) {
      std::copy(aggregate_of.begin(), aggregate_of.end(), to);
    } else {
      const int* from = hierarchy.levels[l - 1].node_of_pixel.ptr<int>();
      for (std::size_t i = 0; i < n; ++i)
        to[i] = aggregate_of[from[i]];
    }
  }
  return hierarchy;
}

cv::Mat MultilevelAggregation::disparityStatistic(const cv::Mat& disparity_px)
{
  if (disparity_px.empty() || disparity_px.type() != CV_32FC1)
    throw InputError("MultilevelAggregation::disparityStatistic: expected a non-empty CV_32FC1 disparity map");
  cv::Mat out(disparity_px.size(), CV_32FC1);
  for (int v = 0; v < disparity_px.rows; ++v) {
    const float* in = disparity_px.ptr<float>(v);
    float* o = out.ptr<float>(v);
    for (int u = 0; u < disparity_px.cols; ++u)
      o[u] = std::isfinite(in[u]) && in[u] > 0.0f ? in[u] : 0.0f;
  }
  return out;
}

void writeLevelImages(const AggregateHierarchy& hierarchy, const std::string& path_prefix)
{
  for (int l = 0; l < hierarchy.levelCount(); ++l)
    writePng(path_prefix + "_level" + std::to_string(l + 1) + ".png", hierarchy.levelImage(l));
}

}  // namespace facade
