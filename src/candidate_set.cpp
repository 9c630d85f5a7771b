#include "candidate_set.h"

#include <algorithm>
#include <numeric>
#include <utility>

namespace facade::detail {

void CandidateSet::append(const std::vector<Plane>& planes, const std::vector<pcl::Indices>& consensus, double gate)
{
  for (std::size_t i = 0; i < planes.size(); ++i) {
    Candidate candidate;
    candidate.plane = planes[i];
    candidate.consensus = consensus[i];
    candidate.gate = gate;
    order_.push_back(candidates_.size());
    candidates_.push_back(std::move(candidate));
  }
  fits_current_ = false;
}

void CandidateSet::resetPriority(double gate)
{
  for (Candidate& candidate : candidates_)
    candidate.gate = gate;
  order_.resize(candidates_.size());
  std::iota(order_.begin(), order_.end(), std::size_t{0});
}

void CandidateSet::sortByGate()
{
  std::stable_sort(order_.begin(), order_.end(),
                   [&](std::size_t a, std::size_t b) { return candidates_[a].gate < candidates_[b].gate; });
}

std::size_t CandidateSet::split(std::size_t k, const Plane& first, const PlaneFit& first_fit, pcl::Indices kept,
                                const Plane& second, const PlaneFit& second_fit, pcl::Indices moved, double gate)
{
  const std::size_t added = candidates_.size();
  Candidate half;
  half.plane = second;
  half.fit = second_fit;
  half.consensus = std::move(moved);
  half.gate = gate;
  half.sibling = static_cast<int>(k);
  Candidate& whole = candidates_[k];
  whole.plane = first;
  whole.fit = first_fit;
  whole.consensus = std::move(kept);
  whole.gate = gate;
  whole.sibling = static_cast<int>(added);
  candidates_.push_back(std::move(half));
  order_.push_back(added);
  return added;
}

void CandidateSet::merge(std::size_t a, std::size_t b)
{
  Candidate& into = candidates_[a];
  const Candidate& from = candidates_[b];
  // The union's gate is that of the part with more pixels, whose local-mean spread it mostly is.
  if (from.fit.count() > into.fit.count())
    into.gate = from.gate;
  into.fit.merge(from.fit);
  into.fit.solve(into.plane);
  into.consensus.insert(into.consensus.end(), from.consensus.begin(), from.consensus.end());
  std::sort(into.consensus.begin(), into.consensus.end());
  fits_current_ = false;
}

void CandidateSet::compact(const std::vector<bool>& alive)
{
  const std::size_t n = candidates_.size();
  std::vector<int> moved_to(n, -1);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (alive[k]) {
      if (kept != k)
        candidates_[kept] = std::move(candidates_[k]);
      moved_to[k] = static_cast<int>(kept++);
    }
  candidates_.resize(kept);
  for (Candidate& candidate : candidates_)
    if (candidate.sibling >= 0)
      candidate.sibling = moved_to[static_cast<std::size_t>(candidate.sibling)];
  std::vector<std::size_t> order;
  for (const std::size_t k : order_)
    if (alive[k])
      order.push_back(static_cast<std::size_t>(moved_to[k]));
  order_ = std::move(order);
}

std::vector<Plane> CandidateSet::planes() const
{
  return field(&Candidate::plane);
}

std::vector<double> CandidateSet::gates() const
{
  return field(&Candidate::gate);
}

std::vector<int> CandidateSet::siblings() const
{
  return field(&Candidate::sibling);
}

}  // namespace facade::detail
