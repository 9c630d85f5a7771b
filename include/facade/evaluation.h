#pragma once
/// \file evaluation.h
/// \brief The measures of the paper's §5 (docs/evaluation.md defines each as computed here): pixel confusion
/// matrices (Tables 1 and 3), F-scores, the ROC curve and its area (Fig. 6), the facade detection rate (§5.3), the
/// pixel-weighted angular error and its histogram (Fig. 8), and the largest- and best-segment comparison (Table 4,
/// Fig. 10).

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"
#include "facade/plane.h"

namespace facade {

/// \brief Pixel counts of a building / background prediction against the truth (building is the positive class).
struct ConfusionMatrix
{
  long long tp = 0;  ///< building called building
  long long fn = 0;  ///< building called background
  long long fp = 0;  ///< background called building
  long long tn = 0;  ///< background called background

  /// \brief Adds the pixels of CV_8UC1 masks (non-zero = building) of one size; where \p where (CV_8UC1) is given,
  /// only its non-zero pixels. facade::InputError on a type or size mismatch.
  void add(const cv::Mat& predicted, const cv::Mat& truth, const cv::Mat& where = cv::Mat());
  ConfusionMatrix& operator+=(const ConfusionMatrix& other);

  long long total() const { return tp + fn + fp + tn; }
  /// \brief Table 1's rows in %: building recognised (tp / (tp + fn)) and background recognised (tn / (tn + fp)).
  double buildingRatePercent() const;
  double backgroundRatePercent() const;
  double precision() const;  ///< tp / (tp + fp); NaN without predicted building
  double recall() const;     ///< tp / (tp + fn); NaN without true building
  double fScore() const;     ///< 2 tp / (2 tp + fp + fn), the building F-score; NaN when tp + fp + fn = 0
  double accuracy() const;   ///< (tp + tn) / total
};

/// \brief The ROC curve of P(building) over pixels, from per-class histograms of P in `bins` equal bins.
class RocCurve
{
public:
  explicit RocCurve(int bins = 1000);

  /// \brief Adds CV_32FC1 probabilities in [0, 1] against a CV_8UC1 truth mask (non-zero = building), optionally
  /// only where \p where is non-zero. facade::InputError on a type or size mismatch or a value outside [0, 1].
  void add(const cv::Mat& probability, const cv::Mat& truth, const cv::Mat& where = cv::Mat());

  struct Point
  {
    double threshold;  ///< P >= threshold is called building
    double false_positive_rate;
    double true_positive_rate;
  };
  /// \brief From threshold 1 (nothing called building) down to 0 (everything), one point per bin edge.
  std::vector<Point> points() const;
  /// \brief The area under the curve: P(a random building pixel scores above a random background pixel), ties
  /// within a bin counted one half. NaN without pixels of both classes.
  double auc() const;

  /// \brief Adds another curve's pixels; facade::InputError when its bin count differs.
  RocCurve& operator+=(const RocCurve& other);

private:
  std::vector<double> building_, background_;
};

/// \brief How a truth facade is compared with the labels.
struct FacadeEvaluationOptions
{
  double min_coverage = 0.05;       ///< a facade is detected when plane labels cover this share of its pixels
  double min_segment_share = 0.01;  ///< a label counts as one of a facade's segments from this share of its pixels
  double depth_scale = 1.0;         ///< for the (u, v, -depth_scale·D) angles
};

/// \brief One truth facade against the labels of one frame.
struct FacadeComparison
{
  int id = 0;                ///< the truth facade's id
  long long pixels = 0;      ///< its pixels
  double frame_share = 0.0;  ///< its pixels / the frame's
  double covered = 0.0;      ///< share of its pixels with any plane label
  bool detected = false;     ///< covered >= min_coverage
  int segments = 0;          ///< labels holding >= min_segment_share of its pixels
  /// The chosen segment: the label with most of the facade's pixels ("largest"), or the segment with the smallest
  /// angle ("best"); label 0 when the facade has no segment.
  struct Choice
  {
    int label = 0;
    long long pixels = 0;                    ///< the label's pixels on the facade
    double share = 0.0;                      ///< of the facade's pixels (Table 4's "size, % of GT area" / 100)
    double frame_share = 0.0;                ///< of the frame's pixels (Fig. 10's size axis)
    double angle_uvd_deg = 0.0;              ///< dihedral angle to the truth plane in (u, v, -depth_scale·D)
    std::optional<double> angle_metric_deg;  ///< the same in metres, with a calibration
  };
  Choice largest, best;
};

/// \brief Every measure of one frame or, accumulated with +=, of a dataset.
struct FacadeEvaluation
{
  std::vector<FacadeComparison> facades;
  /// Fig. 8: pixels with a truth facade and a plane label, per 10° bin of the angle between the label's plane and the
  /// facade's (bin 8 holds 80-90°), and their sum of angles; metric when calibrated, else (u, v, -D).
  std::array<long long, 9> angle_histogram{};
  double angle_sum_deg = 0.0;
  long long angle_pixels = 0;
  bool metric = false;  ///< the angles above are metric
  /// The same histogram and sum in (u, v, -depth_scale·D) whether calibrated or not (equal to the above without a
  /// calibration).
  std::array<long long, 9> uvd_angle_histogram{};
  double uvd_angle_sum_deg = 0.0;

  /// \brief The pixel-weighted mean angular error (§5.3's 24.07° measure), metric when calibrated, or with \p uvd
  /// always in (u, v, -depth_scale·D); NaN without such pixels.
  double meanAngleDeg(bool uvd = false) const;
  /// \brief Detected facades / facades.
  double detectionRate() const;
  /// \brief The mean number of segments (labels holding >= min_segment_share of a facade) over the detected
  /// facades: 1 when every facade is one label (§5.4's first failure mode is a facade split into many). NaN without
  /// a detected facade.
  double segmentsPerDetectedFacade() const;
  /// \brief Table 4 for the largest or the best segment: the mean angle weighted by the chosen segment's pixels,
  /// and the mean share of the facade it covers (in %), over the facades that have a segment. Angles metric when
  /// calibrated, unless \p uvd; the best segment is the one of smallest metric angle either way.
  struct Table4Row
  {
    double mean_angle_deg = 0.0;
    double mean_share_percent = 0.0;
    int facades = 0;
  };
  Table4Row table4(bool best, bool uvd = false) const;

  FacadeEvaluation& operator+=(const FacadeEvaluation& other);
};

/// \brief Compares a frame's plane labels with its truth facades.
///
/// \p labels: CV_16UC1, 0 = none, k = \p planes[k - 1]; \p truth_ids: CV_16UC1 truth facade ids (0 = none) of the
/// same size; \p truth_planes: the plane of every truth facade id present (exact, or fitted by fitTruthPlanes). With
/// a calibration the angles are also metric (the histogram then uses them). facade::InputError on a type or size
/// mismatch, a label without a plane or a truth id without a plane.
FacadeEvaluation evaluateFacades(const cv::Mat& labels, const std::vector<Plane>& planes, const cv::Mat& truth_ids,
                                 const std::map<int, Plane>& truth_planes,
                                 const std::optional<StereoCalibration>& calibration = std::nullopt,
                                 const FacadeEvaluationOptions& options = {});

/// \brief The name of a Cityscapes label id (the ids of NAME_classes.png: 7 "road", 11 "building", 23 "sky", ...);
/// "class N" for an id Cityscapes does not define.
std::string cityscapesName(int id);

/// \brief A set of Cityscapes classes scored together.
struct ClassGroup
{
  std::string name;
  std::vector<int> ids;
};

/// \brief The clutter a facade label must not reach on a street: sky {23}, vegetation {21}, vehicle {26-33: car,
/// truck, bus, caravan, trailer, train, motorcycle, bicycle}, pole / sign {17-20: pole, pole group, traffic light,
/// traffic sign}.
const std::vector<ClassGroup>& streetClutterGroups();

/// \brief Per class of a class map (ids 0-255): its pixels, those a mask calls building, those with a facade label.
struct ClassBreakdown
{
  std::array<long long, 256> pixels{};
  std::array<long long, 256> called_building{};
  std::array<long long, 256> facade_labelled{};
  /// Of facade_labelled, the pixels without a disparity in the segmentation's input: a label they inherited (a hole
  /// the facade enclosed) rather than one their disparity took. Counted by frames added with their disparity.
  std::array<long long, 256> facade_labelled_without_disparity{};
  /// Of facade_labelled, those with a ground-truth disparity (KITTI's LiDAR), and of them those whose input
  /// disparity is invalid or more than kTruthErrorPx[k] from the truth (k = 0: 1 px, above the labelled building's
  /// median plane residual on KITTI, 0.75 px; k = 1: 3 px, KITTI's outlier bound): what the matcher got wrong
  /// where a label landed. Counted by frames added with both maps.
  static constexpr std::array<float, 2> kTruthErrorPx{1.0f, 3.0f};
  std::array<long long, 256> facade_labelled_with_truth{};
  std::array<std::array<long long, 256>, 2> facade_labelled_off_truth{};

  /// \brief Adds a frame: \p classes CV_8UC1; \p building CV_8UC1 (non-zero = building) or empty; \p facades
  /// CV_16UC1 (non-zero = a facade label) or empty; \p disparity_px, the segmentation's input, and \p truth_px,
  /// a ground truth, CV_32FC1 (invalid: not finite or ≤ 0) or empty. facade::InputError on a type or size mismatch.
  void add(const cv::Mat& classes, const cv::Mat& building, const cv::Mat& facades,
           const cv::Mat& disparity_px = cv::Mat(), const cv::Mat& truth_px = cv::Mat());
  ClassBreakdown& operator+=(const ClassBreakdown& other);

  /// \brief Sums over the ids of a group.
  long long pixelsOf(const std::vector<int>& ids) const;
  long long calledBuildingOf(const std::vector<int>& ids) const;
  long long facadeLabelledOf(const std::vector<int>& ids) const;
  long long facadeLabelledWithoutDisparityOf(const std::vector<int>& ids) const;
  long long facadeLabelledWithTruthOf(const std::vector<int>& ids) const;
  long long facadeLabelledOffTruthOf(const std::vector<int>& ids, std::size_t threshold) const;
};

/// \brief How well the planes of a frame's facade labels fit a ground-truth disparity (KITTI's LiDAR) on the pixels
/// of a region (the true building pixels): how many of them are labelled, |plane(u, v) - truth| on those, and why
/// the others are not (when the input disparity and the building mask are given).
struct TruthDisparityResiduals
{
  static constexpr double kBinPx = 0.01;  ///< histogram resolution
  static constexpr int kBins = 5000;      ///< up to 50 px; larger residuals fall in the last bin
  long long pixels = 0;                   ///< region pixels with a truth disparity
  long long labelled = 0;                 ///< of them, those with a facade label
  /// Of the unlabelled ones: without a disparity in the segmentation's input (the matcher found none), with one but
  /// outside the building mask (the classifier and the mid level), and the rest, in the mask without a plane. Counted
  /// only by frames added with their disparity and mask (hasBreakdown()).
  long long unlabelled_without_disparity = 0;
  long long unlabelled_outside_mask = 0;
  long long unlabelled_in_mask = 0;
  std::vector<long long> histogram = std::vector<long long>(kBins, 0);

  /// \brief Every unlabelled pixel has its cause counted (no frame with unlabelled pixels came without its
  /// disparity and mask).
  bool hasBreakdown() const
  {
    return labelled + unlabelled_without_disparity + unlabelled_outside_mask + unlabelled_in_mask == pixels;
  }

  /// \brief Adds a frame: \p truth_px CV_32FC1 (NaN = no truth), \p region CV_8UC1 (non-zero = scored),
  /// \p labels CV_16UC1 (0 none, k = planes[k - 1]); with \p disparity_px (CV_32FC1, NaN or <= 0 invalid) and
  /// \p building_mask (CV_8UC1, non-zero = building) the unlabelled pixels are counted by cause. facade::InputError
  /// on a type or size mismatch or a label without a plane.
  void add(const cv::Mat& truth_px, const cv::Mat& region, const cv::Mat& labels, const std::vector<Plane>& planes,
           const cv::Mat& disparity_px = cv::Mat(), const cv::Mat& building_mask = cv::Mat());
  TruthDisparityResiduals& operator+=(const TruthDisparityResiduals& other);

  double labelledShare() const;  ///< labelled / pixels; NaN without pixels
  /// \brief The q-quantile of the residuals of the labelled pixels (to the bin's upper edge, 0.01 px); NaN without
  /// labelled pixels.
  double quantilePx(double q) const;
};

/// \brief §5.3's ground-truth planes: for each truth facade, a plane fitted by RANSAC to its pixels with valid
/// disparity (threshold \p inlier_px of disparity, then least squares on the inliers). Facades with fewer than 3
/// valid pixels get no plane. Seeded, so the same input gives the same planes.
std::map<int, Plane> fitTruthPlanes(const cv::Mat& disparity_px, const cv::Mat& truth_ids, double inlier_px = 0.5,
                                    unsigned seed = 1);

}  // namespace facade
