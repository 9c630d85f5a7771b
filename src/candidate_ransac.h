#pragma once
// The sampling and RANSAC rounds of PlaneCandidateExtractor (§4.2; private to libfacade): one round samples the
// valid pixels, estimates their normals and runs iterated RANSAC with removal; later rounds run on the pixels no
// candidate supports.

#include <cstddef>
#include <vector>

#include <pcl/pcl_base.h>  // pcl::IndicesPtr
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include "candidate_support.h"
#include "facade/plane.h"
#include "facade/plane_candidates.h"

namespace facade::detail {

/// What one round of sampling, normals and iterated RANSAC found.
struct RansacRound
{
  std::vector<Plane> planes;
  std::vector<pcl::Indices> consensus;  ///< lattice indices, sorted
  pcl::Indices samples;
  std::size_t usable = 0, clustered = 0;
  CandidateStop stop = CandidateStop::NoConsensus;
  double sample_ms = 0.0, normals_ms = 0.0, ransac_ms = 0.0;
};

/// §4.2 on the pixels \p pixels of the cloud (all of them when null): sample, normals, then RANSAC and removal
/// until the clustered fraction, no consensus, or \p max_planes.
RansacRound ransacRound(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::IndicesPtr& pixels,
                        const PlaneCandidateExtractor::Options& options, unsigned seed, int max_planes);

/// Valid points of \p lattice (as frame lattice indices) that no candidate supports; \p taken is scratch.
pcl::IndicesPtr unsupportedPixels(const Lattice& lattice, const std::vector<pcl::Indices>& support,
                                  std::vector<char>& taken);

}  // namespace facade::detail
