#include "mrf_problem.h"

#include <algorithm>
#include <cmath>

#include "facade/errors.h"

namespace facade::detail {

void failMrf(const std::string& where, const std::string& what)
{
  throw InputError("GraphCutMrf::" + where + ": " + what);
}

std::string indexRange(int end)
{
  return "[0, " + std::to_string(end) + ")";
}

void checkCost(const char* where, double cost, bool non_negative)
{
  if (!std::isfinite(cost))
    failMrf(where, "cost " + std::to_string(cost) + " is not finite");
  if (non_negative && cost < 0.0)
    failMrf(where, "cost " + std::to_string(cost) + " is negative");
}

void checkCosts(const char* where, const std::vector<double>& costs, bool non_negative)
{
  for (const double c : costs)
    if (!std::isfinite(c) || (non_negative && c < 0.0))
      checkCost(where, c, non_negative);
}

void MrfProblem::reset(int width_, int height_, int labels_)
{
  width = width_;
  height = height_;
  label_count = labels_;
  sites = width_ * height_;
  active.assign(static_cast<std::size_t>(sites), 1);
  data.assign(static_cast<std::size_t>(sites) * labels_, 0.0);
  unchecked_costs = false;
  uniform_weight = 0.0;
  per_edge = false;
  horizontal.clear();
  vertical.clear();
  label_costs.assign(static_cast<std::size_t>(labels_), 0.0);
  initial.clear();
  indexActive();
}

void MrfProblem::checkLabel(const char* where, int label) const
{
  if (label < 0 || label >= label_count)
    failMrf(where, "label " + std::to_string(label) + " is out of range " + indexRange(label_count));
}

void MrfProblem::checkInitial(const std::string& where, const std::vector<int>& start,
                              const std::vector<std::uint8_t>& mask) const
{
  for (int s = 0; s < sites; ++s) {
    if (start[s] < -1 || start[s] >= label_count)
      failMrf(where, "initial label " + std::to_string(start[s]) + " of site " + std::to_string(s) +
                         " is out of range " + indexRange(label_count) + " (or -1 on an inactive site)");
    if (mask[s] != 0 && start[s] < 0)
      failMrf(where, "site " + std::to_string(s) + " is active but its initial label is -1");
  }
}

void MrfProblem::checkLabelling(const std::string& where, const std::vector<int>& l) const
{
  if (static_cast<int>(l.size()) != sites)
    failMrf(where,
            "the labelling has " + std::to_string(l.size()) + " entries, expected W·H = " + std::to_string(sites));
  for (int s = 0; s < sites; ++s) {
    if (!isActive(s) && l[s] != -1)
      failMrf(where, "site " + std::to_string(s) + " is inactive but labelled " + std::to_string(l[s]));
    if (isActive(s) && (l[s] < 0 || l[s] >= label_count))
      failMrf(where, "label " + std::to_string(l[s]) + " of site " + std::to_string(s) + " is out of range " +
                         indexRange(label_count));
  }
}

void MrfProblem::indexActive()
{
  active_sites.clear();
  neighbours.assign(static_cast<std::size_t>(sites), 0);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const int s = v * width + u;
      if (!isActive(s))
        continue;
      active_sites.push_back(s);
      neighbours[s] = static_cast<std::uint8_t>((u + 1 < width && isActive(s + 1) ? bit(kToRight) : 0u) |
                                                (v + 1 < height && isActive(s + width) ? bit(kToDown) : 0u) |
                                                (u > 0 && isActive(s - 1) ? bit(kToLeft) : 0u) |
                                                (v > 0 && isActive(s - width) ? bit(kToUp) : 0u));
    }
}

int MrfProblem::cheapestLabel(int site) const
{
  int best = 0;
  for (int l = 1; l < label_count; ++l)
    if (dataCost(site, l) < dataCost(site, best))
      best = l;
  return best;
}

void MrfProblem::startingLabels(std::vector<int>& start) const
{
  start.assign(static_cast<std::size_t>(sites), -1);
  for (const int s : active_sites)
    start[s] = initial.empty() ? cheapestLabel(s) : initial[s];
}

double MrfProblem::costSpread() const
{
  double total = 0.0;
  double probe = 0.0;  // Σ (c - c): 0 unless some cost is not finite
  for (const int s : active_sites) {
    double lowest = dataCost(s, 0), highest = lowest;
    probe += lowest - lowest;
    for (int l = 1; l < label_count; ++l) {
      const double c = dataCost(s, l);
      probe += c - c;
      lowest = std::min(lowest, c);
      highest = std::max(highest, c);
    }
    total += highest - lowest;
  }
  if (unchecked_costs && probe != 0.0)
    for (const int s : active_sites)
      for (int l = 0; l < label_count; ++l)
        if (!std::isfinite(dataCost(s, l)))
          failMrf("solve", "data cost " + std::to_string(dataCost(s, l)) + " of label " + std::to_string(l) +
                               " at site " + std::to_string(s) + " is not finite");
  return total;
}

GraphCutMrf::EnergyTerms MrfProblem::terms(const std::vector<int>& l, std::vector<std::uint8_t>& used) const
{
  GraphCutMrf::EnergyTerms e;
  used.assign(static_cast<std::size_t>(label_count), 0);
  for (const int s : active_sites) {
    e.data += dataCost(s, l[s]);
    used[l[s]] = 1;
    const unsigned around = neighbours[s];
    if ((around & bit(kToRight)) != 0 && l[s + 1] != l[s])
      e.smoothness += weight(s, kToRight);
    if ((around & bit(kToDown)) != 0 && l[s + width] != l[s])
      e.smoothness += weight(s, kToDown);
  }
  for (int label = 0; label < label_count; ++label)
    if (used[label])
      e.label += label_costs[label];
  return e;
}

GraphCutMrf::EnergyTerms MrfProblem::terms(const std::vector<int>& l) const
{
  std::vector<std::uint8_t> used;
  return terms(l, used);
}

}  // namespace facade::detail
