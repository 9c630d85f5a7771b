#pragma once
// Boost.Graph's Boykov-Kolmogorov max-flow behind GraphCutMrf's cuts: the reference the library's GridMaxFlow is
// checked against (test_graph_cut_mrf) and timed against (bench_mrf). Tests and benchmarks only:
//   facade::detail::GraphCutMrfAccess::setSolver(mrf, std::make_shared<facade::test::BoostMaxFlow>());

#include <cstddef>
#include <vector>

// GCC 12 takes the boost::optional inside adjacency_list's edge iterator for uninitialised (a false positive).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/property_map/property_map.hpp>
#pragma GCC diagnostic pop

#include "../src/max_flow_solver.h"

namespace facade::test {

/// The cut on boost::boykov_kolmogorov_max_flow, the graph rebuilt for every cut: the reference for GridMaxFlow,
/// with the same calls.
class BoostMaxFlow : public facade::detail::MaxFlowSolver
{
public:
  void setGrid(int width, int height, int extra_nodes, std::size_t /*max_extra_edges*/) override
  {
    width_ = width;
    nodes_ = width * height + extra_nodes;
  }

  void clear() override
  {
    graph_ = Graph(static_cast<std::size_t>(nodes_) + 2);
    terminal_.assign(static_cast<std::size_t>(nodes_), 0);
  }

  void addSite(int site, Capacity terminal, unsigned /*arcs*/) override { terminal_[site] = terminal; }
  void setTerminal(int node, Capacity capacity) override { terminal_[node] = capacity; }
  void addTerminal(int node, Capacity capacity) override { terminal_[node] += capacity; }

  void setGridEdge(int site, Direction direction, Capacity capacity, Capacity reverse_capacity) override
  {
    if (capacity != 0 || reverse_capacity != 0)
      addEdge(site, direction == kRight ? site + 1 : site + width_, capacity, reverse_capacity);
  }

  void addEdge(int from, int to, Capacity capacity, Capacity reverse_capacity) override
  {
    const Traits::edge_descriptor forward = boost::add_edge(from, to, graph_).first;
    const Traits::edge_descriptor backward = boost::add_edge(to, from, graph_).first;
    graph_[forward] = {capacity, 0, backward};
    graph_[backward] = {reverse_capacity, 0, forward};
  }

  Capacity maxFlow() override
  {
    const int source = static_cast<int>(terminal_.size()), sink = source + 1;
    for (int node = 0; node < source; ++node) {
      if (terminal_[node] > 0)
        addEdge(source, node, terminal_[node], 0);
      else if (terminal_[node] < 0)
        addEdge(node, sink, -terminal_[node], 0);
    }
    const std::size_t vertices = boost::num_vertices(graph_);
    colour_.assign(vertices, boost::white_color);
    predecessor_.assign(vertices, Traits::edge_descriptor());
    distance_.assign(vertices, 0);
    const auto index = boost::get(boost::vertex_index, graph_);
    return boost::boykov_kolmogorov_max_flow(
        graph_, boost::get(&Edge::capacity, graph_), boost::get(&Edge::residual, graph_),
        boost::get(&Edge::reverse, graph_), boost::make_iterator_property_map(predecessor_.begin(), index),
        boost::make_iterator_property_map(colour_.begin(), index),
        boost::make_iterator_property_map(distance_.begin(), index), index, source, sink);
  }

  /// Boost colours the sink tree white, the source tree black and free nodes grey.
  bool isSinkSide(int node) const override { return colour_[node] == boost::white_color; }

private:
  using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
  struct Edge
  {
    Capacity capacity = 0;
    Capacity residual = 0;
    Traits::edge_descriptor reverse;
  };
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property, Edge>;

  int width_ = 0, nodes_ = 0;
  Graph graph_;
  std::vector<Capacity> terminal_;
  std::vector<boost::default_color_type> colour_;
  std::vector<Traits::edge_descriptor> predecessor_;
  std::vector<std::size_t> distance_;
};

}  // namespace facade::test
