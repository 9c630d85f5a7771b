#pragma once
/// \file facade_labeler.h
/// \brief The paper's two-layer MRF (§4.3-4.4): the mid-level Ising energy of Eq. 18 (building or not) and the
/// high-level energy of Eqs. 19-20 (which candidate plane, or none), solved in that order with GraphCutMrf.

#include <memory>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/graph_cut_mrf.h"
#include "facade/plane.h"
#include "facade/plane_fit.h"

namespace facade {

/// \brief The mid-level result: the building mask and how the cut went.
struct BuildingLabels
{
  cv::Mat mask;         ///< CV_8UC1, 255 = building (x_s = 1, b_s = 1), 0 = background
  double energy = 0.0;  ///< E of Eq. 18 for the mask, Ising constant included (-γ_m per edge)
  GraphCutMrf::Summary summary;
  double ms = 0.0;
};

/// \brief The high-level result: a plane label per pixel, and the planes the labels refer to.
struct FacadeLabels
{
  cv::Mat labels;             ///< CV_16UC1, 0 = no plane, k = planes[k - 1]
  std::vector<Plane> planes;  ///< the candidate planes (refitted to their labelled pixels when Options ask)
  std::vector<int> pixels;    ///< pixels labelled k, at index k - 1
  /// The least-squares sums of label k's pixels with a valid disparity within Options::refit_inlier_px of
  /// planes[k - 1], at index k - 1: what a caller fits, merges or scores the facades with, without another pass
  std::vector<PlaneFit> fits;
  double energy = 0.0;           ///< E of Eq. 20 for the final labels and planes (δ(y_s ≠ y_t) as Potts)
  GraphCutMrf::Summary summary;  ///< of the last labelling
  int labellings = 0;            ///< high-level solves
  double ms = 0.0;
};

/// \brief Throws facade::InputError unless \p probability is a non-empty CV_32FC1 map with every value in [0, 1]
/// (the first pixel outside named).
void checkProbabilityMap(const cv::Mat& probability);

/// \brief Mid- and high-level labelling of one frame.
///
/// Mid level (Eq. 18): E = Σ_s [(1 - b_s) p(s) + b_s (1 - p(s))] - γ_m Σ_{s~t} x_s x_t, one exact min cut (the
/// Ising term is a Potts weight 2γ_m per cut edge plus a constant).
///
/// High level (Eqs. 19-20): labels 0..m, E_p(s) = |a'_p u + b'_p v + c'_p - D(s)| / D_max, E_0(s) = b_s, data cost
/// exp(χ_D E), i.e. the constant exp(0) = 1 for every label where the disparity is invalid, and γ_h per neighbour
/// pair with y_s ≠ y_t (the standard Potts reading of Eq. 20). Alpha-expansion.
///
/// \code
/// facade::FacadeLabeler labeler(facade::FacadeLabeler::Options::defaults());
/// const facade::BuildingLabels building = labeler.labelBuilding(probability);  // CV_32F in [0, 1]
/// const facade::FacadeLabels facades = labeler.labelFacades(disparity_px, building.mask, candidate_planes);
/// \endcode
class FacadeLabeler
{
public:
  struct Options
  {
    double gamma_mid = 10.0;  ///< γ_m of Eq. 18 (paper: 10)
    double gamma_high = 1.0;  ///< γ_h of Eq. 20 (paper: 1)
    /// With a width here, γ_m and γ_h are those of a frame this wide and scale with the frame's width: a region of a
    /// frame twice as wide has four times the pixels (data terms) but twice the border (Potts terms), so the same
    /// scene keeps the same labels at any resolution. 0: γ as given, whatever the width (paper).
    int smoothness_reference_width_px = 0;
    /// \brief γ_m and γ_h for a frame \p width_px wide.
    double gammaMid(int width_px) const { return gamma_mid * widthFactor(width_px); }
    double gammaHigh(int width_px) const { return gamma_high * widthFactor(width_px); }
    double widthFactor(int width_px) const
    {
      return smoothness_reference_width_px > 0 ? static_cast<double>(width_px) / smoothness_reference_width_px : 1.0;
    }
    /// D_max of Eq. 19 is this quantile of the frame's valid disparities: 1 = the maximum (paper).
    double max_disparity_quantile = 1.0;
    /// Background pixels (b_s = 0) take label 0: §4.3's "only building pixels are assigned planes". The paper's
    /// Eq. 20 lets them take a plane for the price exp(E_p) - exp(0).
    bool planes_on_building_only = false;
    /// Building pixels without a valid disparity are labelled after the high-level MRF instead of inside it:
    /// every label costs the same on them (Eqs. 19-20's constant), so only the smoothness decides them, and in
    /// the max-flow of every expansion their regions cost the most (docs/benchmarks.md). Each 4-connected region
    /// of them starts from the label most frequent across its border, then the same energy is minimised over each
    /// region alone (its own MRF: the regions do not touch), every other pixel fixed at its label and only the
    /// region's border labels offered (any other can only lengthen its borders); two border labels take one exact
    /// cut. A block of the same minimisation, taken after the rest rather than with it.
    /// Needs planes_on_building_only. Paper: off.
    bool fill_invalid_regions = false;
    /// With fill_invalid_regions: only a hole inside a facade inherits its label. A region of building pixels
    /// without a disparity takes plane k when it does not touch the frame's border and at least hole_border_share
    /// of the edges across its border lead to pixels labelled k; every other region (the matcher's border band, the
    /// sky above a roof line, an occlusion beside a facade) gets no plane: the classifier called it building, but
    /// nothing measured says which plane it lies on, or that it lies on one.
    bool enclosed_holes_only = false;
    double hole_border_share = 0.9;
    /// E_p of Eq. 19 is |a'u + b'v + c' - D| divided by this (pixels of disparity) instead of D_max, so that a
    /// pixel this far from every plane costs as much on a plane as off one (b_s = 1 gives E_0 = 1): the pixels no
    /// candidate explains (a tree crown, SGBM's noise) get no plane. 0: D_max (paper).
    double plane_residual_scale_px = 0.0;
    /// Label, then refit each plane by least squares to its labelled pixels with valid disparity within
    /// refit_inlier_px of it; repeat with the refitted planes, up to this many label-and-refit rounds (fewer once
    /// the planes stop moving). The planes returned are then fitted to the labels returned. 0: one labelling with
    /// the candidates as given (paper).
    int refit_iterations = 0;
    double refit_inlier_px = 0.5;
    /// Alpha-expansion cycles of a labelling that a refit and another labelling follow (0: as many as
    /// max_cycles allows). The next labelling starts from its labels and the last one runs to convergence, so the
    /// labels returned are converged either way; a labelling that is not converged and whose refit moves no plane
    /// is followed by one more.
    int cycles_before_refit = 0;
    /// After a refit, the next labelling offers only the planes the last one used: the re-estimation step of PEARL
    /// (Isack, Boykov 2012), which drops the models that explain no data. The planes dropped stay in
    /// FacadeLabels::planes, with no pixels.
    bool drop_unused_planes = false;
    /// h of every plane label (GraphCutMrf label cost): a plane must explain enough pixels to be worth keeping.
    double plane_label_cost = 0.0;
    int max_cycles = 100;  ///< alpha-expansion cycles per labelling

    /// \brief Throws facade::InputError naming the first bad field.
    void validate() const;

    /// \brief Eqs. 18-20 literally: γ_m = 10, γ_h = 1, D_max = the frame's maximum, planes unrefitted.
    static Options paper();
    /// \brief This project's measured settings (docs/facade_labeling.md lists each difference from paper()).
    static Options defaults();
  };

  /// A labeler owns a workspace: the buffers one call leaves to the next (the two MRFs with their graphs and data
  /// costs, the per-call arrays). A robot labels frame after frame of one size, and fresh buffers would cost it page
  /// faults worth a cut on every frame. The labelling calls are therefore not const: one labeler per thread. A copy
  /// has the options and a workspace of its own (empty until its first call).
  FacadeLabeler();
  explicit FacadeLabeler(const Options& options);
  ~FacadeLabeler();
  FacadeLabeler(const FacadeLabeler& other);
  FacadeLabeler& operator=(const FacadeLabeler& other);
  FacadeLabeler(FacadeLabeler&&) noexcept;
  FacadeLabeler& operator=(FacadeLabeler&&) noexcept;

  const Options& options() const { return options_; }
  void setOptions(const Options& options) { options_ = options; }

  /// \brief The mid-level mask from P(building), CV_32FC1 in [0, 1] (facade::InputError otherwise: wrong type,
  /// channels, NaN or values outside [0, 1]).
  BuildingLabels labelBuilding(const cv::Mat& probability);
  /// \brief The same energy (Eq. 18) minimised over the pixels where \p active (CV_8UC1, non-zero) is set, every
  /// other pixel fixed at its value in \p mask (CV_8UC1, non-zero = building; all three of one size): one exact cut
  /// over the active pixels, their edges to fixed pixels as data terms. Returns the mask with the active pixels
  /// relabelled; its energy is that of the whole frame.
  BuildingLabels relabelBuilding(const cv::Mat& probability, const cv::Mat& mask, const cv::Mat& active);

  /// \brief The high-level labels from a CV_32F disparity map (pixels, NaN invalid), the building mask
  /// (CV_8UC1, non-zero = building, same size) and the candidate planes. No planes, no building pixels or no valid
  /// disparity give a valid result (labels where the energy puts them; all 0 without planes).
  FacadeLabels labelFacades(const cv::Mat& disparity_px, const cv::Mat& building_mask,
                            const std::vector<Plane>& planes);

private:
  struct Workspace;
  Workspace& workspace();  ///< this labeler's (a fresh one after a move)
  Options options_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace facade
