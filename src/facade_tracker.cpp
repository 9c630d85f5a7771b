#include "facade/facade_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>

#include "facade/errors.h"

namespace facade {

void FacadeTracker::Options::validate() const
{
  const auto fail = [](const std::string& what) { throw InputError("FacadeTracker::Options: " + what); };
  if (!(min_overlap > 0.0 && min_overlap <= 1.0))
    fail("min_overlap must be in (0, 1]");
  if (!(max_angle_deg >= 0.0 && max_angle_deg <= 90.0))
    fail("max_angle_deg must be in [0, 90]");
  if (!(max_disparity_px >= 0.0) || !std::isfinite(max_disparity_px))
    fail("max_disparity_px must be finite and >= 0");
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale))
    fail("depth_scale must be finite and > 0");
  if (max_missed_frames < 0)
    fail("max_missed_frames must be >= 0");
}

void FacadeTracker::reset()
{
  tracks_.clear();
  last_seen_.release();
}

namespace {

Eigen::Vector3d normalOf(const Plane& plane, const std::optional<StereoCalibration>& calibration, double depth_scale)
{
  if (calibration) {
    try {
      return plane.metric(*calibration).normal;
    } catch (const InputError&) {
      // a plane with no metric form (at infinity): compared in (u, v, -k·D) instead
    }
  }
  return plane.uvdNormal(depth_scale);
}

}  // namespace

std::vector<int> FacadeTracker::update(const cv::Mat& facades, const std::vector<Plane>& planes,
                                       const std::optional<StereoCalibration>& calibration)
{
  if (facades.empty() || facades.type() != CV_16UC1)
    throw InputError("FacadeTracker: the facade labels must be a non-empty CV_16UC1 image");
  if (!last_seen_.empty() && facades.size() != last_seen_.size())
    throw InputError("FacadeTracker: a " + std::to_string(facades.cols) + "x" + std::to_string(facades.rows) +
                     " frame after " + std::to_string(last_seen_.cols) + "x" + std::to_string(last_seen_.rows) +
                     " ones (reset() starts a new sequence)");
  if (last_seen_.empty())
    last_seen_ = cv::Mat(facades.size(), CV_32SC1, cv::Scalar(0));
  const std::size_t n = planes.size(), t = tracks_.size();

  // Per (facade, track): the shared pixels and the summed disparity difference of their planes there.
  std::vector<std::size_t> shared((n + 1) * (t + 1), 0), facade_px(n + 1, 0), track_px(t + 1, 0);
  std::vector<double> difference((n + 1) * (t + 1), 0.0);
  for (int v = 0; v < facades.rows; ++v) {
    const std::uint16_t* label = facades.ptr<std::uint16_t>(v);
    const int* seen = last_seen_.ptr<int>(v);
    for (int u = 0; u < facades.cols; ++u) {
      const std::size_t k = label[u], j = static_cast<std::size_t>(seen[u]);
      if (k > n)
        throw InputError("FacadeTracker: label " + std::to_string(k) + " at (" + std::to_string(u) + ", " +
                         std::to_string(v) + ") but " + std::to_string(n) + " planes");
      ++facade_px[k];
      ++track_px[j];
      if (k == 0 || j == 0)
        continue;
      ++shared[k * (t + 1) + j];
      difference[k * (t + 1) + j] += std::abs(planes[k - 1].disparityAt(u, v) - tracks_[j - 1].plane.disparityAt(u, v));
    }
  }

  // The pairs that may continue a track, most shared pixels first (ties: lower facade, then older track).
  std::vector<std::tuple<std::size_t, std::size_t, std::size_t>> pairs;
  for (std::size_t k = 1; k <= n; ++k)
    for (std::size_t j = 1; j <= t; ++j) {
      const std::size_t common = shared[k * (t + 1) + j];
      if (common == 0)
        continue;
      const double overlap = static_cast<double>(common) / static_cast<double>(std::min(facade_px[k], track_px[j]));
      const double mean_difference = difference[k * (t + 1) + j] / static_cast<double>(common);
      if (overlap < options_.min_overlap || !(mean_difference <= options_.max_disparity_px))
        continue;
      if (!(dihedralAngleDeg(normalOf(planes[k - 1], calibration, options_.depth_scale),
                             normalOf(tracks_[j - 1].plane, calibration, options_.depth_scale)) <=
            options_.max_angle_deg))
        continue;
      pairs.emplace_back(common, k, j);
    }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
  std::vector<std::size_t> track_of(n + 1, 0), facade_of(t + 1, 0);
  for (const auto& [common, k, j] : pairs)
    if (track_of[k] == 0 && facade_of[j] == 0) {
      track_of[k] = j;
      facade_of[j] = k;
    }

  // The tracks after this frame: those seen or missed no longer than allowed, in their order, then the new ones.
  std::vector<Track> tracks;
  std::vector<int> index_after(t + 1, 0);  // old track → index + 1 in tracks (0: ended)
  for (std::size_t j = 1; j <= t; ++j) {
    Track track = tracks_[j - 1];
    if (facade_of[j] != 0) {
      track.plane = planes[facade_of[j] - 1];
      track.missed = 0;
    } else if (++track.missed > options_.max_missed_frames) {
      continue;
    }
    tracks.push_back(track);
    index_after[j] = static_cast<int>(tracks.size());
  }
  std::vector<int> ids(n), index_of_facade(n + 1, 0);
  for (std::size_t k = 1; k <= n; ++k) {
    if (track_of[k] != 0) {
      index_of_facade[k] = index_after[track_of[k]];
    } else {
      Track track;
      track.id = next_id_++;
      track.plane = planes[k - 1];
      tracks.push_back(track);
      index_of_facade[k] = static_cast<int>(tracks.size());
    }
    ids[k - 1] = tracks[static_cast<std::size_t>(index_of_facade[k]) - 1].id;
  }
  // Each pixel: the track seen there now, else the one seen there before while it lasts.
  for (int v = 0; v < facades.rows; ++v) {
    const std::uint16_t* label = facades.ptr<std::uint16_t>(v);
    int* seen = last_seen_.ptr<int>(v);
    for (int u = 0; u < facades.cols; ++u)
      seen[u] = label[u] != 0 ? index_of_facade[label[u]] : index_after[static_cast<std::size_t>(seen[u])];
  }
  tracks_ = std::move(tracks);
  return ids;
}

}  // namespace facade
