#include "reconplan/optimize/callback_search.h"

#include <chrono>
#include <stdexcept>

#include <gtest/gtest.h>

#include "analytic_functions.h"

namespace reconplan {
namespace {

/// A callback-driven "library": coordinate descent with a fixed number of evaluations.
class CoordinateDescent final : public CallbackSearch {
 public:
  explicit CoordinateDescent(int evaluations, bool fail = false) : evaluations_(evaluations), fail_(fail) {}
  ~CoordinateDescent() override { stop_worker(); }
  double reach_m(const Vec3d&) const override { return 10.0; }
  std::vector<Vec3d> seen;

 protected:
  void run_round(const Vec3d& start, std::mt19937_64&, const Evaluate& evaluate) override {
    Vec3d x = start;
    double fx = evaluate(x).cost;
    seen.push_back(x);
    double step = 1.0;
    for (int i = 1; i < evaluations_; ++i) {
      if (fail_ && i == 3) throw std::runtime_error("library failure");
      Vec3d y = x;
      y[i % 3] += (i / 3) % 2 ? -step : step;
      const double fy = evaluate(y).cost;
      seen.push_back(y);
      if (fy < fx) { x = y; fx = fy; } else if (i % 6 == 0) step *= 0.5;
    }
  }

 private:
  int evaluations_;
  bool fail_;
};

TEST(CallbackSearch, TurnsCallbacksIntoAskTellOnePointAtATime) {
  CoordinateDescent s(7);
  std::mt19937_64 rng(1);
  s.begin_round(Vec3d(1, 2, 3), rng);
  std::vector<Vec3d> asked;
  for (auto pts = s.ask(); !pts.empty(); pts = s.ask()) {
    ASSERT_EQ(pts.size(), 1u);
    asked.push_back(pts[0]);
    const CandidateCost c{test::sphere(pts[0]), 1.0};
    s.tell(std::span<const CandidateCost>(&c, 1));
  }
  ASSERT_EQ(asked.size(), 7u);
  EXPECT_EQ(asked, s.seen);
  EXPECT_EQ(asked[0], Vec3d(1, 2, 3));
  // A second round works the same way.
  s.begin_round(asked.back(), rng);
  int n = 0;
  for (auto pts = s.ask(); !pts.empty(); pts = s.ask(), ++n) {
    const CandidateCost c{0.0, 1.0};
    s.tell(std::span<const CandidateCost>(&c, 1));
  }
  EXPECT_EQ(n, 7);
}

TEST(CallbackSearch, LibraryErrorsSurfaceFromAsk) {
  CoordinateDescent s(10, /*fail=*/true);
  std::mt19937_64 rng(1);
  s.begin_round(Vec3d::Zero(), rng);
  auto run = [&] {
    for (auto pts = s.ask(); !pts.empty(); pts = s.ask()) {
      const CandidateCost c{1.0, 1.0};
      s.tell(std::span<const CandidateCost>(&c, 1));
    }
  };
  EXPECT_THROW(run(), std::runtime_error);
}

TEST(CallbackSearch, DestroyingMidRoundDoesNotHang) {
  const auto start = std::chrono::steady_clock::now();
  {
    CoordinateDescent s(100);
    std::mt19937_64 rng(1);
    s.begin_round(Vec3d::Zero(), rng);
    auto pts = s.ask();
    ASSERT_EQ(pts.size(), 1u);
  }  // the worker waits for an answer that never comes
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

}  // namespace
}  // namespace reconplan
