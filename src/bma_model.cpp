#include "bma_model.h"

namespace facade::detail {

/// The trees of \p boost, whose sample columns are the catalogue ids \p columns.
FlatModel flatten(const cv::ml::Boost& boost, const std::vector<int>& columns)
{
  FlatModel flat;
  const std::vector<cv::ml::DTrees::Node>& nodes = boost.getNodes();
  const std::vector<cv::ml::DTrees::Split>& splits = boost.getSplits();
  std::vector<int> used;
  for (const cv::ml::DTrees::Node& node : nodes)
    if (node.split >= 0)
      used.push_back(columns.at(splits.at(node.split).varIdx));
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  flat.used_ids = used;
  flat.roots = boost.getRoots();
  flat.nodes.resize(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    FlatModel::Node& out = flat.nodes[i];
    out.value = nodes[i].value;
    out.left = nodes[i].left;
    out.right = nodes[i].right;
    if (nodes[i].split < 0)
      continue;
    const cv::ml::DTrees::Split& split = splits[nodes[i].split];
    // OpenCV 4's training never sets `inversed`, and every variable here is ordered (no categorical subsets): a
    // model that has either was not written by facade_train.
    if (split.inversed || !boost.getSubsets().empty())
      throw InputError(
          "BmaClassifier: a tree holds an inverted or categorical split, which this reader does not evaluate");
    const int id = columns.at(split.varIdx);
    out.feature = static_cast<int>(std::lower_bound(used.begin(), used.end(), id) - used.begin());
    out.threshold = split.c;
  }
  for (const int root : flat.roots) {
    const FlatModel::Node& r = flat.nodes[root];
    if (r.feature < 0) {
      flat.stumps.push_back({-1, 0.0f, r.value, r.value});
      continue;
    }
    const FlatModel::Node& left = flat.nodes[r.left];
    const FlatModel::Node& right = flat.nodes[r.right];
    if (left.feature >= 0 || right.feature >= 0) {
      flat.stumps.clear();  // a deeper tree: walk the nodes
      break;
    }
    flat.stumps.push_back({r.feature, r.threshold, left.value, right.value});
  }
  return flat;
}

/// Stumps over sample columns laid out as flatten() lays out an OpenCV model's.
FlatModel flatten(const std::vector<detail::Stump>& stumps, const std::vector<int>& columns)
{
  FlatModel flat;
  for (const detail::Stump& s : stumps)
    if (s.column >= 0)
      flat.used_ids.push_back(columns.at(static_cast<std::size_t>(s.column)));
  std::sort(flat.used_ids.begin(), flat.used_ids.end());
  flat.used_ids.erase(std::unique(flat.used_ids.begin(), flat.used_ids.end()), flat.used_ids.end());
  for (const detail::Stump& s : stumps) {
    if (s.column < 0) {
      flat.stumps.push_back({-1, 0.0f, s.left, s.left});
      continue;
    }
    const int id = columns.at(static_cast<std::size_t>(s.column));
    const int feature =
        static_cast<int>(std::lower_bound(flat.used_ids.begin(), flat.used_ids.end(), id) - flat.used_ids.begin());
    flat.stumps.push_back({feature, s.threshold, s.left, s.right});
  }
  flat.buildSteps();
  return flat;
}

}  // namespace facade::detail
