// BmaFeatures' per-aggregate tables (§3.3): moments, shape, context, histograms, relative Haar, Gabor, colour,
// texture, disparity gradients and geometry, one table per hierarchy, level and group (private to libfacade;
// bma_frame_data.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <utility>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bma_frame_data.h"
#include "facade/errors.h"

namespace facade::detail {

namespace {

Table computeGeometry(detail::BmaFrameData& d, const AggregateLevel& level)
{
  requireHeight(d);
  const int count = level.size();
  std::vector<std::array<double, 10>> sums(count, std::array<double, 10>{});
  std::vector<double> height_sum(count, 0.0);
  std::vector<float> height_min(count, std::numeric_limits<float>::infinity()), height_max(count, -height_min[0]);
  const int* node = level.node_of_pixel.ptr<int>();
  const double cu = 0.5 * d.width, cv = 0.5 * d.height;
  for (int v = 0, p = 0; v < d.height_m.rows; ++v) {
    const float* s = d.statistic.ptr<float>(v);
    const float* h = d.height_m.ptr<float>(v);
    for (int u = 0; u < d.width; ++u, ++p) {
      if (!(s[u] > 0.0f))
        continue;
      const int a = node[p];
      const double x = u - cu, y = v - cv, z = s[u];
      std::array<double, 10>& t = sums[a];
      t[0] += 1.0, t[1] += x, t[2] += y, t[3] += z, t[4] += x * x, t[5] += x * y, t[6] += y * y;
      t[7] += x * z, t[8] += y * z, t[9] += z * z;
      height_sum[a] += h[u];
      height_min[a] = std::min(height_min[a], h[u]);
      height_max[a] = std::max(height_max[a], h[u]);
    }
  }
  Table t(kGeometryCount, std::vector<float>(count));
  for (int a = 0; a < count; ++a) {
    const double valid = sums[a][0];
    t[kValidShare][a] = static_cast<float>(valid / level.mass[a]);
    double pa = 0.0, pb = 0.0, pc = 0.0, rms = 0.0;
    const bool plane = solvePlaneSums(sums[a].data(), pa, pb, pc, rms);
    t[kPlaneRms][a] = plane ? static_cast<float>(rms) : kNoPlane;
    t[kPlaneTilt][a] = plane ? planeTiltDeg(*d.geometry, pa, pb, pc - pa * cu - pb * cv) : kNoPlane;
    t[kHeightMean][a] = valid > 0.0 ? static_cast<float>(height_sum[a] / valid) : kNoHeightM;
    t[kHeightMin][a] = valid > 0.0 ? height_min[a] : kNoHeightM;
    t[kHeightMax][a] = valid > 0.0 ? height_max[a] : kNoHeightM;
  }
  return t;
}

/// The statistic of hierarchy \p h at pixel index p.
float statisticAt(const detail::BmaFrameData& d, int h, int p)
{
  return h == kIntensity ? static_cast<float>(d.gray.ptr<std::uint8_t>()[p]) : d.statistic.ptr<float>()[p];
}

int histogramBin(const BmaFeatures::Options& o, int h, float s)
{
  if (h == kIntensity)
    return std::min(o.intensity_bins - 1, static_cast<int>(s) * o.intensity_bins / 256);
  const int bin = static_cast<int>(std::floor(s / o.max_histogram_disparity_px * o.disparity_bins));
  return std::clamp(bin, 0, o.disparity_bins - 1);
}

const Boxes& requireBoxes(detail::BmaFrameData& d, int h, int l)
{
  const auto key = std::make_pair(h, l);
  auto found = d.boxes.find(key);
  if (found != d.boxes.end())
    return found->second;
  const AggregateLevel& level = d.hierarchies[h].levels[l];
  const int count = level.size();
  Boxes b{std::vector<int>(count, d.width), std::vector<int>(count, -1), std::vector<int>(count, d.height),
          std::vector<int>(count, -1)};
  if (l > 0) {
    // An aggregate's box bounds its children's boxes (exact: min and max in any order), a pass over the level
    // below instead of the pixels.
    const Boxes& below = requireBoxes(d, h, l - 1);
    for (int a = 0; a < count; ++a)
      for (int c = level.children_offsets[a]; c < level.children_offsets[a + 1]; ++c) {
        const auto child = static_cast<std::size_t>(level.children[static_cast<std::size_t>(c)]);
        b.x0[a] = std::min(b.x0[a], below.x0[child]);
        b.x1[a] = std::max(b.x1[a], below.x1[child]);
        b.y0[a] = std::min(b.y0[a], below.y0[child]);
        b.y1[a] = std::max(b.y1[a], below.y1[child]);
      }
    return d.boxes.emplace(key, std::move(b)).first->second;
  }
  // Level 1 from its pixels, each aggregate's four bounds grown together (the pixels visit the aggregates in no
  // order), then split.
  struct Box
  {
    int x0, x1, y0, y1;
  };
  std::vector<Box> grown(static_cast<std::size_t>(count), Box{d.width, -1, d.height, -1});
  const int* node = level.node_of_pixel.ptr<int>();
  for (int v = 0, p = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u, ++p) {
      Box& a = grown[static_cast<std::size_t>(node[p])];
      a.x0 = std::min(a.x0, u);
      a.x1 = std::max(a.x1, u);
      a.y0 = std::min(a.y0, v);
      a.y1 = std::max(a.y1, v);
    }
  for (int a = 0; a < count; ++a) {
    const Box& g = grown[static_cast<std::size_t>(a)];
    b.x0[a] = g.x0;
    b.x1[a] = g.x1;
    b.y0[a] = g.y0;
    b.y1[a] = g.y1;
  }
  return d.boxes.emplace(key, std::move(b)).first->second;
}

Table computeBase(detail::BmaFrameData& d, int h, int l)
{
  const AggregateLevel& level = d.hierarchies[h].levels[l];
  const Boxes& box = requireBoxes(d, h, l);
  const int count = level.size();
  // One aggregate's sums together (one cache line): the pixels visit the aggregates in no order.
  struct Sums
  {
    double s1 = 0.0, s2 = 0.0, s3 = 0.0, x1 = 0.0, y1 = 0.0, x2 = 0.0, y2 = 0.0, xy = 0.0;
  };
  std::vector<Sums> sums(static_cast<std::size_t>(count));
  const int* node = level.node_of_pixel.ptr<int>();
  for (int v = 0, p = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u, ++p) {
      Sums& a = sums[static_cast<std::size_t>(node[p])];
      const double s = statisticAt(d, h, p);
      a.s1 += s;
      a.s2 += s * s;
      a.s3 += s * s * s;
      a.x1 += u;
      a.y1 += v;
      a.x2 += static_cast<double>(u) * u;
      a.y2 += static_cast<double>(v) * v;
      a.xy += static_cast<double>(u) * v;
    }
  const double area = static_cast<double>(d.width) * d.height;
  Table t(kBaseCount, std::vector<float>(count));
  for (int a = 0; a < count; ++a) {
    const Sums& z = sums[static_cast<std::size_t>(a)];
    const double m = level.mass[a];
    const double mean = z.s1 / m;
    const double e2 = z.s2 / m, e3 = z.s3 / m;
    const double mx = z.x1 / m, my = z.y1 / m;
    const double vx = std::max(0.0, z.x2 / m - mx * mx), vy = std::max(0.0, z.y2 / m - my * my);
    const double cxy = z.xy / m - mx * my;
    const double w = box.x1[a] - box.x0[a] + 1.0, hgt = box.y1[a] - box.y0[a] + 1.0;
    // Eigenvalues of the 2×2 spatial covariance.
    const double half_trace = 0.5 * (vx + vy);
    const double root = std::sqrt(std::max(0.0, 0.25 * (vx - vy) * (vx - vy) + cxy * cxy));
    const double l1 = half_trace + root, l2 = std::max(0.0, half_trace - root);
    t[kBaseMean][a] = static_cast<float>(mean);
    t[kBaseM2][a] = static_cast<float>(std::max(0.0, e2 - mean * mean));
    t[kBaseM3][a] = static_cast<float>(e3 - 3.0 * mean * e2 + 2.0 * mean * mean * mean);
    t[kBaseX][a] = static_cast<float>(mx / d.width);
    t[kBaseY][a] = static_cast<float>(my / d.height);
    t[kBaseMx2][a] = static_cast<float>(vx / (static_cast<double>(d.width) * d.width));
    t[kBaseMy2][a] = static_cast<float>(vy / (static_cast<double>(d.height) * d.height));
    t[kBaseElongation][a] = static_cast<float>(hgt / w);
    t[kBaseRectangularity][a] = static_cast<float>((w * hgt - m) / (w * hgt));
    t[kBasePcaL1][a] = static_cast<float>(l1 / area);
    t[kBasePcaL2][a] = static_cast<float>(l2 / area);
    t[kBasePcaRatio][a] = static_cast<float>(l1 > 0.0 ? l2 / l1 : 1.0);
    t[kBasePcaCov][a] = static_cast<float>(cxy / area);
    t[kBaseMass][a] = static_cast<float>(m / area);
    t[kBaseNeighbours][a] = static_cast<float>(level.neighbourCount(a));
  }
  return t;
}

Table computeContext(const AggregateLevel& level)
{
  const int count = level.size();
  Table t(3, std::vector<float>(count, 0.0f));
  for (int a = 0; a < count; ++a) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0, sum = 0.0;
    for (int k = level.neighbour_offsets[a]; k < level.neighbour_offsets[a + 1]; ++k) {
      const double dist = std::abs(level.statistic[a] - level.statistic[level.neighbours[k]]);
      lo = std::min(lo, dist);
      hi = std::max(hi, dist);
      sum += dist;
    }
    const int n = level.neighbourCount(a);
    if (n > 0) {
      t[0][a] = static_cast<float>(lo);
      t[1][a] = static_cast<float>(hi);
      t[2][a] = static_cast<float>(sum / n);
    }
  }
  return t;
}

/// How many pixels of each aggregate of level \p l of hierarchy \p h fall in each of \p bins bins of a per-pixel bin
/// index (\p bin_of(pixel index)), one column per bin; kept in the frame under \p source, which names the map.
template <class BinOf>
const Table& requireCounts(detail::BmaFrameData& d, int h, int l, int source, int bins, const BinOf& bin_of)
{
  const auto key = std::make_tuple(h, l, source);
  auto found = d.counts.find(key);
  if (found != d.counts.end())
    return found->second;
  const AggregateLevel& level = d.hierarchies[h].levels[l];
  Table t(bins, std::vector<float>(level.size(), 0.0f));
  if (l == 0) {
    const int* node = level.node_of_pixel.ptr<int>();
    const int n = d.width * d.height;
    for (int p = 0; p < n; ++p)
      t[bin_of(p)][node[p]] += 1.0f;
  } else {
    // Whole numbers below 2^24 add exactly in float, in any order: the children's counts instead of the pixels.
    const Table& below = requireCounts(d, h, l - 1, source, bins, bin_of);
    for (int b = 0; b < bins; ++b)
      for (int a = 0; a < level.size(); ++a) {
        float sum = 0.0f;
        for (int c = level.children_offsets[a]; c < level.children_offsets[a + 1]; ++c)
          sum += below[b][static_cast<std::size_t>(level.children[static_cast<std::size_t>(c)])];
        t[b][a] = sum;
      }
  }
  return d.counts.emplace(key, std::move(t)).first->second;
}

/// Histograms over each aggregate's pixels of a per-pixel bin index (requireCounts()), normalised by the mass
/// (Eq. 4).
template <class BinOf>
Table histogramTable(detail::BmaFrameData& d, int h, int l, int source, int bins, const BinOf& bin_of)
{
  const AggregateLevel& level = d.hierarchies[h].levels[l];
  Table t = requireCounts(d, h, l, source, bins, bin_of);
  for (int b = 0; b < bins; ++b)
    for (int a = 0; a < level.size(); ++a)
      t[b][a] /= static_cast<float>(level.mass[a]);
  return t;
}

/// Per-aggregate means of per-pixel maps.
Table meanTable(const detail::BmaFrameData& d, const AggregateLevel& level, const std::vector<const cv::Mat*>& maps)
{
  Table t(maps.size(), std::vector<float>(level.size(), 0.0f));
  const int* node = level.node_of_pixel.ptr<int>();
  const int n = d.width * d.height;
  // All maps in one pass, an aggregate's sums side by side: sum[a · M + m].
  const std::size_t count = maps.size();
  std::vector<const float*> values(count);
  for (std::size_t m = 0; m < count; ++m)
    values[m] = maps[m]->ptr<float>();
  std::vector<double> sum(static_cast<std::size_t>(level.size()) * count, 0.0);
  for (int p = 0; p < n; ++p) {
    double* at = sum.data() + static_cast<std::size_t>(node[p]) * count;
    for (std::size_t m = 0; m < count; ++m)
      at[m] += values[m][p];
  }
  for (std::size_t m = 0; m < count; ++m)
    for (int a = 0; a < level.size(); ++a)
      t[m][a] = static_cast<float>(sum[static_cast<std::size_t>(a) * count + m] / level.mass[a]);
  return t;
}

Table computeRelHaar(detail::BmaFrameData& d, int h, int l)
{
  requireIntegral(d, h);
  const Boxes& box = requireBoxes(d, h, l);
  const int count = d.hierarchies[h].levels[l].size();
  const int shapes[3] = {kEdgeH, kEdgeV, kCentre};
  Table t(3, std::vector<float>(count));
  for (int a = 0; a < count; ++a)
    for (int s = 0; s < 3; ++s)
      t[s][a] =
          static_cast<float>(haarValue(d.integral[h], shapes[s], box.x0[a], box.y0[a], box.x1[a] + 1, box.y1[a] + 1));
  return t;
}

Table computeGabor(detail::BmaFrameData& d, int h, int l)
{
  const AggregateLevel& level = d.hierarchies[h].levels[l];
  requireGabor(d);
  const int n = d.options.gabor_orientations;
  std::vector<const cv::Mat*> maps;
  for (const cv::Mat& m : d.gabor)
    maps.push_back(&m);
  Table t = meanTable(d, level, maps);
  const std::uint8_t* strongest = d.gabor_strongest.ptr<std::uint8_t>();
  Table hist = histogramTable(d, h, l, kGabor, n, [&](int p) { return strongest[p]; });
  for (auto& column : hist)
    t.push_back(std::move(column));
  return t;
}

/// Every level's texture table of the intensity hierarchy at once: per scale one pass over the pixels sums the five
/// per-pixel quantities into the level-1 aggregates, and each coarser level sums its children's sums (the levels
/// nest), so no per-pixel map of them is kept and each level costs its aggregates, not the frame's pixels.
void computeTextureTables(detail::BmaFrameData& d)
{
  const AggregateHierarchy& hierarchy = d.hierarchies[kIntensity];
  const int levels = hierarchy.levelCount();
  const int scales = static_cast<int>(d.options.texture_scales_px.size());
  constexpr int kSums = 5;  // sqrt(E), coherence, J_xx, E, the axis term
  std::vector<Table> tables(levels);
  for (int l = 0; l < levels; ++l)
    tables[l].assign(static_cast<std::size_t>(scales) * kTextureCount, std::vector<float>(hierarchy.levels[l].size()));
  const std::array<cv::Mat, 4> products = textureProducts(d);
  std::array<cv::Mat, 4> j;
  const float eps = static_cast<float>(kTextureEpsilon);
  for (int k = 0; k < scales; ++k) {
    smoothTexture(products, d.options.texture_scales_px[k], j);
    // sums[l][q * count + a]: quantity q summed over aggregate a of level l.
    std::vector<std::vector<double>> sums(levels);
    for (int l = 0; l < levels; ++l)
      sums[l].assign(static_cast<std::size_t>(kSums) * hierarchy.levels[l].size(), 0.0);
    const int* node = hierarchy.levels[0].node_of_pixel.ptr<int>();
    const std::size_t count0 = hierarchy.levels[0].size();
    double* s0 = sums[0].data();
    for (int v = 0, p = 0; v < d.height; ++v) {
      const float *xx = j[0].ptr<float>(v), *yy = j[1].ptr<float>(v), *xy = j[2].ptr<float>(v);
      const float* ax = j[3].ptr<float>(v);
      for (int u = 0; u < d.width; ++u, ++p) {
        const float energy = std::max(xx[u] + yy[u], 0.0f);  // rounding of the blur can leave -0
        const float coherence = std::sqrt((xx[u] - yy[u]) * (xx[u] - yy[u]) + 4.0f * xy[u] * xy[u]) / (energy + eps);
        const std::size_t a = static_cast<std::size_t>(node[p]);
        s0[a] += std::sqrt(energy);
        s0[count0 + a] += coherence;
        s0[2 * count0 + a] += xx[u];
        s0[3 * count0 + a] += energy;
        s0[4 * count0 + a] += ax[u];
      }
    }
    for (int l = 1; l < levels; ++l) {
      const AggregateLevel& level = hierarchy.levels[l];
      const std::size_t count = level.size(), finer = hierarchy.levels[l - 1].size();
      for (std::size_t a = 0; a < count; ++a)
        for (int c = level.children_offsets[a]; c < level.children_offsets[a + 1]; ++c)
          for (int q = 0; q < kSums; ++q)
            sums[l][q * count + a] += sums[l - 1][q * finer + static_cast<std::size_t>(level.children[c])];
    }
    for (int l = 0; l < levels; ++l) {
      const AggregateLevel& level = hierarchy.levels[l];
      const std::size_t count = level.size();
      const double* s = sums[l].data();
      std::vector<float>* out = &tables[l][static_cast<std::size_t>(k) * kTextureCount];
      for (std::size_t a = 0; a < count; ++a) {
        const double m = level.mass[a];
        // Σ J_xx / (Σ E + ε n) = mean J_xx / (mean E + ε).
        const double energy = s[3 * count + a] / m + kTextureEpsilon;
        out[kTextureEnergy][a] = static_cast<float>(s[a] / m);
        out[kTextureCoherence][a] = static_cast<float>(s[count + a] / m);
        out[kTextureVertical][a] = static_cast<float>(s[2 * count + a] / m / energy);
        out[kTextureAxis][a] = static_cast<float>(s[4 * count + a] / m / energy);
      }
    }
  }
  for (int l = 0; l < levels; ++l)
    d.tables.emplace(std::make_tuple(static_cast<int>(kIntensity), l, static_cast<int>(kTexture)),
                     std::move(tables[l]));
}

Table computeColor(detail::BmaFrameData& d, int h, int l)
{
  const AggregateLevel& level = d.hierarchies[h].levels[l];
  std::vector<cv::Mat> channels;
  cv::split(d.lab, channels);
  cv::Mat a, b;
  channels[1].convertTo(a, CV_32F);
  channels[2].convertTo(b, CV_32F);
  Table t = meanTable(d, level, {&a, &b});
  const int bins = d.options.color_bins;
  for (int c = 1; c <= 2; ++c) {
    const std::uint8_t* values = channels[c].ptr<std::uint8_t>();
    Table hist = histogramTable(d, h, l, kColor * 4 + c, bins, [&](int p) { return values[p] * bins / 256; });
    for (auto& column : hist)
      t.push_back(std::move(column));
  }
  return t;
}

Table computeGradient(detail::BmaFrameData& d, const AggregateLevel& level)
{
  requirePixelMaps(d);
  const cv::Mat& gx = d.pixel_maps[kPixelGradX];
  const cv::Mat& gy = d.pixel_maps[kPixelGradY];
  const cv::Mat& lap = d.pixel_maps[kPixelLaplacian];
  cv::Mat abs_lap = cv::abs(lap);
  Table means = meanTable(d, level, {&gx, &gy, &lap, &abs_lap});
  const int count = level.size();
  std::vector<float> lo_x(count, std::numeric_limits<float>::infinity()), hi_x(count, -lo_x[0]), lo_y = lo_x,
                                                                                                 hi_y = hi_x;
  const int* node = level.node_of_pixel.ptr<int>();
  const float* px = gx.ptr<float>();
  const float* py = gy.ptr<float>();
  for (int p = 0; p < d.width * d.height; ++p) {
    const int a = node[p];
    lo_x[a] = std::min(lo_x[a], px[p]);
    hi_x[a] = std::max(hi_x[a], px[p]);
    lo_y[a] = std::min(lo_y[a], py[p]);
    hi_y[a] = std::max(hi_y[a], py[p]);
  }
  Table t(kGradientCount, std::vector<float>(count));
  for (int a = 0; a < count; ++a) {
    t[kGradXMean][a] = means[0][a];
    t[kGradYMean][a] = means[1][a];
    t[kGradXRange][a] = hi_x[a] - lo_x[a];
    t[kGradYRange][a] = hi_y[a] - lo_y[a];
    t[kGradMagnitude][a] = std::hypot(means[0][a], means[1][a]);
    t[kGradAngle][a] = std::atan2(means[1][a], means[0][a]);
    t[kLaplacianMean][a] = means[2][a];
    t[kLaplacianAbsMean][a] = means[3][a];
  }
  return t;
}

}  // namespace

const Table& requireTable(detail::BmaFrameData& d, int h, int level, int group)
{
  const auto key = std::make_tuple(h, level, group);
  auto found = d.tables.find(key);
  if (found != d.tables.end())
    return found->second;
  const AggregateLevel& agg = d.hierarchies[h].levels[level];
  Table t;
  switch (group) {
    case kBase:
      t = computeBase(d, h, level);
      break;
    case kContext:
      t = computeContext(agg);
      break;
    case kHistogram: {
      const int bins = h == kIntensity ? d.options.intensity_bins : d.options.disparity_bins;
      t = histogramTable(d, h, level, kHistogram, bins,
                         [&](int p) { return histogramBin(d.options, h, statisticAt(d, h, p)); });
      break;
    }
    case kRelHaar:
      t = computeRelHaar(d, h, level);
      break;
    case kGabor:
      t = computeGabor(d, h, level);
      break;
    case kColor:
      t = computeColor(d, h, level);
      break;
    case kGradient:
      t = computeGradient(d, agg);
      break;
    case kGeometry:
      t = computeGeometry(d, agg);
      break;
    case kTexture:  // every level at once
      computeTextureTables(d);
      return d.tables.find(key)->second;
    default:
      break;
  }
  return d.tables.emplace(key, std::move(t)).first->second;
}

}  // namespace facade::detail
