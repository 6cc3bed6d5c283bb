#include "reconplan/scene/scene_random.h"

#include <gtest/gtest.h>

namespace reconplan::scene {
namespace {

TEST(SceneRandom, UsesTheStandardEngineSequence) {
  // The first output of std::mt19937_64 with its default seed 5489 is fixed by the standard's
  // definition of the engine; the generator's values are pure functions of these outputs.
  SceneRandom random(5489);
  EXPECT_EQ(random.uniform01(), static_cast<double>(14514284786278117030ull >> 11) * 0x1.0p-53);
}

TEST(SceneRandom, DistributionsStayInRangeAndCentred) {
  SceneRandom random(3);
  double sum = 0.0, sum_normal = 0.0, sum_sq = 0.0;
  int counts[5] = {0, 0, 0, 0, 0};
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double u = random.uniform(2.0, 4.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 4.0);
    sum += u;
    const auto k = random.uniform_int(-2, 2);
    ASSERT_GE(k, -2);
    ASSERT_LE(k, 2);
    ++counts[k + 2];
    const double g = random.normal(1.0, 2.0);
    sum_normal += g;
    sum_sq += (g - 1.0) * (g - 1.0);
  }
  EXPECT_NEAR(sum / n, 3.0, 0.02);
  for (int c : counts) EXPECT_NEAR(c, n / 5, 300);
  EXPECT_NEAR(sum_normal / n, 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(sum_sq / n), 2.0, 0.05);
}

TEST(SceneRandom, WeightedIndexFollowsWeightsAndSkipsZeros) {
  SceneRandom random(11);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 10000; ++i) ++counts[random.weighted_index({1.0, 0.0, 3.0})];
  EXPECT_EQ(counts[1], 0);
  EXPECT_NEAR(counts[2] / 10000.0, 0.75, 0.02);
  EXPECT_DOUBLE_EQ(snap(1.0749), 1.05);
  EXPECT_DOUBLE_EQ(snap(-0.026), -0.05);
}

}  // namespace
}  // namespace reconplan::scene
