#pragma once
/// \file graph_cut_mrf.h
/// \brief A 4-connected grid MRF with Potts smoothness, solved by graph cuts: one s-t min cut for two labels,
/// alpha-expansion (Boykov, Veksler, Zabih 2001) for more, with per-label costs (Delong et al. 2012) (§4.4).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace facade {

namespace detail {
struct GraphCutMrfAccess;
}  // namespace detail

/// \brief Energy on a W×H grid, sites s = v·W + u, 4-connected, over labels 0..L-1:
///
///   E(l) = Σ_s D_s(l_s) + Σ_{s~t} w_st·[l_s ≠ l_t] + Σ_{labels λ used} h_λ
///
/// with data costs D_s, non-negative Potts edge weights w_st (uniform or per edge) and non-negative label costs h_λ
/// (paid once if any active site takes λ). Sites outside the optional active mask are not part of the energy: they
/// keep label -1 and their edges are dropped. All costs are doubles; the max-flow runs on int64 capacities, the costs
/// quantised with one scale per solve chosen so that no sum can overflow (integer costs below 2^20 are exact). The
/// cuts run on this project's Boykov-Kolmogorov max-flow over flat arrays (its buffers reused between cuts), tested
/// against Boost.Graph's on random problems.
/// A move is kept only when it lowers the exact (double) energy, so the energy never rises.
///
/// Usage (the API is as small as gco's):
/// \code
/// facade::GraphCutMrf mrf(width, height, labels);
/// for (int s = 0; s < width * height; ++s)
///   for (int l = 0; l < labels; ++l) mrf.setDataCost(s, l, cost(s, l));
/// mrf.setSmoothness(2.0);
/// const facade::GraphCutMrf::Summary summary = mrf.solve();
/// const std::vector<int>& labelling = mrf.labels();
/// \endcode
class GraphCutMrf
{
public:
  /// \brief What solve() did.
  struct Summary
  {
    double energy = 0.0;           ///< E of the final labelling
    double initial_energy = 0.0;   ///< E of the labelling solve() started from
    int cycles = 0;                ///< expansion cycles over all labels (1 for the binary cut)
    int moves = 0;                 ///< expansion moves that lowered the energy
    bool converged = false;        ///< a whole cycle lowered nothing (always true for the binary cut)
    std::vector<double> energies;  ///< E after each expansion tried, in order (one entry for the binary cut)
  };

  /// Throws facade::InputError for width, height < 1 or labels < 2.
  GraphCutMrf(int width, int height, int labels);
  ~GraphCutMrf();
  GraphCutMrf(GraphCutMrf&&) noexcept;
  GraphCutMrf& operator=(GraphCutMrf&&) noexcept;

  /// \brief Starts over as GraphCutMrf(width, height, labels) would (all costs 0, every site active, no initial
  /// labels), keeping the memory of the buffers this one holds. Solving frame after frame
  /// with one GraphCutMrf spares each frame the allocation of its graph, whose fresh pages cost as much as a cut.
  void reset(int width, int height, int labels);

  int width() const;
  int height() const;
  int labelCount() const;
  int siteCount() const;  ///< W·H, active or not

  /// \brief Sites with mask[s] != 0 take part; the others keep label -1. Size W·H; empty = all sites (the default).
  void setActiveMask(const std::vector<std::uint8_t>& mask);

  /// \brief D_s(label). All data costs start at 0. Finite values only (facade::InputError otherwise).
  void setDataCost(int site, int label, double cost);
  /// \brief All data costs at once, site-major: costs[s·L + l]. Size W·H·L.
  void setDataCosts(const std::vector<double>& costs);
  /// \brief The data costs of \p label at every site: costs[s] = D_s(label). Size W·H. Filling one label at a time
  /// needs no W·H·L array on the caller's side.
  void setDataCosts(int label, const std::vector<double>& costs);
  /// \brief One label's data costs in the MRF's own array, to be written without a copy: D_s(label) at [s],
  /// s = v·W + u, and row(v) the W costs of row v. Unchecked as written (the hot loops that fill it stay plain
  /// stores); solve() checks them. Valid until reset() or the MRF's end.
  class LabelCosts
  {
  public:
    double& operator[](std::size_t site) const { return costs_[site]; }
    double* row(int v) const { return costs_ + static_cast<std::size_t>(v) * static_cast<std::size_t>(width_); }
    int width() const { return width_; }
    int height() const { return height_; }
    std::size_t size() const { return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_); }

  private:
    friend class GraphCutMrf;
    LabelCosts(double* costs, int width, int height) : costs_(costs), width_(width), height_(height) {}
    double* costs_;
    int width_, height_;
  };

  /// \brief \p label's costs to write in place (facade::InputError for a label out of range). solve() checks
  /// every cost from then on (facade::InputError for a non-finite one on an active site); labels() before solve()
  /// reads them as written.
  LabelCosts dataCosts(int label);

  /// \brief Uniform Potts weight w on every edge (the default is 0).
  void setSmoothness(double weight);
  /// \brief Per-edge Potts weights: horizontal[v·(W-1) + u] joins (u, v)-(u+1, v), vertical[v·W + u] joins
  /// (u, v)-(u, v+1). Sizes (W-1)·H and W·(H-1); weights >= 0.
  void setEdgeWeights(const std::vector<double>& horizontal, const std::vector<double>& vertical);

  /// \brief h_label >= 0, paid once when any active site takes the label (default 0).
  void setLabelCost(int label, double cost);

  /// \brief The labelling solve() starts from (size W·H, labels in 0..L-1 on active sites). Without one, solve()
  /// starts from each site's cheapest data cost.
  void setInitialLabels(const std::vector<int>& labels);

  /// \brief Two labels: one exact min cut. More: alpha-expansion in label order, cycle after cycle, until a cycle
  /// lowers nothing or max_cycles is reached (max_cycles >= 1).
  Summary solve(int max_cycles = 100);

  /// \brief The current labelling (after solve(), or the initial one): W·H entries, -1 on inactive sites.
  const std::vector<int>& labels() const;

  /// \brief E of the current labelling, and of any labelling of the grid (-1 exactly on the inactive sites).
  double energy() const;
  double energy(const std::vector<int>& labels) const;
  /// \brief The three terms of E for \p labels.
  struct EnergyTerms
  {
    double data = 0.0, smoothness = 0.0, label = 0.0;
  };
  EnergyTerms energyTerms(const std::vector<int>& labels) const;

private:
  friend struct detail::GraphCutMrfAccess;  // a test's reference max-flow (src/max_flow_solver.h)
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace facade
