// Writes the normal-weight sweep (docs/normal_weight.md): for two facades meeting at a corner, how often the first
// RANSAC consensus set merges them, with PCL's plain SampleConsensusModelPlane and with the Eq. 17 model, over
// distance × dihedral angle × depth_scale. Usage: normal_weight_sweep [seeds per cell, default 20] > table.md

#include <cstdio>
#include <cstdlib>

#include "corner_sweep.h"

int main(int argc, char** argv)
{
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 20;
  if (seeds < 1) {
    std::fprintf(stderr, "normal_weight_sweep: seeds per cell must be >= 1\n");
    return 1;
  }
  const std::vector<double> distances = {4, 6, 8, 10, 15, 20, 30};
  const std::vector<double> dihedrals = {5, 10, 15, 20, 30, 45, 60};
  for (const double k : {1.0, 10.0, 30.0, 100.0, 300.0}) {
    std::printf(
        "\n### depth_scale = %g\n\nmerged runs of %d, plain / weighted (Eq. 17); rows: corner distance, "
        "columns: dihedral angle\n\n| distance |",
        k, seeds);
    for (const double a : dihedrals)
      std::printf(" %g° |", a);
    std::printf("\n|---|");
    for (std::size_t i = 0; i < dihedrals.size(); ++i)
      std::printf("---|");
    std::printf("\n");
    const auto cells = facade::test::sweepCorners(distances, dihedrals, {k}, seeds);
    for (std::size_t row = 0; row < distances.size(); ++row) {
      std::printf("| %g m |", distances[row]);
      for (std::size_t col = 0; col < dihedrals.size(); ++col) {
        const auto& cell = cells[row * dihedrals.size() + col];
        std::printf(cell.weighted_merged < cell.plain_merged ? " **%d / %d** |" : " %d / %d |", cell.plain_merged,
                    cell.weighted_merged);
      }
      std::printf("\n");
    }
    std::fflush(stdout);
  }
  return 0;
}
