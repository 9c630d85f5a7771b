#pragma once
/// \file sac_model_normal_weighted_plane.h
/// \brief The paper's RANSAC plane model (§4.2.2, Eq. 17): a disparity residual weighted by local normal agreement.

#include <vector>

#include <pcl/sample_consensus/sac_model_plane.h>

namespace facade {

/// \brief A plane model on the (u, v, -depth_scale·D) cloud whose point error is
/// `E = (1 + w·(1 - |<n_m, n_local>|)) · E_m`, with `E_m = |a'u + b'v + c' - D|` the disparity residual in pixels
/// and `w` the normal distance weight. With `w = 1` (the default) this is Eq. 17 exactly,
/// `E = (2 - |<n_m, n_local>|) · E_m`; `w = 0` is the plain disparity-residual plane.
///
/// Coefficients are PCL's plane form `[n_u, n_v, n_d, θ]` with `n·(u, v, -depth_scale·D) + θ = 0` (what
/// facade::Plane::uvdCoefficients() and facade::Plane::fromUvdCoefficients() convert), so the model runs under the
/// precompiled `pcl::RandomSampleConsensus<pcl::PointXYZ>`, MSAC, LMedS, PROSAC, ... through its virtual functions.
/// The normals cloud (setInputNormals()) is indexed like the input cloud; a NaN normal counts as `|<·,·>| = 0`
/// (the full 2·E_m penalty). Planes with `|n_d|` below 1e-6 (through the optical centre: no disparity form) are
/// rejected as invalid models.
///
/// - optimizeModelCoefficients() refits `D = a'u + b'v + c'` by least squares over the inliers (the residual the
///   model scores), not the orthogonal PCA fit of SampleConsensusModelPlane.
/// - projectPoints() moves each point along the disparity axis onto the plane, so it stays on its pixel.
/// - getModelType() reports `pcl::SACMODEL_NORMAL_PLANE`: PCL's enum has no value for user models and this is the
///   closest (a plane scored with normals). Do not hand the enum to pcl::SACSegmentation, which would build PCL's
///   own SampleConsensusModelNormalPlane instead.
///
/// \code
/// auto model = std::make_shared<facade::SampleConsensusModelNormalWeightedPlane<pcl::PointXYZ, pcl::Normal>>(sub);
/// model->setInputNormals(sub_normals);   // normals[i] belongs to (*sub)[i]
/// model->setDepthScale(1.0);
/// pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, /*threshold_px=*/0.3);
/// ransac.computeModel();
/// \endcode
template <typename PointT, typename PointNT>
class SampleConsensusModelNormalWeightedPlane : public pcl::SampleConsensusModelPlane<PointT>,
                                                public pcl::SampleConsensusModelFromNormals<PointT, PointNT>
{
public:
  using Base = pcl::SampleConsensusModelPlane<PointT>;
  using PointCloud = typename Base::PointCloud;
  using PointCloudPtr = typename Base::PointCloudPtr;
  using PointCloudConstPtr = typename Base::PointCloudConstPtr;
  using Ptr = std::shared_ptr<SampleConsensusModelNormalWeightedPlane<PointT, PointNT>>;
  using ConstPtr = std::shared_ptr<const SampleConsensusModelNormalWeightedPlane<PointT, PointNT>>;

  /// \param[in] random as in PCL: seed the sampler from the clock (true) or with a fixed seed (false); prefer
  /// setSeed() for reproducible runs that differ.
  explicit SampleConsensusModelNormalWeightedPlane(const PointCloudConstPtr& cloud, bool random = false);
  SampleConsensusModelNormalWeightedPlane(const PointCloudConstPtr& cloud, const pcl::Indices& indices,
                                          bool random = false);
  ~SampleConsensusModelNormalWeightedPlane() override = default;

  /// \brief The k of the (u, v, -k·D) cloud (default 1); needed to turn plane coefficients into disparity residuals.
  void setDepthScale(double depth_scale) { depth_scale_ = depth_scale; }
  double getDepthScale() const { return depth_scale_; }

  /// \brief Reseeds the generator that draws the minimal samples.
  void setSeed(unsigned seed) { this->rng_alg_.seed(seed); }

  /// \brief Copies the points and normals of the current indices into flat arrays, which countWithinDistance()
  /// (RANSAC's inner loop, run for every hypothesis) then scores several at a time. Call it after setIndices()
  /// and setInputNormals(); the copy is used only while the input cloud, the normals and the indices are the very
  /// objects it was made from (PCL's setIndices() always makes a new one), so a stale copy is never read — the
  /// clouds are read through the indices instead.
  void prepareScoring();

  /// \brief The error E of point \p index (an index of the input cloud) under \p model_coefficients, in pixels.
  double pointError(const Eigen::VectorXf& model_coefficients, pcl::index_t index) const;

  void getDistancesToModel(const Eigen::VectorXf& model_coefficients, std::vector<double>& distances) const override;
  void selectWithinDistance(const Eigen::VectorXf& model_coefficients, const double threshold,
                            pcl::Indices& inliers) override;
  std::size_t countWithinDistance(const Eigen::VectorXf& model_coefficients, const double threshold) const override;
  void optimizeModelCoefficients(const pcl::Indices& inliers, const Eigen::VectorXf& model_coefficients,
                                 Eigen::VectorXf& optimized_coefficients) const override;
  void projectPoints(const pcl::Indices& inliers, const Eigen::VectorXf& model_coefficients,
                     PointCloud& projected_points, bool copy_data_fields = true) const override;
  bool doSamplesVerifyModel(const std::set<pcl::index_t>& indices, const Eigen::VectorXf& model_coefficients,
                            const double threshold) const override;

  /// \brief pcl::SACMODEL_NORMAL_PLANE (see the class comment).
  pcl::SacModel getModelType() const override { return pcl::SACMODEL_NORMAL_PLANE; }

protected:
  /// \brief The base checks plus a finite plane with a disparity form (|n_d| >= 1e-6) and a depth scale > 0.
  bool isModelValid(const Eigen::VectorXf& model_coefficients) const override;

private:
  /// A model prepared once for scoring many points: unit normal, offset, and the factor from orthogonal distance
  /// in (u, v, -k·D) to disparity pixels.
  struct Scoring
  {
    Eigen::Vector3f normal;
    float offset;
    float px_per_unit;
    float weight;
  };
  Scoring scoring(const Eigen::VectorXf& model_coefficients) const;
  /// E of point \p index; once the disparity residual alone reaches \p cutoff that residual is returned (E is at
  /// least as large), which spares the normal term for the clear outliers.
  float error(const Scoring& scoring, pcl::index_t index, float cutoff) const;
  bool checkInputs(const char* caller) const;

  /// The points and normals of the indices prepareScoring() saw, one array per coordinate; a NaN normal is stored
  /// as zero, whose cosine with any plane is 0 (no agreement), as error() treats it.
  struct FlatSamples
  {
    pcl::IndicesConstPtr indices;
    PointCloudConstPtr cloud;
    typename pcl::PointCloud<PointNT>::ConstPtr normals;
    std::vector<float> x, y, z, nx, ny, nz;
  };
  FlatSamples flat_;

  double depth_scale_ = 1.0;
};

}  // namespace facade
