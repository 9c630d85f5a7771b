#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <pcl/common/point_tests.h>
#include <Eigen/Dense>

#include "facade/sac_model_normal_weighted_plane.h"

namespace facade {

namespace detail {
constexpr float kMinDisparityNormal = 1e-6f;  // |n_d| below this: plane through the optical centre

/// RANSAC's inner loop on prepared arrays of \p n points: how many have
/// E = (1 + weight·(1 - min(|plane normal · n_local|, 1))) · |a·x + b·y + c·z + offset| · px_per_unit below
/// \p cutoff. Compiled in libfacade (for SSE2, and for AVX2 where the CPU has it: the same count).
std::size_t countWeightedWithin(const float* x, const float* y, const float* z, const float* nx, const float* ny,
                                const float* nz, std::size_t n, float a, float b, float c, float offset,
                                float px_per_unit, float weight, float cutoff);
}  // namespace detail

template <typename PointT, typename PointNT>
SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::SampleConsensusModelNormalWeightedPlane(
    const PointCloudConstPtr& cloud, bool random)
    : Base(cloud, random)
{
  this->model_name_ = "SampleConsensusModelNormalWeightedPlane";
  this->normal_distance_weight_ = 1.0;  // Eq. 17
}

template <typename PointT, typename PointNT>
SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::SampleConsensusModelNormalWeightedPlane(
    const PointCloudConstPtr& cloud, const pcl::Indices& indices, bool random)
    : Base(cloud, indices, random)
{
  this->model_name_ = "SampleConsensusModelNormalWeightedPlane";
  this->normal_distance_weight_ = 1.0;
}

template <typename PointT, typename PointNT>
bool SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::checkInputs(const char* caller) const
{
  if (!this->normals_) {
    PCL_ERROR("[facade::%s::%s] No input normals given (setInputNormals).\n", this->model_name_.c_str(), caller);
    return false;
  }
  if (this->normals_->size() != this->input_->size()) {
    PCL_ERROR("[facade::%s::%s] %zu normals for %zu points: the normals must be indexed like the input cloud.\n",
              this->model_name_.c_str(), caller, static_cast<std::size_t>(this->normals_->size()),
              static_cast<std::size_t>(this->input_->size()));
    return false;
  }
  return true;
}

template <typename PointT, typename PointNT>
bool SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::isModelValid(
    const Eigen::VectorXf& model_coefficients) const
{
  if (!Base::isModelValid(model_coefficients))
    return false;
  return model_coefficients.allFinite() && std::abs(model_coefficients[2]) >= detail::kMinDisparityNormal &&
         depth_scale_ > 0.0;
}

template <typename PointT, typename PointNT>
typename SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::Scoring
SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::scoring(const Eigen::VectorXf& model_coefficients) const
{
  // n·p + θ = k·n_d·(a'u + b'v + c' - D): the orthogonal distance to the unit-normal plane, divided by k·|n_d|/|n|,
  // is the disparity residual in pixels whatever the scale of the coefficients; the cosine needs the unit normal.
  const float norm = model_coefficients.head<3>().norm();
  Scoring s;
  s.normal = model_coefficients.head<3>() / norm;
  s.offset = model_coefficients[3] / norm;
  s.px_per_unit = static_cast<float>(1.0 / (depth_scale_ * std::abs(s.normal.z())));
  s.weight = static_cast<float>(this->normal_distance_weight_);
  return s;
}

template <typename PointT, typename PointNT>
float SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::error(const Scoring& scoring, pcl::index_t index,
                                                                      float cutoff) const
{
  const PointT& p = (*this->input_)[index];
  const float residual_px = std::abs(scoring.normal.dot(p.getVector3fMap()) + scoring.offset) * scoring.px_per_unit;
  if (!(residual_px < cutoff))
    return residual_px;
  const float cosine = std::abs(scoring.normal.dot((*this->normals_)[index].getNormalVector3fMap()));
  const float agreement = std::isfinite(cosine) ? std::min(cosine, 1.0f) : 0.0f;
  return (1.0f + scoring.weight * (1.0f - agreement)) * residual_px;
}

template <typename PointT, typename PointNT>
double SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::pointError(const Eigen::VectorXf& model_coefficients,
                                                                            pcl::index_t index) const
{
  return error(scoring(model_coefficients), index, std::numeric_limits<float>::infinity());
}

template <typename PointT, typename PointNT>
void SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::getDistancesToModel(
    const Eigen::VectorXf& model_coefficients, std::vector<double>& distances) const
{
  distances.clear();
  if (!checkInputs("getDistancesToModel") || !isModelValid(model_coefficients))
    return;
  const Scoring prepared = scoring(model_coefficients);
  distances.resize(this->indices_->size());
  for (std::size_t i = 0; i < this->indices_->size(); ++i)
    distances[i] = error(prepared, (*this->indices_)[i], std::numeric_limits<float>::infinity());
}

template <typename PointT, typename PointNT>
void SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::selectWithinDistance(
    const Eigen::VectorXf& model_coefficients, const double threshold, pcl::Indices& inliers)
{
  inliers.clear();
  this->error_sqr_dists_.clear();
  if (!checkInputs("selectWithinDistance") || !isModelValid(model_coefficients))
    return;
  inliers.reserve(this->indices_->size());
  this->error_sqr_dists_.reserve(this->indices_->size());
  const Scoring prepared = scoring(model_coefficients);
  const auto cutoff = static_cast<float>(threshold);
  for (const auto index : *this->indices_) {
    const double e = error(prepared, index, cutoff);
    if (e < threshold) {
      inliers.push_back(index);
      this->error_sqr_dists_.push_back(e * e);
    }
  }
}

template <typename PointT, typename PointNT>
void SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::prepareScoring()
{
  flat_ = FlatSamples();
  if (!this->input_ || !this->indices_ || !checkInputs("prepareScoring"))
    return;
  flat_.indices = this->indices_;
  flat_.cloud = this->input_;
  flat_.normals = this->normals_;
  const std::size_t n = this->indices_->size();
  for (auto* v : {&flat_.x, &flat_.y, &flat_.z, &flat_.nx, &flat_.ny, &flat_.nz})
    v->resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto index = (*this->indices_)[k];
    const PointT& p = (*this->input_)[index];
    const PointNT& q = (*this->normals_)[index];
    flat_.x[k] = p.x, flat_.y[k] = p.y, flat_.z[k] = p.z;
    const bool finite = std::isfinite(q.normal_x) && std::isfinite(q.normal_y) && std::isfinite(q.normal_z);
    flat_.nx[k] = finite ? q.normal_x : 0.0f;
    flat_.ny[k] = finite ? q.normal_y : 0.0f;
    flat_.nz[k] = finite ? q.normal_z : 0.0f;
  }
}

template <typename PointT, typename PointNT>
std::size_t SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::countWithinDistance(
    const Eigen::VectorXf& model_coefficients, const double threshold) const
{
  if (!checkInputs("countWithinDistance") || !isModelValid(model_coefficients))
    return 0;
  // RANSAC's inner loop. Unlike error(), every point pays for the normal term: the early exit for clear outliers
  // is a branch the CPU cannot predict when a third of the points are inliers, and it costs more than it spares.
  // The count is the same, as E >= the disparity residual.
  const Scoring s = scoring(model_coefficients);
  const auto cutoff = static_cast<float>(threshold);
  if (flat_.indices == this->indices_ && flat_.cloud == this->input_ && flat_.normals == this->normals_) {
    // The prepared arrays: no gathers and no branches, so the compiler scores four (SSE2) or eight (AVX2) points
    // per instruction.
    return detail::countWeightedWithin(flat_.x.data(), flat_.y.data(), flat_.z.data(), flat_.nx.data(), flat_.ny.data(),
                                       flat_.nz.data(), flat_.x.size(), s.normal.x(), s.normal.y(), s.normal.z(),
                                       s.offset, s.px_per_unit, s.weight, cutoff);
  }
  const auto& points = *this->input_;
  const auto& normals = *this->normals_;
  std::size_t count = 0;
  for (const auto index : *this->indices_) {
    const auto p = points[index].getVector3fMap();
    const auto n = normals[index].getNormalVector3fMap();
    const float residual_px = std::abs(s.normal.dot(p) + s.offset) * s.px_per_unit;
    const float cosine = std::abs(s.normal.dot(n));
    const float agreement = std::isfinite(cosine) ? std::min(cosine, 1.0f) : 0.0f;
    count += static_cast<std::size_t>((1.0f + s.weight * (1.0f - agreement)) * residual_px < cutoff);
  }
  return count;
}

template <typename PointT, typename PointNT>
void SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::optimizeModelCoefficients(
    const pcl::Indices& inliers, const Eigen::VectorXf& model_coefficients,
    Eigen::VectorXf& optimized_coefficients) const
{
  optimized_coefficients = model_coefficients;
  if (!isModelValid(model_coefficients)) {
    PCL_ERROR("[facade::%s::optimizeModelCoefficients] Given model is invalid.\n", this->model_name_.c_str());
    return;
  }
  if (inliers.size() <= 3) {
    PCL_ERROR("[facade::%s::optimizeModelCoefficients] Not enough inliers (%zu) to refine the model.\n",
              this->model_name_.c_str(), inliers.size());
    return;
  }
  // Least squares of D = a'u + b'v + c' in the normal equations, centred for conditioning.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto index : inliers)
    mean += (*this->input_)[index].getVector3fMap().template cast<double>();
  mean /= static_cast<double>(inliers.size());
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const auto index : inliers) {
    const Eigen::Vector3d p = (*this->input_)[index].getVector3fMap().template cast<double>() - mean;
    const Eigen::Vector3d row(p.x(), p.y(), 1.0);
    const double disparity = -p.z() / depth_scale_;
    normal_matrix.noalias() += row * row.transpose();
    rhs += row * disparity;
  }
  const Eigen::LDLT<Eigen::Matrix3d> solver(normal_matrix);
  const Eigen::Vector3d x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite() || normal_matrix.determinant() <= 0.0) {
    PCL_ERROR("[facade::%s::optimizeModelCoefficients] Inliers do not span a plane; keeping the model.\n",
              this->model_name_.c_str());
    return;
  }
  // Undo the centring: D = a(u - ū) + b(v - v̄) + c0 + D̄ with D̄ = -z̄/k.
  const double a = x[0];
  const double b = x[1];
  const double c = x[2] - mean.z() / depth_scale_ - a * mean.x() - b * mean.y();
  Eigen::Vector4d uvd(a, b, 1.0 / depth_scale_, c);
  uvd /= uvd.head<3>().norm();
  optimized_coefficients = uvd.cast<float>();
}

template <typename PointT, typename PointNT>
void SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::projectPoints(const pcl::Indices& inliers,
                                                                             const Eigen::VectorXf& model_coefficients,
                                                                             PointCloud& projected_points,
                                                                             bool copy_data_fields) const
{
  if (!isModelValid(model_coefficients)) {
    PCL_ERROR("[facade::%s::projectPoints] Given model is invalid.\n", this->model_name_.c_str());
    return;
  }
  // Solve n_u u + n_v v + n_d z + θ = 0 for z at each point's own (u, v).
  const auto project = [&](PointT& p) {
    p.z = -(model_coefficients[0] * p.x + model_coefficients[1] * p.y + model_coefficients[3]) / model_coefficients[2];
  };
  projected_points.header = this->input_->header;
  projected_points.is_dense = this->input_->is_dense;
  if (copy_data_fields) {
    projected_points = *this->input_;
    for (const auto index : inliers)
      project(projected_points[index]);
  } else {
    projected_points.resize(inliers.size());
    projected_points.width = static_cast<std::uint32_t>(inliers.size());
    projected_points.height = 1;
    for (std::size_t i = 0; i < inliers.size(); ++i) {
      projected_points[i] = (*this->input_)[inliers[i]];
      project(projected_points[i]);
    }
  }
}

template <typename PointT, typename PointNT>
bool SampleConsensusModelNormalWeightedPlane<PointT, PointNT>::doSamplesVerifyModel(
    const std::set<pcl::index_t>& indices, const Eigen::VectorXf& model_coefficients, const double threshold) const
{
  if (!checkInputs("doSamplesVerifyModel") || !isModelValid(model_coefficients))
    return false;
  const Scoring prepared = scoring(model_coefficients);
  const auto cutoff = static_cast<float>(threshold);
  for (const auto index : indices)
    if (!(error(prepared, index, cutoff) < cutoff))
      return false;
  return true;
}

}  // namespace facade
