// The observation lists against a plain model (one std::vector per sample) under the optimizer's
// pattern of use: views removed and added again in a random order, lists that outgrow their slot,
// and the in-place compactions this triggers. Every list must keep exactly the model's rays in
// the model's order (the objective's sums depend on it).
#include "observation_store.h"

#include <random>

#include <gtest/gtest.h>

namespace reconplan::cpu {
namespace {

ObservationRay ray(std::uint32_t view, std::uint32_t sample) {
  return ObservationRay(0.001f * static_cast<float>(sample % 500), 0.0f, 1.0f + 0.5f * view, view);
}

void expect_equal(const ObservationStore& store, const std::vector<std::vector<std::uint32_t>>& model) {
  std::size_t total = 0;
  for (std::uint32_t s = 0; s < model.size(); ++s) {
    const auto list = store.list(s);
    ASSERT_EQ(list.size(), model[s].size()) << "sample " << s;
    for (std::size_t k = 0; k < list.size(); ++k) {
      ASSERT_EQ(list[k].view, model[s][k]) << "sample " << s << " position " << k;
      ASSERT_EQ(list[k].distance_m, ray(model[s][k], s).distance_m);
    }
    total += list.size();
  }
  EXPECT_EQ(store.num_rays(), total);
}

TEST(ObservationStore, ListsMatchAModelThroughMovesAndInPlaceCompactions) {
  constexpr std::uint32_t kSamples = 3000, kViews = 60;
  std::mt19937 rng(7);
  // Each view sees a random window of samples (overlapping, as neighbouring views do).
  std::vector<std::vector<std::uint32_t>> seen(kViews);
  auto window = [&](std::uint32_t view) {
    std::vector<std::uint32_t> samples;
    const std::uint32_t start = rng() % kSamples, length = 50 + rng() % 400;
    for (std::uint32_t k = 0; k < length; ++k) samples.push_back((start + k) % kSamples);
    std::sort(samples.begin(), samples.end());
    samples.erase(std::unique(samples.begin(), samples.end()), samples.end());
    (void)view;
    return samples;
  };
  for (std::uint32_t v = 0; v < kViews; ++v) seen[v] = window(v);
  ObservationStore store;
  store.build(kSamples, seen, [&](std::size_t v) {
    std::vector<ObservationRay> rays;
    for (std::uint32_t s : seen[v]) rays.push_back(ray(static_cast<std::uint32_t>(v), s));
    return rays;
  });
  std::vector<std::vector<std::uint32_t>> model(kSamples);
  for (std::uint32_t v = 0; v < kViews; ++v)
    for (std::uint32_t s : seen[v]) model[s].push_back(v);
  expect_equal(store, model);

  // Moves: remove a view, add it back seeing another window (lists grow past their slot).
  for (int move = 0; move < 600; ++move) {
    const std::uint32_t v = rng() % kViews;
    store.remove(seen[v], v);
    for (std::uint32_t s : seen[v]) model[s].erase(std::find(model[s].begin(), model[s].end(), v));
    seen[v] = window(v);
    std::vector<ObservationRay> rays;
    for (std::uint32_t s : seen[v]) rays.push_back(ray(v, s));
    store.add(seen[v], rays);
    for (std::uint32_t s : seen[v]) model[s].push_back(v);
    if (move % 50 == 0) expect_equal(store, model);
  }
  expect_equal(store, model);
  EXPECT_GT(store.relocations(), 0u);
  EXPECT_GT(store.compactions(), 0u) << "the test must reach the compaction path";
  // The rays of one view are found in every list it is in.
  const std::vector<ObservationRay> rays = store.rays_of(seen[3], 3);
  for (const ObservationRay& r : rays) EXPECT_EQ(r.view, 3u);
}

TEST(ObservationStore, ReleaseFreesEverything) {
  ObservationStore store;
  std::vector<std::vector<std::uint32_t>> seen{{0, 1, 2}, {1, 2}};
  store.build(3, seen, [&](std::size_t v) {
    std::vector<ObservationRay> rays;
    for (std::uint32_t s : seen[v]) rays.push_back(ray(static_cast<std::uint32_t>(v), s));
    return rays;
  });
  EXPECT_EQ(store.num_rays(), 5u);
  store.release();
  EXPECT_EQ(store.num_rays(), 0u);
  EXPECT_EQ(store.ray_bytes(), 0u);
  EXPECT_EQ(store.index_bytes(), 0u);
}

}  // namespace
}  // namespace reconplan::cpu
