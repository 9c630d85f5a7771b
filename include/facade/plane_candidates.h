#pragma once
/// \file plane_candidates.h
/// \brief Candidate facade planes by iterated RANSAC on sampled points with local PCA normals (§4.2).

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"
#include "facade/plane.h"

namespace facade {

/// \brief One candidate plane: its estimate (PlaneEstimate: the plane, and the covariance and RMS residual of the
/// least-squares fit on `support` less `fit_left_out`; under `paper`, which does not refit, the RANSAC plane with
/// the fit's measures on its support) and the pixels behind it.
struct PlaneCandidate : PlaneEstimate
{
  int id = 0;                        ///< 1..n in extraction order (RANSAC's best supported first)
  pcl::PointIndices sample_inliers;  ///< RANSAC consensus set: lattice indices (v·W + u) of sampled points
  pcl::PointIndices support;         ///< lattice pixels the plane explains (see PlaneCandidateExtractor),
                                     ///< disjoint between candidates, sorted
  /// Pixels of `support` in its crossing strips, left out of the fit (see PlaneCandidateExtractor), sorted; empty
  /// under `paper`
  pcl::PointIndices fit_left_out;
};

/// \brief Why the extraction loop ended.
enum class CandidateStop
{
  Clustered,     ///< the clustered fraction of the usable samples was reached (the paper's rule)
  NoConsensus,   ///< RANSAC found no consensus set of at least min_inliers among the remaining samples
  MaxPlanes,     ///< max_planes candidates were found
  TooFewSamples  ///< fewer usable samples (finite normals) than min_inliers to begin with
};
std::string toString(CandidateStop stop);

/// \brief Everything extract() measured.
struct PlaneCandidates
{
  std::vector<PlaneCandidate> planes;
  pcl::Indices samples;               ///< lattice indices of the sampled points (ValidPointSampler)
  std::size_t usable_samples = 0;     ///< samples with a finite normal, the set RANSAC clusters
  std::size_t clustered_samples = 0;  ///< usable samples assigned to a candidate
  CandidateStop stop = CandidateStop::NoConsensus;
  double threshold_px = 0.0;  ///< the inlier threshold used
  cv::Size frame_size;        ///< W×H of the lattice
  double sample_ms = 0.0, normals_ms = 0.0, ransac_ms = 0.0, refit_ms = 0.0;
};

/// \brief Iterated RANSAC plane extraction on a disparity map (§4.2).
///
/// Sample `sampling.sample_count` valid pixels, estimate their 5×5 PCA normals (WindowNormalEstimation), drop the
/// samples whose normal is NaN, then repeat: RANSAC with SampleConsensusModelNormalWeightedPlane (Eq. 17) on the
/// remaining samples, take the consensus set as a candidate and remove it, until `ransac.clustered_fraction` of the
/// usable samples is clustered, no consensus set of `ransac.min_inliers` is found, or `ransac.max_planes` is reached.
/// With `refit.enabled`, each candidate is then refitted by least squares on its support: the valid pixels within the
/// inlier threshold of it whose local-mean disparity (`refit.smoothing_px` window) lies within the candidate's own
/// robust gate, one candidate per pixel by priority (extraction order, then tightest gate first), in the
/// 4-connected regions holding at least half its largest region. Later `sampling.rounds` sample again among the
/// pixels no candidate supports. With `split.enabled`, a candidate whose support two planes explain far better than
/// one (two far facades at similar disparity) becomes two; then candidates that one plane explains as well as two
/// are merged (`split.resplit` tests the near-vertical candidates once more after the passes that follow). The
/// final plane of each candidate is the least-squares fit of its full-resolution support, the fit its covariance
/// describes, less the strips where another candidate's plane comes within gate + min(gate, other gate) of its own:
/// there the pixels' noise decides which of the two takes them, and what one keeps would tilt its fit (unless such
/// a strip holds half its support: two candidates along one surface). Without the refit the plane is RANSAC's
/// minimal-sample model.
/// docs/plane_candidates.md gives the reasons and the measurements.
///
/// \code
/// facade::PlaneCandidateExtractor extractor(facade::PlaneCandidateExtractor::Options::defaults(16.0));
/// facade::PlaneCandidates found = extractor.extract(disparity_px, calibration);
/// for (const auto& c : found.planes) std::cout << c.id << ": " << c.plane.coefficients().transpose() << "\n";
/// \endcode
class PlaneCandidateExtractor
{
public:
  struct Options
  {
    /// Which points RANSAC sees, and their normals.
    struct Sampling
    {
      std::size_t sample_count = 2000;  ///< points sampled from the valid pixels (paper: 2000)
      int window_px = 5;                ///< normal window (paper: 5×5, Eq. 15)
      int min_neighbours = 5;           ///< finite points in the window for a normal
      int rounds = 1;                   ///< sample-and-RANSAC rounds; later ones on pixels no candidate supports
      /// A later round needs at least this share of the frame's pixels valid and unsupported (2000 px at 500×312).
      double min_unsupported_share = 2000.0 / (500.0 * 312.0);
    };
    /// Iterated RANSAC with Eq. 17's model.
    struct Ransac
    {
      double normal_weight = 1.0;       ///< w of E = (1 + w(1 - |cos|))·E_m; 1 = Eq. 17, 0 = plain residual
      double clustered_fraction = 0.8;  ///< stop once this fraction of usable samples is clustered (paper: 80 %)
      int max_iterations = 2000;        ///< RANSAC iteration budget per plane
      double confidence = 0.99;         ///< RANSAC's probability of drawing one all-inlier sample
      std::size_t min_inliers = 20;     ///< a consensus set smaller than this means "no consensus"
      int max_planes = 12;
    };
    /// The least-squares refit of each candidate on the pixels it explains.
    struct Refit
    {
      bool enabled = true;   ///< least-squares refit on all lattice pixels within the threshold
      int iterations = 3;    ///< support passes per refit
      int smoothing_px = 5;  ///< refit support gate on the local mean disparity over this window; < 3: off
      /// Candidates whose final support holds less than this share of the frame's pixels are dropped (ids stay
      /// 1..n). Shares rather than pixel counts, so that a frame of another resolution keeps the same candidates.
      double min_support_share = 0.0;
    };
    /// The split of candidates that are two planes (with the refit and smoothing).
    struct Split
    {
      bool enabled = false;  ///< split a candidate whose support is two planes (F-test)
      /// Once the passes after the split and the merges are done, test the candidates for two planes again, then
      /// settle the halves with the refit's passes and merge back halves that are one plane. A candidate can grow
      /// over two facades in those passes; this catches it (docs/plane_candidates.md). On in `default`.
      bool resplit = false;
      /// With resplit and a calibration, only candidates whose metric plane is within this angle of vertical in
      /// the camera frame (a level camera, as on the paper's robot) are tested again: facades are vertical, and so
      /// is a plane through two of them, while the ground and the tilted clutter candidates that a second test
      /// would split for nothing (at 24 % more instructions on the benchmark frame) are not. 90 tests every
      /// candidate, as does a call without a calibration: the disparity plane alone does not say how a plane
      /// stands in the world.
      double resplit_max_tilt_deg = 15.0;
    };

    Sampling sampling;
    Ransac ransac;
    Refit refit;
    Split split;
    double depth_scale = 1.0;       ///< k of the (u, v, -k·D) cloud: shapes normals and the Eq. 17 weight
    double sigma_px = 5.0 / 16.0;   ///< inlier noise σ in pixels of disparity (paper: σ_η = 5 raw units)
    double threshold_sigmas = 1.0;  ///< inlier threshold = threshold_sigmas · sigma_px
    unsigned seed = 1;

    double thresholdPx() const { return threshold_sigmas * sigma_px; }
    /// \brief refit.min_support_share of a frame of \p frame_pixels, in pixels (rounded).
    std::size_t minSupportPx(std::size_t frame_pixels) const;
    /// \brief sampling.min_unsupported_share of a frame of \p frame_pixels, in pixels (rounded).
    std::size_t minUnsupportedPx(std::size_t frame_pixels) const;
    /// \brief Throws facade::InputError naming the first bad field.
    void validate() const;

    /// \brief The paper's settings: 2000 samples, 5×5, σ_η = 5 raw units (5 / disparity_scale px) as the inlier
    /// threshold, 80 %, Eq. 17, no refit.
    static Options paper(double disparity_scale);
    /// \brief This project's measured settings (docs/plane_candidates.md lists each difference from paper()).
    static Options defaults(double disparity_scale);
    /// \brief "paper" or "default"; anything else throws facade::InputError.
    static Options preset(const std::string& name, double disparity_scale);
  };

  /// An extractor owns a workspace: the full-frame buffers extract() keeps from one call to the next, so that a
  /// frame loop does not allocate (and fault in) them for every frame. extract() is therefore not const: one
  /// extractor per thread. A copy has the options and a workspace of its own (empty until its first call).
  PlaneCandidateExtractor();
  explicit PlaneCandidateExtractor(const Options& options);
  ~PlaneCandidateExtractor();
  PlaneCandidateExtractor(const PlaneCandidateExtractor& other);
  PlaneCandidateExtractor& operator=(const PlaneCandidateExtractor& other);
  PlaneCandidateExtractor(PlaneCandidateExtractor&&) noexcept;
  PlaneCandidateExtractor& operator=(PlaneCandidateExtractor&&) noexcept;

  const Options& options() const { return options_; }
  void setOptions(const Options& options) { options_ = options; }

  /// \brief Candidates of a CV_32F disparity map (pixels, NaN invalid). An all-invalid map gives an empty result.
  PlaneCandidates extract(const cv::Mat& disparity_px,
                          const std::optional<StereoCalibration>& calibration = std::nullopt);

  /// \brief The same on an organised (u, v, -depth_scale·D) cloud (uvdCloudFromDisparity with options().depth_scale).
  /// Throws facade::InputError for an unorganised or empty cloud.
  PlaneCandidates extract(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& uvd_cloud,
                          const std::optional<StereoCalibration>& calibration = std::nullopt);

private:
  struct Workspace;
  Workspace& workspace();  ///< this extractor's (a fresh one after a move)
  PlaneCandidates extract(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& uvd_cloud,
                          const std::optional<StereoCalibration>& calibration, Workspace& workspace) const;

  Options options_;
  std::unique_ptr<Workspace> workspace_;
};

/// \brief The support of every candidate as a CV_16UC1 label map of frame_size: k = candidate id k, 0 = none.
/// Used for cloud.pcd and the overlay.
cv::Mat supportLabels(const PlaneCandidates& candidates);

}  // namespace facade
