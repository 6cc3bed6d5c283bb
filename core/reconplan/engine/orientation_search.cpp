#include "reconplan/engine/orientation_search.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reconplan/camera/view_pose.h"

namespace reconplan {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Vec3d forward_of(double yaw_deg, double pitch_deg) {
  ViewPose p;
  p.yaw_deg = yaw_deg;
  p.pitch_deg = pitch_deg;
  return p.forward();
}

// Σ gain over the directions inside the frustum, in float, for ranking. Summed in kLanes partial
// sums (element i into lane i mod kLanes, then the lanes in order): a fixed order, so the result does not
// depend on the compiler, and one the vectorizer can keep (a single running float sum cannot be
// reordered, and the loop ran scalar: 13 % of a goth1 plan on the cpu; 5x faster this way).
float frustum_gain(const CameraRotation& r, FrustumShape f, const float* x, const float* y, const float* z,
                   const float* g, std::size_t n) {
  constexpr std::size_t kLanes = 8;
  float lane[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    for (std::size_t l = 0; l < kLanes; ++l) {
      const float gain = g[i + l];  // loaded unconditionally: no branch in the loop
      lane[l] += direction_in_view(r, x[i + l], y[i + l], z[i + l], f) ? gain : 0.0f;
    }
  }
  for (std::size_t l = 0; i < n; ++i, ++l) {
    const float gain = g[i];
    lane[l] += direction_in_view(r, x[i], y[i], z[i], f) ? gain : 0.0f;
  }
  float sum = 0.0f;
  for (const float partial : lane) sum += partial;
  return sum;
}

struct GridOrientation {
  int yaw_index, pitch_index;
};

}  // namespace

OrientationSearch::OrientationSearch(const OrientationSearchSettings& settings)
    : settings_(settings),
      grid_(make_orientation_grid(settings.min_pitch_deg, settings.max_pitch_deg, settings.resolution_deg)),
      sphere_(settings.subdivisions) {
  // Centres: icosphere directions whose elevation is within a bin radius of the pitch range; the
  // kernel's pitch is clamped into the range (the refinement then searches inside it only).
  const double tolerance_deg = sphere_.max_bin_radius_rad() / kDeg;
  centre_of_vertex_.assign(sphere_.size(), -1);
  kernel_offset_.push_back(0);
  for (std::uint32_t v = 0; v < sphere_.size(); ++v) {
    const Vec3d d = sphere_.vertices()[v].cast<double>();
    const double pitch = std::asin(std::clamp(d.z(), -1.0, 1.0)) / kDeg;
    if (pitch < settings.min_pitch_deg - tolerance_deg || pitch > settings.max_pitch_deg + tolerance_deg) continue;
    const ViewPose pose = look_along(Vec3d::Zero(), d, 0.0);
    ViewPose kernel_pose;
    kernel_pose.yaw_deg = wrap_yaw_deg(pose.yaw_deg);
    kernel_pose.pitch_deg = std::clamp(pose.pitch_deg, settings.min_pitch_deg, settings.max_pitch_deg);
    const Centre c{v, kernel_pose.yaw_deg, kernel_pose.pitch_deg, kernel_pose.forward()};
    const CameraRotation rot = camera_rotation(kernel_pose);
    for (std::uint32_t b = 0; b < sphere_.size(); ++b) {
      const Vec3f& u = sphere_.vertices()[b];
      if (direction_in_view(rot, u.x(), u.y(), u.z(), settings.frustum)) kernel_bins_.push_back(b);
    }
    centre_of_vertex_[v] = static_cast<std::int32_t>(centres_.size());
    centres_.push_back(c);
    kernel_offset_.push_back(static_cast<std::uint32_t>(kernel_bins_.size()));
  }
}

OrientationChoice OrientationSearch::evaluate(double yaw_deg, double pitch_deg, const GainDirections& s) const {
  ViewPose pose;
  pose.yaw_deg = yaw_deg;
  pose.pitch_deg = pitch_deg;
  const CameraRotation rot = camera_rotation(pose);
  OrientationChoice out;
  out.yaw_deg = wrap_yaw_deg(yaw_deg);
  out.pitch_deg = pitch_deg;
  double sum = 0.0;
  std::uint32_t count = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (direction_in_view(rot, s.x[i], s.y[i], s.z[i], settings_.frustum)) {
      sum += s.gain[i];
      ++count;
    }
  }
  out.gain = sum;
  out.count = count;
  return out;
}

OrientationChoice OrientationSearch::search(const GainDirections& s) const {
  if (s.size() == 0 || centres_.empty()) return evaluate(0.0, grid_.pitch_deg(0), s);

  // 1. Histogram.
  std::vector<float> histogram(sphere_.size(), 0.0f);
  for (std::size_t i = 0; i < s.size(); ++i) histogram[sphere_.bin(s.x[i], s.y[i], s.z[i])] += s.gain[i];

  // 2. Convolution with the frustum kernels.
  std::vector<float> convolved(centres_.size());
  for (std::size_t c = 0; c < centres_.size(); ++c) {
    float sum = 0.0f;
    for (std::uint32_t k = kernel_offset_[c]; k < kernel_offset_[c + 1]; ++k) sum += histogram[kernel_bins_[k]];
    convolved[c] = sum;
  }

  // 3. Peaks: best centres, skipping neighbours of peaks already taken.
  std::vector<std::uint32_t> order(centres_.size());
  for (std::uint32_t c = 0; c < order.size(); ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return convolved[a] > convolved[b]; });
  std::vector<std::uint32_t> peaks;
  for (std::uint32_t c : order) {
    if (static_cast<int>(peaks.size()) >= settings_.num_peaks) break;
    bool near_taken = false;
    for (std::uint32_t p : peaks) near_taken |= icosphere_adjacent(sphere_.view(), centres_[p].vertex, centres_[c].vertex);
    if (!near_taken) peaks.push_back(c);
  }

  // Refinement: grid orientations near each peak, coarse (every other step) then fine.
  std::vector<char> visited(grid_.size(), 0);
  std::vector<float> sx, sy, sz, sg;
  float best_gain = -1.0f;
  GridOrientation best{0, 0};
  const double half_diagonal = frustum_half_diagonal_rad(settings_.frustum);

  auto window = [&](int yaw0, int pitch0, int steps, int stride, std::vector<GridOrientation>& out) {
    for (int dj = -steps; dj <= steps; dj += stride) {
      const int j = pitch0 + dj;
      if (j < 0 || j >= grid_.num_pitch) continue;
      const YawSpan span = refinement_yaw_span(grid_.num_yaw, yaw0, steps, std::cos(grid_.pitch_deg(j) * kDeg));
      for (int di = 0; di < span.count; di += stride) out.push_back({grid_.wrap_yaw(span.first + di), j});
    }
  };

  auto rank = [&](const std::vector<GridOrientation>& candidates, const Vec3d& axis) {
    // Subset of samples that any of these frusta can contain.
    double max_axis_angle = 0.0;
    for (const auto& o : candidates) {
      const Vec3d f = forward_of(grid_.yaw_deg(o.yaw_index), grid_.pitch_deg(o.pitch_index));
      max_axis_angle = std::max(max_axis_angle, std::acos(std::clamp(f.dot(axis), -1.0, 1.0)));
    }
    const double cos_limit = refinement_cos_limit(max_axis_angle, half_diagonal);
    sx.clear(), sy.clear(), sz.clear(), sg.clear();
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.x[i] * axis.x() + s.y[i] * axis.y() + s.z[i] * axis.z() >= cos_limit) {
        sx.push_back(s.x[i]), sy.push_back(s.y[i]), sz.push_back(s.z[i]), sg.push_back(s.gain[i]);
      }
    }
    for (const auto& o : candidates) {
      char& seen = visited[static_cast<std::size_t>(o.pitch_index) * grid_.num_yaw + o.yaw_index];
      if (seen) continue;
      seen = 1;
      ViewPose pose;
      pose.yaw_deg = grid_.yaw_deg(o.yaw_index);
      pose.pitch_deg = grid_.pitch_deg(o.pitch_index);
      const float g = frustum_gain(camera_rotation(pose), settings_.frustum, sx.data(), sy.data(), sz.data(),
                                   sg.data(), sx.size());
      if (g > best_gain) best_gain = g, best = o;
    }
  };

  const int steps = std::max(1, settings_.refine_steps);
  for (std::uint32_t p : peaks) {
    const Centre& c = centres_[p];
    std::vector<GridOrientation> candidates;
    window(grid_.nearest_yaw(c.yaw_deg), grid_.nearest_pitch(c.pitch_deg), steps, steps > 1 ? 2 : 1, candidates);
    rank(candidates, c.axis);
  }
  if (steps > 1) {  // full resolution around the best coarse orientation
    std::vector<GridOrientation> candidates;
    window(best.yaw_index, best.pitch_index, 1, 1, candidates);
    rank(candidates, forward_of(grid_.yaw_deg(best.yaw_index), grid_.pitch_deg(best.pitch_index)));
  }
  return evaluate(grid_.yaw_deg(best.yaw_index), grid_.pitch_deg(best.pitch_index), s);
}

}  // namespace reconplan
