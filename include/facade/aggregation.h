#pragma once
/// \file aggregation.h
/// \brief Adaptive multilevel coarsening (§2.1, §3.2): a hierarchy of aggregate regions grown from the pixel graph by
/// the affinity of their statistics (intensity, or disparity with invalid pixels at 0), the regions BMA's features
/// are computed on.

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace facade {

/// \brief One layer of aggregates. Nodes are numbered 0..size()-1 in the order their seeds were visited.
struct AggregateLevel
{
  cv::Mat node_of_pixel;               ///< CV_32SC1, the frame's size: the aggregate each pixel belongs to
  std::vector<double> mass;            ///< m(u): pixels in the aggregate (Eq. 1)
  std::vector<double> statistic;       ///< mass-weighted mean statistic of the children (Eq. 2)
  std::vector<double> x, y;            ///< centroid: mass-weighted mean pixel position (Eq. 2 for x and y)
  std::vector<int> children_offsets;   ///< C(u) = children[children_offsets[u] .. children_offsets[u + 1])
  std::vector<int> children;           ///< node indices in the finer level (pixels, row-major, for level 1)
  std::vector<int> neighbour_offsets;  ///< N(u) = neighbours[neighbour_offsets[u] .. neighbour_offsets[u + 1])
  std::vector<int> neighbours;         ///< aggregates of this level sharing a 4-connected pixel edge, ascending

  int size() const { return static_cast<int>(mass.size()); }
  int neighbourCount(int node) const { return neighbour_offsets[node + 1] - neighbour_offsets[node]; }
  int childCount(int node) const { return children_offsets[node + 1] - children_offsets[node]; }
};

/// \brief The hierarchy over one frame: levels[0] is coarsened directly from the pixels, levels.back() the top.
struct AggregateHierarchy
{
  int width = 0;
  int height = 0;
  std::vector<AggregateLevel> levels;

  int levelCount() const { return static_cast<int>(levels.size()); }

  /// \brief Level \p level (1-based) or, when the coarsening stopped below it (a small or flat image), the top
  /// level. Throws facade::InputError for a hierarchy without levels or \p level < 1.
  const AggregateLevel& levelOrTop(int level) const;

  /// \brief The mean of \p values (CV_32FC1, the hierarchy's size) over each pixel's aggregate of \p level (as
  /// levelOrTop), per pixel: CV_32FC1, summed in double. Throws facade::InputError for another type or size.
  cv::Mat meanOverAggregates(const cv::Mat& values, int level) const;

  /// \brief The aggregates of \p level (0-based) as random gray values, like the paper's Fig. 3 (CV_8UC1; the gray
  /// of an aggregate depends only on its index, so the same hierarchy gives the same image).
  cv::Mat levelImage(int level) const;
};

/// \brief Builds AggregateHierarchy from a statistic image.
///
/// Coarsening one level visits the finer nodes in index order. An unassigned node seeds a new aggregate, which then
/// grows by its strongest unassigned neighbour, one at a time, until it holds 1/τ children or no neighbour qualifies
/// (equal affinities, as in flat regions, go to the neighbour nearest the seed). A node left alone then joins the
/// aggregate beside it with the strongest qualifying affinity that still has room (if it holds fewer than
/// min_region_px pixels, only the relative condition applies: a noisy pixel is not a boundary to keep).
/// A neighbour v of a member u qualifies when the affinity w(u, v) = exp(-|s_u - s_v| / statistic_scale) is at
/// least min_affinity and at least relative_affinity times v's strongest affinity to any of its neighbours: v joins
/// the side it resembles, and strong boundaries (sky against a wall, a valid disparity against an invalid one) are
/// never crossed. Aggregates inherit the connectivity of their children and their mass-weighted mean statistic. The
/// rule has no randomness: the same image gives the same hierarchy. Each node is visited once and inspects at most
/// 1/τ members' neighbourhoods, so a level costs time linear in the size of the finer graph.
///
/// The height is Options::levels exactly: a level where nothing can merge any more (a single aggregate, or only
/// strong boundaries left) repeats the one below it, so the intensity and disparity hierarchies of a frame always
/// have the same height, as §3.2 asks.
///
/// \code
/// facade::MultilevelAggregation coarsen(facade::MultilevelAggregation::Options::intensity());
/// const facade::AggregateHierarchy h = coarsen.compute(gray);  // CV_8UC1 or CV_32FC1
/// const int top_of_pixel = h.levels.back().node_of_pixel.at<int>(v, u);
/// \endcode
class MultilevelAggregation
{
public:
  struct Options
  {
    int levels = 6;                  ///< height of the hierarchy, above the pixels
    double reduction_factor = 0.25;  ///< τ: an aggregate holds at most round(1/τ) children
    double statistic_scale = 8.0;    ///< units of the statistic that make the affinity fall by e, on level 1
    /// The scale grows by this factor per level: aggregates' means differ less than pixels do, textures more.
    double scale_growth = 1.0;
    double relative_affinity = 0.5;  ///< β: v joins u only when w(u, v) >= β · max_t w(v, t)
    double min_affinity = 0.1;       ///< no aggregate grows across a weaker affinity (|Δs| > 2.3 · scale)...
    double min_region_px = 8.0;      ///< ...except a node left alone of fewer pixels: noise, not a region

    /// \brief Throws facade::InputError naming the first bad field.
    void validate() const;
    int maxChildren() const;

    /// \brief For gray levels 0-255: |Δg| = 8 falls by e.
    static Options intensity();
    /// \brief For disparity in pixels with invalid pixels at 0: |ΔD| = 0.5 px falls by e.
    static Options disparity();
  };

  MultilevelAggregation();
  explicit MultilevelAggregation(const Options& options);

  const Options& options() const { return options_; }
  void setOptions(const Options& options);

  /// \brief The hierarchy of a one-channel statistic image (CV_8U, CV_16U or CV_32F; finite values). Throws
  /// facade::InputError for an empty image, several channels or a non-finite value.
  AggregateHierarchy compute(const cv::Mat& statistic) const;

  /// \brief The statistic §3.2 coarsens for a disparity map: CV_32F pixels with invalid (NaN, inf, <= 0) mapped to 0.
  static cv::Mat disparityStatistic(const cv::Mat& disparity_px);

private:
  Options options_;
};

/// \brief Writes levelImage(l) of every level as PREFIX_level{l+1}.png (temporary name, then renamed). Throws
/// facade::IoError naming the file that cannot be written.
void writeLevelImages(const AggregateHierarchy& hierarchy, const std::string& path_prefix);

}  // namespace facade
