#pragma once
// Analytic objectives and a driver that runs a ViewSearch on them directly (no backend): the
// search's core must converge on smooth functions before it is trusted on the engine.
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "reconplan/optimize/local_search.h"

namespace reconplan::test {

inline double sphere(const Vec3d& x) { return (x - Vec3d(1.0, -2.0, 3.0)).squaredNorm(); }

/// 3D Rosenbrock, minimum 0 at (1, 1, 1).
inline double rosenbrock(const Vec3d& x) {
  double f = 0.0;
  for (int i = 0; i < 2; ++i) f += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
  return f;
}

struct DriveResult {
  Vec3d best = Vec3d::Zero();
  double best_value = std::numeric_limits<double>::infinity();
  std::size_t evaluations = 0;
};

/// Runs `rounds` rounds of the ask/tell protocol; between rounds the "view" moves to the best
/// point found so far, as the scheduler does when a candidate beats the current pose.
inline DriveResult drive(ViewSearch& search, const std::function<double(const Vec3d&)>& f, const Vec3d& start,
                         int rounds, const Airspace* airspace = nullptr) {
  DriveResult r;
  r.best = start;
  r.best_value = f(start);
  for (int round = 0; round < rounds; ++round) {
    std::mt19937_64 rng(1000 + round);
    search.begin_round(r.best, rng);
    bool moved = false;
    for (auto points = search.ask(); !points.empty(); points = search.ask()) {
      std::vector<CandidateCost> costs(points.size());
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double c = airspace ? airspace->clearance(points[i]) : 1e9;
        costs[i].clearance = c;
        costs[i].cost = c > 0 ? f(points[i]) : std::numeric_limits<double>::infinity();
        ++r.evaluations;
        if (costs[i].cost < r.best_value) {
          r.best_value = costs[i].cost;
          r.best = points[i];
          moved = true;
        }
      }
      search.tell(costs);
    }
    search.round_finished(r.best, moved);
  }
  return r;
}

/// The box [lo, hi]³ as an airspace (clearance = distance to the nearest face).
class BoxAirspace final : public Airspace {
 public:
  BoxAirspace(double lo, double hi) : box_(Vec3d::Constant(lo), Vec3d::Constant(hi)) {}
  explicit BoxAirspace(const Box3d& box) : box_(box) {}
  bool is_safe(const Vec3d& p) const override { return clearance(p) > 0.0; }
  double clearance(const Vec3d& p) const override {
    return std::min((p - box_.min()).minCoeff(), (box_.max() - p).minCoeff());
  }
  Box3d bounds() const override { return box_; }
  double ground_height(const Vec2d&) const override { return box_.min().z(); }
  std::string description() const override { return "box"; }

 private:
  Box3d box_;
};

}  // namespace reconplan::test
