#pragma once
// The refit of PlaneCandidateExtractor (private to libfacade; docs/plane_candidates.md, "Refit"): the passes that
// fit every candidate to the pixels it explains and follow its local-mean gate and the priority, the split of a
// candidate that is two planes, the merge of candidates that are one, their schedule after the RANSAC rounds, and
// the final support and fit on the full lattice. The candidates live in a CandidateSet; the per-pixel work is the
// support pass (candidate_support.h); the geometry of split, merge and strips is candidate_geometry.h's.

#include <cstddef>
#include <optional>
#include <vector>

#include <pcl/types.h>

#include "candidate_set.h"
#include "candidate_support.h"
#include "facade/calibration.h"
#include "facade/plane_candidates.h"
#include "facade/plane_fit.h"

namespace facade::detail {

class Refitter
{
public:
  using Options = PlaneCandidateExtractor::Options;

  /// \p coarse_buffers, \p full_buffers: the per-pixel arrays of the passes on the coarse and the full lattice,
  /// kept by the caller from one frame to the next (one set for both would be resized, and so filled, twice a
  /// frame). \p coarse is the lattice of the passes, \p lattice the full one.
  Refitter(const Options& options, const Lattice& coarse, const Lattice& lattice, PassBuffers& coarse_buffers,
           PassBuffers& full_buffers);

  /// After a RANSAC round added candidates: every gate back to the inlier threshold and the priority to
  /// extraction order (candidates that gained neighbours are judged again with them), then the passes.
  void refit(CandidateSet& set);

  /// After the last round, the schedule in one place: split the candidates that are two planes, merge those that
  /// are one, passes after each change; merge what a split of stray pixels left as two halves of one plane; with
  /// resplit, split once more (only near-vertical candidates when \p calibration is given and the tilt bound is
  /// below 90°), passes, merge, passes. Without the refit, nothing.
  void settle(CandidateSet& set, const std::optional<StereoCalibration>& calibration);

  /// The support of every candidate on the coarse lattice (frame lattice indices), for the next round's sampling.
  void coarseSupport(const CandidateSet& set, std::vector<pcl::Indices>& support);

  /// The final support of every candidate on the full lattice, and its fit without its crossing strips
  /// (fitOutsideStrips); the pixels left out of each fit go to \p left_out.
  std::vector<PlaneFit> finalFits(const CandidateSet& set, std::vector<pcl::Indices>& support,
                                  std::vector<pcl::Indices>& left_out);

  /// options.refit.iterations passes from the current gates and priority: each fits every plane to the pixels it
  /// explains, then follows its gate and the priority. Leaves each candidate's fit current.
  void passes(CandidateSet& set);

  /// Splits candidates whose support is two planes (docs/plane_candidates.md, "Split"), after a pass. With
  /// \p vertical_in, only those whose metric plane is within options.split.resplit_max_tilt_deg of vertical. Returns
  /// whether any split; the split halves' fits are current, so a merge may follow before the passes.
  bool splitCompound(CandidateSet& set, const std::optional<StereoCalibration>& vertical_in = std::nullopt);

  /// Merges candidates that are one plane ("Merge"), after a pass or a split. Returns whether any merged.
  bool mergeCoplanar(CandidateSet& set);

private:
  std::vector<PlaneFit> fitOutsideStrips(const CandidateSet& set, std::vector<PlaneFit> full,
                                         std::vector<pcl::Indices>& left_out) const;
  /// Whether the last pass on the coarse lattice left the candidates' fits and owners (a split or merge decides on
  /// them); false without the refit, which runs no pass.
  bool afterPass(const CandidateSet& set) const;

  const Options& options_;
  double threshold_;
  const Lattice& coarse_;
  const Lattice& lattice_;
  PassBuffers& coarse_buffers_;
  PassBuffers& full_buffers_;
  std::vector<GateEstimate> gates_;  ///< passes()' scratch
};

}  // namespace facade::detail
