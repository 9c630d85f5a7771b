#pragma once
/// \file bma_features.h
/// \brief The features of BMA+D (§2.2, §3.3), each with a name: point and patch (Haar) features, and per aggregate
/// and level of the intensity and disparity hierarchies the photometric, shape, adaptive-region, contextual and
/// hierarchical features, plus the disparity-specific gradient (Eq. 8) and Laplacian features.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/aggregation.h"
#include "facade/ground_plane.h"

namespace facade {

namespace detail {
struct BmaFrameData;  // private to libfacade
struct BmaRecipes;
}  // namespace detail

/// \brief What a feature is computed on.
enum class FeatureSource
{
  Pixel,      ///< position or a patch of the image or disparity around the pixel
  Intensity,  ///< an aggregate of the intensity hierarchy containing the pixel
  Disparity   ///< an aggregate of the disparity hierarchy containing the pixel
};

/// \brief One feature of the catalogue.
struct FeatureSpec
{
  std::string name;  ///< e.g. "int.L3.hist_g.5", "disp.L2.grad_x.range", "patch.disp.s16.edge_v"
  FeatureSource source = FeatureSource::Pixel;
  bool uses_disparity = false;  ///< false: part of the image-only model's features
  int level = -1;               ///< 0-based hierarchy level for aggregate features, -1 otherwise
};

/// \brief One frame made ready for feature evaluation: the gray (and colour) image, the disparity statistic and
/// both hierarchies, with the filtered images and per-aggregate tables computed the first time a feature needs
/// them. Not safe to share between threads while features are being computed.
class BmaFrame
{
public:
  ~BmaFrame();
  BmaFrame(BmaFrame&&) noexcept;
  BmaFrame& operator=(BmaFrame&&) noexcept;

  int width() const;
  int height() const;
  const AggregateHierarchy& intensityHierarchy() const;
  const AggregateHierarchy& disparityHierarchy() const;
  /// \brief CV_8UC1, 255 where the disparity is valid.
  const cv::Mat& validDisparity() const;

private:
  friend class BmaFeatures;
  explicit BmaFrame(std::unique_ptr<detail::BmaFrameData> data);
  std::unique_ptr<detail::BmaFrameData> data_;
};

/// \brief The feature catalogue and its evaluation.
///
/// Pixel-unit parameters (patch sides, Gabor wavelength, σ of Eq. 8) are in pixels of the frame the features are
/// computed on. BmaClassifier computes them at a fixed working width (the paper's 500 px), so one setting serves
/// frames of any width; see docs/bma.md.
///
/// \code
/// facade::BmaFeatures features(facade::BmaFeatures::Options::defaults());
/// facade::BmaFrame frame = features.prepare(gray, disparity_px);  // CV_8UC1 or CV_8UC3, CV_32F (NaN invalid)
/// cv::Mat values;                                                  // pixels × features, CV_32F
/// features.compute(frame, {0, 17, 42}, pixel_indices, values);
/// std::cout << features.specs()[17].name << '\n';
/// \endcode
class BmaFeatures
{
public:
  struct Options
  {
    MultilevelAggregation::Options intensity_aggregation = MultilevelAggregation::Options::intensity();
    MultilevelAggregation::Options disparity_aggregation = MultilevelAggregation::Options::disparity();
    std::vector<int> patch_sides_px{8, 16, 32};  ///< Haar patch sides
    int intensity_bins = 8;                      ///< histogram bins over gray 0-255
    int disparity_bins = 8;                      ///< histogram bins over [0, max_histogram_disparity_px)
    double max_histogram_disparity_px = 64.0;    ///< larger disparities fall in the last bin
    int gabor_orientations = 4;                  ///< evenly spaced over 180°
    double gabor_wavelength_px = 8.0;
    double gradient_sigma_px = 1.5;  ///< σ of Eq. 8; the kernel spans ±3σ
    bool color = false;              ///< Lab a, b means and histograms (needs a colour image)
    int color_bins = 4;              ///< per channel, over 0-255 of OpenCV's 8-bit Lab
    /// The disparity's quality and geometry: per intensity aggregate the share of pixels with a valid disparity,
    /// the RMS residual of a disparity plane fitted to them (planarity), that plane's tilt from vertical and the
    /// mean / min / max height above the ground of its pixels; per pixel its height and the planarity and tilt of
    /// the plane fitted in each geometry window. Needs a SceneGeometry (a calibration) in prepare().
    bool geometry = false;
    std::vector<int> geometry_windows_px{9, 17};  ///< sides of the per-pixel plane-fit windows
    /// Texture structure: per intensity aggregate and structure-tensor scale σ the mean local gradient RMS, the
    /// mean orientation coherence, the share of gradient energy across vertical edges and how far the gradients
    /// keep to the image axes (walls: straight, axis-aligned edges; trees: strong texture in every orientation).
    bool texture = false;
    std::vector<double> texture_scales_px{2.0, 6.0, 12.0};  ///< σ of the Gaussian smoothing the structure tensor

    /// \brief Throws facade::InputError naming the first bad field.
    void validate() const;
    static Options defaults();
  };

  BmaFeatures();
  explicit BmaFeatures(const Options& options);

  const Options& options() const { return options_; }
  /// \brief Every feature; a feature's index in this vector is its id.
  const std::vector<FeatureSpec>& specs() const { return specs_; }
  /// \brief Ids of the features that need no disparity (the image-only model's), ascending.
  const std::vector<int>& imageFeatureIds() const { return image_ids_; }
  /// \brief The id of a feature by name, or -1.
  int idOf(const std::string& name) const;

  /// \brief Builds both hierarchies. \p image: CV_8UC1 gray or CV_8UC3 BGR (colour features need BGR);
  /// \p disparity_px: CV_32FC1 of the same size, NaN or <= 0 where invalid; \p geometry: the frame's camera and
  /// ground (geometric features need it, unless no pixel has a valid disparity). Throws facade::InputError on a
  /// wrong type or size, a colour feature set without a colour image, or geometric features without a geometry.
  BmaFrame prepare(const cv::Mat& image, const cv::Mat& disparity_px,
                   const std::optional<SceneGeometry>& geometry = std::nullopt) const;

  /// \brief Values of \p feature_ids at \p pixels (row-major indices v·width + u) into \p out, CV_32FC1 of
  /// pixels.size() rows and feature_ids.size() columns. Only what these features need is computed.
  void compute(BmaFrame& frame, const std::vector<int>& feature_ids, const std::vector<int>& pixels,
               cv::Mat& out) const;

  /// \brief The same for the pixels of rows [row_begin, row_end), all columns, in row-major order.
  void computeRows(BmaFrame& frame, const std::vector<int>& feature_ids, int row_begin, int row_end,
                   cv::Mat& out) const;

  /// \brief An aggregate feature's values once per aggregate: `values[node_of_pixel[p]]` is its value at pixel p.
  /// The pointers stay valid while \p frame lives. \p hierarchy (0 intensity, 1 disparity) and \p level name the
  /// aggregates: features of the same hierarchy and level share node_of_pixel.
  struct AggregateColumn
  {
    const float* values = nullptr;
    const int* node_of_pixel = nullptr;
    int aggregates = 0;
    int hierarchy = 0;
    int level = -1;
  };
  /// \brief Feature \p id's AggregateColumn, computing its table if needed; empty (values null) for a feature
  /// that is not a per-aggregate value (position, patches, per-pixel maps).
  AggregateColumn aggregateColumn(BmaFrame& frame, int id) const;

private:
  Options options_;
  std::vector<FeatureSpec> specs_;
  std::vector<int> image_ids_;
  std::shared_ptr<const detail::BmaRecipes> recipes_;  // how each feature is computed, in the order of specs_
};

}  // namespace facade
