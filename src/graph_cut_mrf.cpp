#include "facade/graph_cut_mrf.h"

#include <algorithm>
#include <string>
#include <utility>

#include "facade/errors.h"
#include "grid_max_flow.h"
#include "max_flow_solver.h"
#include "mrf_expansion.h"
#include "mrf_problem.h"
#include "mrf_quantiser.h"

namespace facade {

using detail::checkCost;
using detail::checkCosts;
using detail::failMrf;
using detail::indexRange;

/// The energy (detail::MrfProblem), its quantisation for one solve (detail::MrfQuantiser), the expansion graph
/// (detail::ExpansionGraph) on the max-flow, and the solve loops over them.
struct GraphCutMrf::Impl
{
  Impl(int width, int height, int labels) { reset(width, height, labels); }

  /// The energy of a new GraphCutMrf in the buffers this one already holds; the max-flow choice stays.
  void reset(int width, int height, int labels)
  {
    problem.reset(width, height, labels);
    current_labels.clear();
    solved = false;
    start_stale = true;
  }

  detail::MrfProblem problem;
  std::vector<std::uint8_t> next_active;  // setActiveMask()'s scratch
  detail::MrfQuantiser quantised;         // one solve's
  detail::ExpansionGraph expansion;
  detail::GridMaxFlow grid;
  std::shared_ptr<detail::MaxFlowSolver> solver;  // a test's max-flow instead of grid (max_flow_solver.h)

  // The current labelling: solve()'s result until the mask or the initial labels change; before that, the labelling
  // solve() would start from, recomputed on demand after the data costs change.
  mutable std::vector<int> current_labels;
  bool solved = false;
  mutable bool start_stale = true;

  std::vector<std::uint8_t> label_seen;  // energyOfMove()'s scratch
  std::vector<int> working, proposal;    // solve()'s labelling and solveBinary()'s cut, kept for their memory

  const std::vector<int>& current() const
  {
    if (!solved && start_stale) {
      problem.startingLabels(current_labels);
      start_stale = false;
    }
    return current_labels;
  }

  /// During a solve: no allocation.
  double energyOfMove(const std::vector<int>& l) { return detail::MrfProblem::sum(problem.terms(l, label_seen)); }

  void prepareCuts()
  {
    quantised.choose(problem);
    if (solver)
      expansion.prepare(problem, *solver);
    else
      expansion.prepare(problem, grid);
  }

  /// Cuts the expansion of \p alpha from \p from: expansion.switched() lists the sites that move to α.
  const std::vector<int>& expand(int alpha, const std::vector<int>& from)
  {
    if (solver)
      expansion.expand(*solver, problem, quantised, alpha, from);
    else
      expansion.expand(grid, problem, quantised, alpha, from);
    return expansion.switched();
  }

  /// Two labels: the expansion of label 1 from all 0 reaches every labelling, so its cut is the global optimum.
  void solveBinary(std::vector<int>& best, Summary& summary)
  {
    std::vector<int>& cut = proposal;
    cut.assign(static_cast<std::size_t>(problem.sites), -1);
    for (const int s : problem.active_sites)
      cut[s] = 0;
    for (const int s : expand(1, cut))
      cut[s] = 1;
    const double energy = energyOfMove(cut);
    if (energy < summary.energy) {
      best.swap(cut);
      summary.energy = energy;
      summary.moves = 1;
    }
    summary.cycles = 1;
    summary.converged = true;
    summary.energies.push_back(summary.energy);
  }

  /// Alpha-expansion in label order. An expansion tried on the current labelling (or the one that made it) would
  /// only find it again, so it is skipped; once every label is, no move lowers the energy.
  void solveByExpansion(std::vector<int>& labelling, int max_cycles, Summary& summary)
  {
    const int label_count = problem.label_count;
    std::vector<int> before;  // the labels of the switched sites before the move
    std::vector<std::uint8_t> tried(static_cast<std::size_t>(label_count), 0);
    int tried_count = 0;
    for (int cycle = 1; cycle <= max_cycles && !summary.converged; ++cycle) {
      summary.cycles = cycle;
      for (int alpha = 0; alpha < label_count && !summary.converged; ++alpha) {
        if (tried[alpha])
          continue;
        const std::vector<int>& switched = expand(alpha, labelling);
        if (!switched.empty()) {
          before.resize(switched.size());
          for (std::size_t i = 0; i < switched.size(); ++i) {
            before[i] = labelling[switched[i]];
            labelling[switched[i]] = alpha;
          }
          const double energy = energyOfMove(labelling);
          if (energy < summary.energy) {
            summary.energy = energy;
            ++summary.moves;
            std::fill(tried.begin(), tried.end(), 0);
            tried_count = 0;
          } else {
            for (std::size_t i = 0; i < switched.size(); ++i)
              labelling[switched[i]] = before[i];
          }
        }
        tried[alpha] = 1;
        ++tried_count;
        summary.energies.push_back(summary.energy);
        summary.converged = tried_count == label_count;
      }
    }
  }
};

namespace {

void checkShape(int width, int height, int labels)
{
  if (width < 1 || height < 1)
    failMrf("GraphCutMrf",
            "the grid is " + std::to_string(width) + "×" + std::to_string(height) + ", both sides must be >= 1");
  if (labels < 2)
    failMrf("GraphCutMrf", std::to_string(labels) + " labels, at least 2 needed");
}

}  // namespace

GraphCutMrf::GraphCutMrf(int width, int height, int labels)
{
  checkShape(width, height, labels);
  impl_ = std::make_unique<Impl>(width, height, labels);
}

void GraphCutMrf::reset(int width, int height, int labels)
{
  checkShape(width, height, labels);
  impl_->reset(width, height, labels);
}

GraphCutMrf::~GraphCutMrf() = default;
GraphCutMrf::GraphCutMrf(GraphCutMrf&&) noexcept = default;
GraphCutMrf& GraphCutMrf::operator=(GraphCutMrf&&) noexcept = default;

int GraphCutMrf::width() const
{
  return impl_->problem.width;
}

int GraphCutMrf::height() const
{
  return impl_->problem.height;
}

int GraphCutMrf::labelCount() const
{
  return impl_->problem.label_count;
}

int GraphCutMrf::siteCount() const
{
  return impl_->problem.sites;
}

void GraphCutMrf::setActiveMask(const std::vector<std::uint8_t>& mask)
{
  detail::MrfProblem& p = impl_->problem;
  if (!mask.empty() && static_cast<int>(mask.size()) != p.sites)
    failMrf("setActiveMask",
            "the mask has " + std::to_string(mask.size()) + " entries, expected W·H = " + std::to_string(p.sites));
  std::vector<std::uint8_t>& active = impl_->next_active;  // checked before it replaces the mask; both keep memory
  active.assign(static_cast<std::size_t>(p.sites), 1);
  if (!mask.empty())
    std::transform(mask.begin(), mask.end(), active.begin(), [](std::uint8_t a) { return a != 0 ? 1 : 0; });
  if (!p.initial.empty())
    p.checkInitial("setActiveMask", p.initial, active);
  p.active.swap(active);
  p.indexActive();
  impl_->solved = false;
  impl_->start_stale = true;
}

void GraphCutMrf::setDataCost(int site, int label, double cost)
{
  detail::MrfProblem& p = impl_->problem;
  if (site < 0 || site >= p.sites)
    failMrf("setDataCost", "site " + std::to_string(site) + " is out of range " + indexRange(p.sites));
  p.checkLabel("setDataCost", label);
  checkCost("setDataCost", cost, false);
  p.dataCost(site, label) = cost;
  impl_->start_stale = true;
}

void GraphCutMrf::setDataCosts(int label, const std::vector<double>& costs)
{
  detail::MrfProblem& p = impl_->problem;
  p.checkLabel("setDataCosts", label);
  if (costs.size() != static_cast<std::size_t>(p.sites))
    failMrf("setDataCosts", "got " + std::to_string(costs.size()) + " costs for label " + std::to_string(label) +
                                ", expected W·H = " + std::to_string(p.sites));
  checkCosts("setDataCosts", costs, false);
  std::copy(costs.begin(), costs.end(), p.data.begin() + static_cast<std::ptrdiff_t>(label) * p.sites);
  impl_->start_stale = true;
}

GraphCutMrf::LabelCosts GraphCutMrf::dataCosts(int label)
{
  detail::MrfProblem& p = impl_->problem;
  p.checkLabel("dataCosts", label);
  p.unchecked_costs = true;
  impl_->start_stale = true;
  return LabelCosts(p.data.data() + static_cast<std::ptrdiff_t>(label) * p.sites, p.width, p.height);
}

void GraphCutMrf::setDataCosts(const std::vector<double>& costs)
{
  detail::MrfProblem& p = impl_->problem;
  if (costs.size() != p.data.size())
    failMrf("setDataCosts",
            "got " + std::to_string(costs.size()) + " costs, expected W·H·L = " + std::to_string(p.data.size()));
  checkCosts("setDataCosts", costs, false);
  for (int s = 0; s < p.sites; ++s)
    for (int l = 0; l < p.label_count; ++l)
      p.dataCost(s, l) = costs[static_cast<std::size_t>(s) * p.label_count + l];
  impl_->start_stale = true;
}

void GraphCutMrf::setSmoothness(double weight)
{
  checkCost("setSmoothness", weight, true);
  detail::MrfProblem& p = impl_->problem;
  p.uniform_weight = weight;
  p.per_edge = false;
  p.horizontal.clear();
  p.vertical.clear();
}

void GraphCutMrf::setEdgeWeights(const std::vector<double>& horizontal, const std::vector<double>& vertical)
{
  detail::MrfProblem& p = impl_->problem;
  const std::size_t horizontal_size = static_cast<std::size_t>(p.width - 1) * p.height;
  const std::size_t vertical_size = static_cast<std::size_t>(p.width) * (p.height - 1);
  if (horizontal.size() != horizontal_size || vertical.size() != vertical_size)
    failMrf("setEdgeWeights", "got " + std::to_string(horizontal.size()) + " horizontal and " +
                                  std::to_string(vertical.size()) + " vertical weights, expected (W-1)·H = " +
                                  std::to_string(horizontal_size) + " and W·(H-1) = " + std::to_string(vertical_size));
  checkCosts("setEdgeWeights", horizontal, true);
  checkCosts("setEdgeWeights", vertical, true);
  p.per_edge = true;
  p.horizontal = horizontal;
  p.vertical = vertical;
}

void GraphCutMrf::setLabelCost(int label, double cost)
{
  detail::MrfProblem& p = impl_->problem;
  p.checkLabel("setLabelCost", label);
  checkCost("setLabelCost", cost, true);
  p.label_costs[label] = cost;
}

void GraphCutMrf::setInitialLabels(const std::vector<int>& labels)
{
  detail::MrfProblem& p = impl_->problem;
  if (static_cast<int>(labels.size()) != p.sites)
    failMrf("setInitialLabels",
            "got " + std::to_string(labels.size()) + " labels, expected W·H = " + std::to_string(p.sites));
  p.checkInitial("setInitialLabels", labels, p.active);
  p.initial = labels;
  impl_->solved = false;
  impl_->start_stale = true;
}

GraphCutMrf::Summary GraphCutMrf::solve(int max_cycles)
{
  if (max_cycles < 1)
    failMrf("solve", "max_cycles is " + std::to_string(max_cycles) + ", must be >= 1");
  Impl& m = *impl_;
  m.prepareCuts();
  std::vector<int>& labelling = m.working;
  m.problem.startingLabels(labelling);
  Summary summary;
  summary.initial_energy = summary.energy = m.energyOfMove(labelling);
  if (m.problem.label_count == 2)
    m.solveBinary(labelling, summary);
  else
    m.solveByExpansion(labelling, max_cycles, summary);
  m.current_labels.swap(labelling);
  m.solved = true;
  return summary;
}

void detail::GraphCutMrfAccess::setSolver(GraphCutMrf& mrf, std::shared_ptr<MaxFlowSolver> solver)
{
  mrf.impl_->solver = std::move(solver);
}

const std::vector<int>& GraphCutMrf::labels() const
{
  return impl_->current();
}

double GraphCutMrf::energy() const
{
  return detail::MrfProblem::sum(impl_->problem.terms(impl_->current()));
}

double GraphCutMrf::energy(const std::vector<int>& labels) const
{
  impl_->problem.checkLabelling("energy", labels);
  return detail::MrfProblem::sum(impl_->problem.terms(labels));
}

GraphCutMrf::EnergyTerms GraphCutMrf::energyTerms(const std::vector<int>& labels) const
{
  impl_->problem.checkLabelling("energyTerms", labels);
  return impl_->problem.terms(labels);
}

}  // namespace facade
