#pragma once
// GraphCutMrf's energy (private to libfacade): the grid, its active sites, the data, edge and label costs, their
// checks, and E of a labelling in doubles. The quantiser (mrf_quantiser.h) and the expansion graph
// (mrf_expansion.h) read it; only GraphCutMrf writes it.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "facade/graph_cut_mrf.h"

namespace facade::detail {

/// The four neighbours of a site, numbered as GridMaxFlow numbers its grid arcs.
enum Towards : int
{
  kToRight = 0,
  kToDown = 1,
  kToLeft = 2,
  kToUp = 3
};

constexpr unsigned bit(Towards d)
{
  return 1u << d;
}

/// Throws InputError("GraphCutMrf::<where>: <what>").
[[noreturn]] void failMrf(const std::string& where, const std::string& what);
/// "[0, end)".
std::string indexRange(int end);
/// A finite cost (and >= 0 when \p non_negative), else InputError naming \p where.
void checkCost(const char* where, double cost, bool non_negative);
/// checkCost() on each of \p costs, the loop free of the message's strings.
void checkCosts(const char* where, const std::vector<double>& costs, bool non_negative);

struct MrfProblem
{
  /// All costs 0, every site active, no initial labels, in the buffers this one already holds.
  void reset(int width_, int height_, int labels_);

  int width = 0, height = 0, label_count = 0, sites = 0;
  std::vector<std::uint8_t> active;  // 1: the site takes part
  // D_s(l) at l·N + s: label-major, so that an expansion reads D(α) and D(l_s) in near-sequential runs rather than
  // two scattered entries of every site's L.
  std::vector<double> data;
  // Some label's costs were handed out to be written in place (GraphCutMrf::dataCosts), which may happen at any
  // time until reset(): costSpread() checks every cost. Every other way in checks each cost as it comes.
  bool unchecked_costs = false;
  double uniform_weight = 0.0;
  bool per_edge = false;
  std::vector<double> horizontal, vertical;  // when per_edge
  std::vector<double> label_costs;
  std::vector<int> initial;              // empty: start from the cheapest data costs
  std::vector<int> active_sites;         // the active sites in row order, kept by indexActive()
  std::vector<std::uint8_t> neighbours;  // per active site, bit(d): its neighbour towards d is active

  bool isActive(int site) const { return active[site] != 0; }
  double& dataCost(int site, int label) { return data[static_cast<std::size_t>(label) * sites + site]; }
  double dataCost(int site, int label) const { return data[static_cast<std::size_t>(label) * sites + site]; }

  void checkLabel(const char* where, int label) const;
  /// Initial labels in 0..L-1 on every site of \p mask (the values elsewhere are not used).
  void checkInitial(const std::string& where, const std::vector<int>& start,
                    const std::vector<std::uint8_t>& mask) const;
  /// -1 exactly on the inactive sites, 0..L-1 on the others.
  void checkLabelling(const std::string& where, const std::vector<int>& l) const;

  /// Lists the active sites and their active neighbours: every pass over the grid after this reads only these.
  void indexActive();

  /// The lowest label among the cheapest.
  int cheapestLabel(int site) const;
  /// initial on the active sites, or each one's cheapest label; -1 on the others.
  void startingLabels(std::vector<int>& start) const;

  /// Σ over the active sites of max_l D_s(l) - min_l D_s(l). Once costs were written in place it checks them too:
  /// InputError naming the first non-finite one on an active site. After it returns, every active cost is finite.
  double costSpread() const;

  /// Calls visit(t, d) for each neighbour t of site \p s towards d among \p around's bits; d is a constant at each
  /// call, so the weights' lookups fold to one load.
  template <class Visit>
  void forEachNeighbour(int s, unsigned around, Visit&& visit) const
  {
    if ((around & bit(kToRight)) != 0)
      visit(s + 1, kToRight);
    if ((around & bit(kToDown)) != 0)
      visit(s + width, kToDown);
    if ((around & bit(kToLeft)) != 0)
      visit(s - 1, kToLeft);
    if ((around & bit(kToUp)) != 0)
      visit(s - width, kToUp);
  }

  /// w of the edge from site \p s towards \p d; the neighbour must exist.
  double weight(int s, Towards d) const { return per_edge ? edgeEntry(horizontal, vertical, s, d) : uniform_weight; }
  /// Edge (u, v)-(u+1, v) is h[v·(W-1) + u] = h[s - v], (u, v)-(u, v+1) is vert[s].
  template <class T>
  T edgeEntry(const std::vector<T>& h, const std::vector<T>& vert, int s, Towards d) const
  {
    switch (d) {
      case kToRight:
        return h[s - s / width];
      case kToDown:
        return vert[s];
      case kToLeft:
        return h[s - 1 - s / width];
      case kToUp:
        break;
    }
    return vert[s - width];
  }

  /// The three terms of E for \p l; \p used: a scratch buffer (no allocation once it has the labels' size).
  GraphCutMrf::EnergyTerms terms(const std::vector<int>& l, std::vector<std::uint8_t>& used) const;
  GraphCutMrf::EnergyTerms terms(const std::vector<int>& l) const;
  static double sum(const GraphCutMrf::EnergyTerms& e) { return e.data + e.smoothness + e.label; }
};

}  // namespace facade::detail
