#pragma once
/// \file window_normal_estimation.h
/// \brief Local PCA normals on an organised cloud over a square image window (§4.2.1, Eq. 15), no search tree.

#include <pcl/features/feature.h>

namespace facade {

/// \brief For each requested index of an organised cloud, the PCA normal of the finite points in the
/// `window_px`×`window_px` image window centred on it (Eq. 15: covariance about the centroid, normal = eigenvector of
/// the smallest eigenvalue).
///
/// - The normal is oriented so that normal_z >= 0, the side of the (u, v, -depth_scale·D) frame that
///   facade::Plane::uvdCoefficients() uses; curvature = λ0 / (λ0 + λ1 + λ2).
/// - Fewer than `min_neighbours` finite points in the window, or points that do not span a plane (collinear),
///   give a NaN normal and NaN curvature for that index; the output is then not dense.
/// - The cloud must be organised (height > 1); otherwise compute() logs a PCL_ERROR and returns an empty cloud.
/// - As with every pcl::Feature, compute() with setIndices() writes a compact cloud: output point i belongs to
///   input index (*getIndices())[i].
///
/// \code
/// facade::WindowNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
/// ne.setInputCloud(uvd_cloud);                  // organised (u, v, -D)
/// ne.setIndices(std::make_shared<pcl::Indices>(samples));
/// ne.setWindowSize(5);
/// pcl::PointCloud<pcl::Normal> normals;         // normals[i] is the normal at samples[i]
/// ne.compute(normals);
/// \endcode
template <typename PointInT, typename PointOutT>
class WindowNormalEstimation : public pcl::Feature<PointInT, PointOutT>
{
public:
  using Ptr = std::shared_ptr<WindowNormalEstimation<PointInT, PointOutT>>;
  using ConstPtr = std::shared_ptr<const WindowNormalEstimation<PointInT, PointOutT>>;
  using PointCloudOut = typename pcl::Feature<PointInT, PointOutT>::PointCloudOut;

  static constexpr int kDefaultWindowPx = 5;       ///< the paper's 5×5 window
  static constexpr int kDefaultMinNeighbours = 5;  ///< finite points needed for a normal (centre included)

  WindowNormalEstimation() { this->feature_name_ = "WindowNormalEstimation"; }

  /// \brief Side of the square window in pixels, odd and >= 3 (default 5).
  void setWindowSize(int window_px) { window_px_ = window_px; }
  int getWindowSize() const { return window_px_; }

  /// \brief Minimum number of finite points in the window for a normal, >= 3 (default 5).
  void setMinNeighbours(int min_neighbours) { min_neighbours_ = min_neighbours; }
  int getMinNeighbours() const { return min_neighbours_; }

protected:
  /// \brief Checks input, indices, organisation and the window; sets up no search method (none is needed).
  bool initCompute() override;
  void computeFeature(PointCloudOut& output) override;

private:
  int window_px_ = kDefaultWindowPx;
  int min_neighbours_ = kDefaultMinNeighbours;
};

}  // namespace facade
