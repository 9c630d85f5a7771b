// The refit's candidate records (private header src/candidate_set.h): append, split, merge and compact keep every
// index consistent, on random sequences of them.
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "../src/candidate_set.h"

namespace {

using facade::Plane;
using facade::PlaneFit;
using facade::detail::CandidateSet;

PlaneFit fitOf(const Plane& plane, int pixels, int offset)
{
  PlaneFit fit;
  for (int i = 0; i < pixels; ++i)
    fit.add(offset + i % 17, i / 17, plane.disparityAt(offset + i % 17, i / 17) + 0.01 * ((i * 7) % 5));
  return fit;
}

/// The invariants every operation keeps: the priority is a permutation of the candidates, siblings are
/// candidates (never themselves), consensus sets sorted.
void expectConsistent(const CandidateSet& set, const char* after)
{
  std::vector<std::size_t> order = set.order();
  std::sort(order.begin(), order.end());
  std::vector<std::size_t> all(set.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  EXPECT_EQ(order, all) << after;
  for (std::size_t k = 0; k < set.size(); ++k) {
    EXPECT_GE(set[k].sibling, -1) << after;
    EXPECT_LT(set[k].sibling, static_cast<int>(set.size())) << after;
    EXPECT_NE(set[k].sibling, static_cast<int>(k)) << after;
    EXPECT_TRUE(std::is_sorted(set[k].consensus.begin(), set[k].consensus.end())) << after;
  }
}

TEST(CandidateSet, AppendSplitMergeCompactKeepTheIndices)
{
  CandidateSet set;
  set.append({Plane(0, 0, 10), Plane(0, 0, 20), Plane(0, 0, 30)}, {{1, 5}, {2, 6, 9}, {3}}, 0.5);
  expectConsistent(set, "append");
  EXPECT_EQ(set.order(), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_FALSE(set.fitsCurrent());
  for (std::size_t k = 0; k < 3; ++k) {
    set[k].fit = fitOf(set[k].plane, 40 + 10 * static_cast<int>(k), 0);
    set[k].gate = 0.3 - 0.1 * static_cast<double>(k);
  }
  set.sortByGate();
  EXPECT_EQ(set.order(), (std::vector<std::size_t>{2, 1, 0}));

  // 1 becomes 1 and 3, siblings with the split's gate, 3 last in priority until the next sort.
  const std::size_t added = set.split(1, Plane(0.1, 0, 20), fitOf(Plane(0.1, 0, 20), 30, 0), {2, 9}, Plane(-0.1, 0, 20),
                                      fitOf(Plane(-0.1, 0, 20), 30, 20), {6}, 0.05);
  EXPECT_EQ(added, 3u);
  expectConsistent(set, "split");
  EXPECT_EQ(set[1].sibling, 3);
  EXPECT_EQ(set[3].sibling, 1);
  EXPECT_EQ(set[1].gate, 0.05);
  EXPECT_EQ(set[3].gate, 0.05);
  EXPECT_EQ(set[1].consensus, (pcl::Indices{2, 9}));
  EXPECT_EQ(set[3].consensus, (pcl::Indices{6}));
  EXPECT_EQ(set.order(), (std::vector<std::size_t>{2, 1, 0, 3}));
  set.sortByGate();  // ties keep their order
  EXPECT_EQ(set.order(), (std::vector<std::size_t>{1, 3, 2, 0}));

  // 3 joins 0: 0 takes 3's pixels, consensus and (3 having fewer pixels) keeps its own gate; compact drops 3, and 1,
  // whose other half is gone, is a plain candidate again.
  set.setFitsCurrent(true);
  const std::size_t pixels = set[0].fit.count() + set[3].fit.count();
  set.merge(0, 3);
  EXPECT_FALSE(set.fitsCurrent());
  EXPECT_EQ(set[0].fit.count(), pixels);
  EXPECT_EQ(set[0].consensus, (pcl::Indices{1, 5, 6}));
  EXPECT_EQ(set[0].gate, 0.3);
  Plane refitted;
  ASSERT_TRUE(set[0].fit.solve(refitted));
  EXPECT_EQ(set[0].plane.coefficients(), refitted.coefficients());
  set.compact({true, true, true, false});
  expectConsistent(set, "compact");
  ASSERT_EQ(set.size(), 3u);
  EXPECT_EQ(set[1].sibling, -1);
  EXPECT_EQ(set.order(), (std::vector<std::size_t>{1, 2, 0}));

  // A merge into the smaller candidate takes the larger one's gate.
  set[2].fit = fitOf(set[2].plane, 5, 0);
  set.merge(2, 0);
  EXPECT_EQ(set[2].gate, 0.3);
}

TEST(CandidateSet, RandomSequencesStayConsistent)
{
  std::mt19937 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    CandidateSet set;
    std::size_t samples = 0;
    pcl::index_t next_sample = 0;
    for (int step = 0; step < 40; ++step) {
      const int op = std::uniform_int_distribution<int>(0, 3)(rng);
      if (op == 0 || set.size() < 2) {
        std::vector<Plane> planes(static_cast<std::size_t>(std::uniform_int_distribution<int>(1, 3)(rng)));
        std::vector<pcl::Indices> consensus(planes.size());
        for (std::size_t i = 0; i < planes.size(); ++i) {
          planes[i] = Plane(0.0, 0.0, 10.0 + step);
          for (int s = 0; s < 3; ++s)
            consensus[i].push_back(next_sample++);
          samples += 3;
        }
        set.append(planes, consensus, 0.5);
        for (std::size_t k = set.size() - planes.size(); k < set.size(); ++k)
          set[k].fit = fitOf(set[k].plane, 20 + static_cast<int>(k), static_cast<int>(k));
      } else if (op == 1) {
        const std::size_t k = std::uniform_int_distribution<std::size_t>(0, set.size() - 1)(rng);
        pcl::Indices keep, moved;
        for (const auto i : set[k].consensus)
          (i % 2 == 0 ? keep : moved).push_back(i);
        const Plane plane = set[k].plane;
        set.split(k, plane, set[k].fit, keep, plane, fitOf(plane, 10, 3), moved, 0.1);
      } else if (op == 2) {
        std::size_t a = std::uniform_int_distribution<std::size_t>(0, set.size() - 1)(rng), b = a;
        while (b == a)
          b = std::uniform_int_distribution<std::size_t>(0, set.size() - 1)(rng);
        std::vector<bool> alive(set.size(), true);
        alive[b] = false;
        set.merge(a, b);
        set.compact(alive);
      } else {
        for (std::size_t k = 0; k < set.size(); ++k)
          set[k].gate = std::uniform_real_distribution<double>(0.05, 0.5)(rng);
        set.sortByGate();
        for (std::size_t i = 1; i < set.order().size(); ++i)
          EXPECT_LE(set[set.order()[i - 1]].gate, set[set.order()[i]].gate);
      }
      expectConsistent(set, "a random step");
      // No consensus sample is lost or duplicated.
      std::size_t held = 0;
      for (std::size_t k = 0; k < set.size(); ++k)
        held += set[k].consensus.size();
      EXPECT_EQ(held, samples) << "trial " << trial << " step " << step;
    }
  }
}

}  // namespace
