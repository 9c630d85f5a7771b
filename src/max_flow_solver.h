#pragma once
// The max-flow that GraphCutMrf's cuts are built on, as an interface (private to libfacade and its tests).
//
// The library cuts with GridMaxFlow (grid_max_flow.h), called directly, without this interface. A test or a
// benchmark may put another exact max-flow in its place through GraphCutMrfAccess — tests/boost_max_flow.h wraps
// Boost.Graph's Boykov-Kolmogorov as the reference the grid solver is checked against — so that no reference solver
// is part of the library or its API.

#include <cstddef>
#include <memory>

#include "facade/graph_cut_mrf.h"
#include "grid_max_flow.h"

namespace facade::detail {

/// The calls GraphCutMrf makes, with GridMaxFlow's meaning: nodes 0..W·H-1 are the sites, then extra_nodes more;
/// a terminal capacity t > 0 is an arc source → node, t < 0 an arc node → sink.
class MaxFlowSolver
{
public:
  using Capacity = GridMaxFlow::Capacity;
  using Direction = GridMaxFlow::Direction;
  static constexpr Direction kRight = GridMaxFlow::kRight, kDown = GridMaxFlow::kDown;

  virtual ~MaxFlowSolver() = default;
  virtual void setGrid(int width, int height, int extra_nodes, std::size_t max_extra_edges) = 0;
  virtual void clear() = 0;
  virtual void addSite(int site, Capacity terminal, unsigned arcs) = 0;
  virtual void setTerminal(int node, Capacity capacity) = 0;
  virtual void addTerminal(int node, Capacity capacity) = 0;
  virtual void setGridEdge(int site, Direction direction, Capacity capacity, Capacity reverse_capacity) = 0;
  virtual void addEdge(int from, int to, Capacity capacity, Capacity reverse_capacity) = 0;
  virtual Capacity maxFlow() = 0;
  virtual bool isSinkSide(int node) const = 0;
};

struct GraphCutMrfAccess
{
  /// Every later cut of \p mrf runs on \p solver; nullptr: on GridMaxFlow again. reset() keeps the choice.
  static void setSolver(GraphCutMrf& mrf, std::shared_ptr<MaxFlowSolver> solver);
};

}  // namespace facade::detail
