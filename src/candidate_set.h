#pragma once
// The candidates while PlaneCandidateExtractor refits them (private to libfacade): one record per candidate and
// the priority order of the support pass, changed only through append, split, merge and compact, which keep every
// index (siblings, order) consistent. Refitter (candidate_refit.h) runs the passes on it.

#include <cstddef>
#include <vector>

#include <pcl/types.h>

#include "facade/plane.h"
#include "facade/plane_fit.h"

namespace facade::detail {

/// One candidate during the refit.
struct Candidate
{
  Plane plane;
  pcl::Indices consensus;  ///< RANSAC's consensus samples (frame lattice indices), sorted
  double gate = 0.0;       ///< the local-mean gate of its support (px)
  int sibling = -1;        ///< the other half of the split it came from, -1: none
  PlaneFit fit;            ///< the fit of its pixels in the last pass (valid while CandidateSet::fitsCurrent())
};

class CandidateSet
{
public:
  std::size_t size() const { return candidates_.size(); }
  bool empty() const { return candidates_.empty(); }
  Candidate& operator[](std::size_t k) { return candidates_[k]; }
  const Candidate& operator[](std::size_t k) const { return candidates_[k]; }
  /// The support pass's priority: candidates in the order they take pixels.
  const std::vector<std::size_t>& order() const { return order_; }

  /// New candidates at the end, after every other in priority, with \p gate.
  void append(const std::vector<Plane>& planes, const std::vector<pcl::Indices>& consensus, double gate);

  /// Every gate back to \p gate and the priority back to extraction order, as before any pass.
  void resetPriority(double gate);
  /// Priority by gate, tightest first; ties keep their order.
  void sortByGate();

  /// Candidate \p k becomes two: it keeps \p first (its fit \p first_fit, the consensus samples \p kept), and a new
  /// candidate at the end takes \p second (\p second_fit, \p moved), last in priority. The two are siblings with
  /// gate \p gate each. Returns the new candidate's index.
  std::size_t split(std::size_t k, const Plane& first, const PlaneFit& first_fit, pcl::Indices kept,
                    const Plane& second, const PlaneFit& second_fit, pcl::Indices moved, double gate);

  /// Candidate \p b joins \p a: a's fit takes b's pixels and its plane is the fit of the union, the consensus sets
  /// join (sorted), and a takes b's gate when b has more pixels. \p b is left for compact() to drop; the fits are
  /// no longer a pass's.
  void merge(std::size_t a, std::size_t b);
  /// Drops the candidates with !alive[k]; the others move down keeping their records and priority. A sibling
  /// whose other half was dropped is a plain candidate again.
  void compact(const std::vector<bool>& alive);

  /// Whether every candidate's fit is that of the last pass (the pass's owners in its buffers), which split and
  /// merge decide on.
  bool fitsCurrent() const { return fits_current_; }
  void setFitsCurrent(bool current) { fits_current_ = current; }

  /// The records' fields as the support pass takes them (fitSupport, candidate_support.h).
  std::vector<Plane> planes() const;
  std::vector<double> gates() const;
  std::vector<int> siblings() const;

private:
  /// One field of every record, in candidate order.
  template <class T>
  std::vector<T> field(T Candidate::*member) const
  {
    std::vector<T> out;
    out.reserve(candidates_.size());
    for (const Candidate& candidate : candidates_)
      out.push_back(candidate.*member);
    return out;
  }

  std::vector<Candidate> candidates_;
  std::vector<std::size_t> order_;
  bool fits_current_ = false;
};

}  // namespace facade::detail
