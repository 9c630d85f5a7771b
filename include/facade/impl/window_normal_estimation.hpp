#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include <pcl/common/point_tests.h>
#include <Eigen/Eigenvalues>

#include "facade/window_normal_estimation.h"

namespace facade {

template <typename PointInT, typename PointOutT>
bool WindowNormalEstimation<PointInT, PointOutT>::initCompute()
{
  // Feature::initCompute() would demand a search tree and radius / k: the lattice is the neighbourhood here.
  if (!pcl::PCLBase<PointInT>::initCompute()) {
    PCL_ERROR("[facade::%s::compute] Init failed (no input cloud or invalid indices).\n", this->getClassName().c_str());
    return false;
  }
  if (!this->input_->isOrganized()) {
    PCL_ERROR(
        "[facade::%s::compute] The input cloud is not organised (height %u): an image-lattice cloud is "
        "required.\n",
        this->getClassName().c_str(), this->input_->height);
    pcl::PCLBase<PointInT>::deinitCompute();
    return false;
  }
  if (window_px_ < 3 || window_px_ % 2 == 0 || min_neighbours_ < 3) {
    PCL_ERROR("[facade::%s::compute] window_px must be odd and >= 3 (is %d); min_neighbours >= 3 (is %d).\n",
              this->getClassName().c_str(), window_px_, min_neighbours_);
    pcl::PCLBase<PointInT>::deinitCompute();
    return false;
  }
  return true;
}

template <typename PointInT, typename PointOutT>
void WindowNormalEstimation<PointInT, PointOutT>::computeFeature(PointCloudOut& output)
{
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  // A window whose second eigenvalue is this small relative to the largest is a line, not a plane.
  constexpr double kMinPlanarity = 1e-9;

  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width);
  const int height = static_cast<int>(cloud.height);
  const int half = window_px_ / 2;
  output.is_dense = true;

  // The window's finite points, gathered once for both passes.
  std::vector<Eigen::Vector3d> window(static_cast<std::size_t>(window_px_) * static_cast<std::size_t>(window_px_));
  for (std::size_t i = 0; i < this->indices_->size(); ++i) {
    const int index = (*this->indices_)[i];
    const int u0 = index % width;
    const int v0 = index / width;
    PointOutT& out = output[i];

    // Two passes in double: centroid first, then the scatter about it (Eq. 15), which keeps small disparity
    // slopes accurate next to pixel coordinates in the hundreds.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    const int u_begin = std::max(0, u0 - half), u_end = std::min(width - 1, u0 + half);
    for (int v = std::max(0, v0 - half); v <= std::min(height - 1, v0 + half); ++v) {
      const PointInT* row = &cloud(0, v);
      for (int u = u_begin; u <= u_end; ++u) {
        const PointInT& p = row[u];
        if (!pcl::isFinite(p))
          continue;
        const Eigen::Vector3d point = p.getVector3fMap().template cast<double>();
        sum += point;
        window[static_cast<std::size_t>(count++)] = point;
      }
    }

    bool valid = count >= min_neighbours_;
    if (valid) {
      const Eigen::Vector3d centroid = sum / count;
      // The upper triangle, then mirrored: the scatter is symmetric.
      double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0;
      for (int k = 0; k < count; ++k) {
        const Eigen::Vector3d d = window[static_cast<std::size_t>(k)] - centroid;
        xx += d.x() * d.x(), xy += d.x() * d.y(), xz += d.x() * d.z();
        yy += d.y() * d.y(), yz += d.y() * d.z(), zz += d.z() * d.z();
      }
      Eigen::Matrix3d scatter;
      scatter << xx, xy, xz, xy, yy, yz, xz, yz, zz;
      scatter /= count;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
      solver.computeDirect(scatter);  // closed form for 3×3: several times faster than the iterative solver
      const Eigen::Vector3d& lambda = solver.eigenvalues();  // ascending
      valid = solver.info() == Eigen::Success && lambda[1] > kMinPlanarity * std::max(lambda[2], 1.0);
      if (valid) {
        Eigen::Vector3d normal = solver.eigenvectors().col(0);
        if (normal.z() < 0.0)
          normal = -normal;
        const double total = lambda.sum();
        out.normal_x = static_cast<float>(normal.x());
        out.normal_y = static_cast<float>(normal.y());
        out.normal_z = static_cast<float>(normal.z());
        out.curvature = static_cast<float>(total > 0.0 ? std::max(lambda[0], 0.0) / total : 0.0);
      }
    }
    if (!valid) {
      out.normal_x = out.normal_y = out.normal_z = out.curvature = kNaN;
      output.is_dense = false;
    }
  }
}

}  // namespace facade
