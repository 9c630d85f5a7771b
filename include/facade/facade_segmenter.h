#pragma once
/// \file facade_segmenter.h
/// \brief The whole chain of docs/design.md's data flow for one frame: candidate planes (§4.2), the mid-level building
/// mask and the high-level facade labels (§4.3-4.4), and each facade's plane in every form.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "facade/bma_classifier.h"
#include "facade/calibration.h"
#include "facade/facade_labeler.h"
#include "facade/ground_plane.h"
#include "facade/plane.h"
#include "facade/plane_candidates.h"
#include "facade/plane_fit.h"

namespace facade {

/// \brief One segmented facade: the pixels labelled with one plane, and that plane's estimate (PlaneEstimate: the
/// covariance and RMS residual of the least-squares fit on `inliers`).
struct SegmentedFacade : PlaneEstimate
{
  int id = 0;                 ///< 1..n, the value in FacadeSegmentation::facades
  int candidate_id = 0;       ///< the PlaneCandidate it started from
  pcl::PointIndices indices;  ///< labelled pixels, lattice indices v·W + u, sorted
  std::size_t inliers = 0;    ///< labelled pixels with valid disparity within the labeler's refit band of the plane
};

/// \brief One facade, one label: which facades one plane fits. Greedily, the pair whose union one plane fits with the
/// smallest RMS residual is merged, while a pair qualifies: their planes (the fits', else \p planes; metric normals
/// with a calibration, else (u, v, -depth_scale·D)) within \p max_angle_deg of each other (a small piece's normal is
/// unreliable: this only keeps walls at a corner apart); the union's plane within \p max_turn_deg of the larger
/// piece's (two parallel walls side by side, one behind the other, are fitted by one plane turned away from both,
/// with little extra residual); and the RMS that one plane adds over two, sqrt((RSS_union − RSS_a − RSS_b) / n), at
/// most \p max_extra_rms times the two's own pooled RMS sqrt((RSS_a + RSS_b) / n) — a merge may cost what the
/// disparity's own noise costs (SGBM's local biases between pieces of one wall), not what a plane several noise
/// widths off costs. A group's own RSS is the sum of its original facades' (the residual a grown group's fit has
/// holds the structure it absorbed: judged against it, merges cascade, e.g. three walls of a corner into one).
/// \p fits (of the facades' pixels, or of their block means: FacadeSegmenter::Options::merge_block_px) are merged
/// in place: a group's sums end up in its first facade's fit. Returns the group of each facade, 0..g-1 in the order
/// of the groups' first facades.
std::vector<int> groupCoplanarFacades(std::vector<PlaneFit>& fits, const std::vector<Plane>& planes,
                                      const std::optional<StereoCalibration>& calibration, double depth_scale,
                                      double max_angle_deg, double max_turn_deg, double max_extra_rms);

/// \brief One facade, one plane: a facade that several planes side by side explain much better than one (walls
/// that meet at a corner, or stand one behind another, given one label by the labelling or the coplanar merge) is
/// split between image columns.
///
/// Facade k of \p facades (CV_16UC1, 0 = none, k = planes[k - 1]) is tested on the means of its pixels with a valid
/// disparity within \p test_band_px of planes[k - 1] over blocks of \p block_px a side, weighted by their pixels
/// (the coplanar merge's measure). Its block columns are cut into the pieces (each three or more non-empty block
/// columns and at least \p min_share of those pixels) whose planes leave the least residual, for 1, 2, ... up to
/// \p max_pieces pieces (dynamic programming over the cuts); p + 1 pieces are taken over p while the RMS the p
/// pieces leave over the p + 1, in units of what the p + 1 leave, sqrt((RSS_p - RSS_p+1) / RSS_p+1), is at least
/// \p min_ratio and the F statistic of that test, ratio² (blocks - 3 (p + 1)) / 3, at least \p min_f (a small
/// facade's few blocks split well by chance). Within two blocks of each cut the labels change where the two
/// neighbouring planes meet, row by row, when that line crosses the window in every row (two walls meeting in view),
/// else at the one column where they explain the pixels best (residuals truncated at test_band_px); placed from the
/// blocks' planes, then again from the planes fitted to the pieces' pixels within \p refit_band_px (twice). The
/// leftmost piece keeps label k, the others become facades planes.size() + 1, ... with their planes appended. Pieces
/// are cut along image columns: the line where two vertical walls meet while the camera is upright (little roll).
/// With \p accept, a facade is split only when it accepts every piece's plane (the verticality prior). Returns, for
/// each facade of the output, the input facade it came from.
std::vector<int> splitFacadesAtCreases(const cv::Mat& disparity_px, std::vector<Plane>& planes, cv::Mat& facades,
                                       double test_band_px, double refit_band_px, int block_px, double min_ratio,
                                       double min_f, double min_share, int max_pieces,
                                       const std::function<bool(const Plane&)>& accept = {});

/// \brief Facades grown onto the pixels their planes explain: from every pixel labelled k in \p facades (CV_16UC1,
/// 0 = none, k = planes[k - 1]), the label spreads to 4-neighbours labelled 0 that have a valid disparity within
/// \p band_px of plane k and P(building) of at least \p min_probability in \p probability (CV_32FC1), breadth first
/// from all facades at once (a pixel two facades reach in the same step goes to the lower label). The growth stops
/// at a depth step (a tree or a car in front of the wall), at pixels without disparity (sky, the matcher's border
/// band) and where the classifier is sure of background (road). Returns the pixels it labelled.
std::size_t growFacades(const cv::Mat& disparity_px, const cv::Mat& probability, const std::vector<Plane>& planes,
                        double band_px, double min_probability, cv::Mat& facades);

/// \brief Everything FacadeSegmenter::segment() produced and measured.
struct FacadeSegmentation
{
  cv::Mat probability;  ///< CV_32FC1 P(building): the caller's, or the classifier's
  cv::Mat building;     ///< CV_8UC1, 255 = building (the mid-level labels, and the pixels the facades grew onto)
  cv::Mat facades;      ///< CV_16UC1, 0 = no facade, k = facades[k - 1]
  std::vector<SegmentedFacade> planes;
  PlaneCandidates candidates;                             ///< the candidate planes the labels chose from
  std::optional<GroundPlane> ground;                      ///< the ground and up direction, when calibrated
  double mid_energy = 0.0, high_energy = 0.0;             ///< Eq. 18 of the mid-level mask, Eq. 20 of the labels
  std::vector<std::pair<std::string, double>> timing_ms;  ///< per stage, in order, then "total"
};

/// \brief Candidate planes, building mask and facade segmentation of one frame, from its disparity and P(building)
/// (the caller's, or a BmaClassifier's on the left image).
///
/// Keep one segmenter for a stream of frames: the first frame allocates the MRFs' graphs, the frames after it reuse
/// them (docs/benchmarks.md has both costs); FacadeSequence adds facade ids that last from frame to frame. One
/// segmenter per thread.
///
/// \code
/// facade::FacadeSegmenter segmenter(facade::FacadeSegmenter::Options::defaults(16.0));
/// facade::FacadeSegmentation result = segmenter.segment(disparity_px, probability, calibration);
/// for (const auto& f : result.planes) std::cout << f.id << ": " << f.indices.indices.size() << " px\n";
/// \endcode
class FacadeSegmenter
{
public:
  struct Options
  {
    PlaneCandidateExtractor::Options candidates;
    FacadeLabeler::Options labeler;
    std::size_t min_facade_px = 0;  ///< facades with fewer labelled pixels become label 0
    /// segment() with a classifier: P(building) scored once per aggregate of this level of the intensity
    /// hierarchy, at its member nearest the centroid (BmaClassifier::predict's representative_level; 0: every
    /// pixel). Level 2 halves the classification's time (docs/bma.md, "Speed"); unused when P is given.
    int classify_level = 0;
    /// The verticality prior (the paper's future work): with a calibration, candidate planes tilted more than this
    /// from vertical (the up direction: given, else the fitted ground's) are not offered as facade labels, and a
    /// facade whose refitted plane is tilted more gets none. 90: off (paper).
    double max_facade_tilt_deg = 90.0;
    /// One facade, one label: facades that one plane fits within the disparity's noise (groupCoplanarFacades with
    /// these three bounds, on the facades' block means) become one, its plane refitted to the union's pixels in the
    /// band of that plane. Off in paper.
    bool merge_coplanar = false;
    double merge_max_angle_deg = 60.0;  ///< between the two pieces' planes
    double merge_max_turn_deg = 15.0;   ///< between the union's plane and the larger piece's
    double merge_max_extra_rms = 10.0;  ///< RMS added by one plane over two, in units of the pieces' own RMS
    /// The merge is tested on the means of each facade's band inliers over blocks of this many pixels a side
    /// (weighted by their pixels; 1: on the pixels). Independent pixel noise averages out of the pieces' own RMS,
    /// the noise correlated over a block (SGBM's local biases) does not: one bound then serves both.
    int merge_block_px = 16;
    /// One facade, one plane: after the merge, a facade that planes side by side explain better than one is split
    /// between image columns (splitFacadesAtCreases with these bounds, on merge_block_px blocks of its pixels within
    /// split_band_px of its plane, the pieces refitted in the labeler's refit band). Off in paper.
    bool split_creases = false;
    double split_min_ratio = 0.7;
    double split_min_f = 10.0;
    double split_band_px = 1.5;
    double split_min_share = 0.1;
    int split_max_pieces = 4;
    /// Facades grown (growFacades) onto the neighbouring pixels their final planes explain within grow_band_px whose
    /// P(building) is at least grow_min_probability; those pixels join the building mask. The classifier misses
    /// parts of real walls (shadows, windows, unusual textures) that the disparity shows lie on a facade's plane.
    /// Off in paper.
    bool grow_facades = false;
    double grow_band_px = 1.0;
    double grow_min_probability = 0.2;
    /// The MRF stages on a coarser lattice: P(building) and the disparity reduced to blocks of lattice_step ×
    /// lattice_step pixels (P their mean, the disparity the mean of their valid pixels, none where fewer than half
    /// are valid), both labellings solved on the blocks (the candidate planes carried to the blocks' coordinates),
    /// then brought back to every pixel: a pixel takes its block's label, except beside a block of another label,
    /// where the mask is solved again on the pixels (FacadeLabeler::relabelBuilding, the rest fixed) and the plane
    /// label is the block's plane while the pixel lies in its refit band, else the plane of the blocks around that is
    /// nearest the pixel's disparity (within labeler.plane_residual_scale_px, 1.5 px when that is 0). The candidates, the
    /// merge, the split, the growth and the facades' fits stay on the pixels. γ_m and γ_h follow the lattice's width
    /// (labeler.smoothness_reference_width_px; with none they are divided by the step), so that a region keeps the
    /// balance of its sites and its border. 1: every pixel its own site (paper, default); 2 solves a quarter of the
    /// sites (docs/facade_labeling.md, "A coarser lattice"). The facades' planes are then the fits of their pixels
    /// within the refit band of the coarse labelling's planes.
    int lattice_step = 1;
    GroundPlaneEstimator::Options ground;

    /// \brief Throws facade::InputError naming the first bad field.
    void validate() const;
    /// \brief PlaneCandidateExtractor::Options::paper and FacadeLabeler::Options::paper.
    static Options paper(double disparity_scale);
    /// \brief PlaneCandidateExtractor::Options::defaults and FacadeLabeler::Options::defaults, the verticality prior
    /// at 25°, the coplanar merge and the crease split (docs/facade_labeling.md measures each).
    static Options defaults(double disparity_scale);
    /// \brief "paper" or "default"; anything else throws facade::InputError.
    static Options preset(const std::string& name, double disparity_scale);
    /// \brief A preset with some fields changed: "default" or "default{merge_coplanar=0;labeler.gamma_mid=2}", the
    /// keys those of set(). Throws facade::InputError naming what is wrong.
    static Options fromSpec(const std::string& spec, double disparity_scale);
    /// \brief Sets one segmentation field by name from text (numbers read strictly; true / false or 1 / 0):
    /// max_facade_tilt_deg, merge_coplanar, merge_max_angle_deg, merge_max_turn_deg, merge_max_extra_rms,
    /// merge_block_px, split_creases, split_min_ratio, split_min_f, split_band_px, split_min_share, split_max_pieces,
    /// classify_level, min_facade_px, grow_facades, grow_band_px, grow_min_probability, lattice_step, and
    /// labeler.gamma_mid, labeler.gamma_high, labeler.smoothness_reference_width_px, labeler.max_disparity_quantile,
    /// labeler.enclosed_holes_only, labeler.hole_border_share, labeler.plane_residual_scale_px,
    /// labeler.fill_invalid_regions, labeler.refit_iterations, labeler.refit_inlier_px, labeler.plane_label_cost.
    /// Throws facade::InputError for another key or a value that is not one.
    void set(const std::string& key, const std::string& value);
  };

  /// A segmenter owns its extractor and labeler and through them their workspaces, the buffers one frame leaves to
  /// the next: segment() is therefore not const, one segmenter per thread. A copy has the options and buffers of
  /// its own.
  FacadeSegmenter() = default;
  explicit FacadeSegmenter(const Options& options)
      : options_(options), candidates_(options.candidates), labeler_(options.labeler)
  {
  }

  const Options& options() const { return options_; }
  /// \brief New options; the buffers earlier frames left (the extractor's and the labeler's) stay.
  void setOptions(const Options& options)
  {
    options_ = options;
    candidates_.setOptions(options.candidates);
    labeler_.setOptions(options.labeler);
  }

  /// \brief The whole chain on a CV_32F disparity map (pixels, NaN invalid) and a CV_32F P(building) in [0, 1] of
  /// the same size. With a calibration the ground is fitted (GroundPlaneEstimator; \p up, e.g. an IMU's, in the left
  /// camera frame, y down, is its prior and the up direction of the verticality prior). Throws facade::InputError
  /// for a wrong type or size or a zero \p up; an all-invalid disparity, an all-background probability or a frame
  /// without candidate planes gives a valid result with no facades.
  FacadeSegmentation segment(const cv::Mat& disparity_px, const cv::Mat& probability,
                             const std::optional<StereoCalibration>& calibration = std::nullopt,
                             const std::optional<Eigen::Vector3d>& up = std::nullopt);

  /// \brief The whole chain from the left image (CV_8UC1 or CV_8UC3) and its disparity, with P(building) from the
  /// BMA+D \p classifier (§2-3; a model with geometric features needs the calibration); timing_ms starts with its
  /// "ground" and "classify" stages.
  FacadeSegmentation segment(const cv::Mat& image, const cv::Mat& disparity_px, const BmaClassifier& classifier,
                             const std::optional<StereoCalibration>& calibration = std::nullopt,
                             const std::optional<Eigen::Vector3d>& up = std::nullopt);

private:
  FacadeSegmentation segmentWith(const cv::Mat& disparity_px, const cv::Mat& probability,
                                 const std::optional<SceneGeometry>& geometry);
  std::optional<SceneGeometry> geometryOf(const cv::Mat& disparity_px,
                                          const std::optional<StereoCalibration>& calibration,
                                          const std::optional<Eigen::Vector3d>& up) const;

  Options options_;
  // One of each for every frame: they keep their full-frame buffers from one frame to the next.
  PlaneCandidateExtractor candidates_;
  FacadeLabeler labeler_;
};

}  // namespace facade
