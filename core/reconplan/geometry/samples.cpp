// Area-uniform stratified surface sampling (paper §4.3).
//
// Each triangle of area A gets n = floor(A·d) samples plus one more with probability frac(A·d).
// The n samples are stratified: the triangle is cut into m² congruent sub-triangles (m = ⌈√n⌉,
// a barycentric grid of step 1/m), n of them are chosen at random without replacement and each
// gets one uniformly jittered sample. Every sub-triangle is chosen with the same probability, so
// the density stays uniform while no two samples share a stratum.
//
// Sample area (the m² a sample stands for): A/n where A·d ≥ 1, which makes the areas of a triangle
// sum to its area exactly; 1/d for triangles with A·d < 1 (n is 0 or 1 there), which keeps the sum
// unbiased on finely tessellated meshes, where A/1 would undercount the triangles left unsampled.
//
// Determinism: every triangle draws from its own random stream derived from (seed, triangle id),
// and output slots come from a prefix sum of the counts, so the result does not depend on how TBB
// splits the work.
#include "reconplan/geometry/samples.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

/// SplitMix64 (Steele et al. 2014): a tiny, well-mixed generator whose state is a counter, so a
/// stream per triangle costs nothing to create.
class TriangleRng {
 public:
  TriangleRng(std::uint64_t seed, std::uint64_t triangle)
      : state_(mix(seed ^ mix(triangle + 0x632be59bd9b4e019ull))) {}
  std::uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ull;
    return mix(state_);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [0, n), n > 0 (the modulo bias is below 2⁻³⁰ for the n used here).
  std::uint64_t below(std::uint64_t n) { return next() % n; }

 private:
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

// The first draw of a triangle's stream decides the fractional sample; both passes make it.
std::uint64_t sample_count(double expected, TriangleRng& rng) {
  const double whole = std::floor(expected);
  const double extra = rng.uniform() < expected - whole ? 1.0 : 0.0;
  return static_cast<std::uint64_t>(whole + extra);
}

struct TriangleGeometry {
  Vec3d a, ab, ac;  // vertex 0 and the two edges
  double area = 0.0;
  Vec3f normal = Vec3f::Zero();
};

TriangleGeometry triangle_geometry(const TriangleMesh& mesh, std::size_t i) {
  const Vec3i& t = mesh.triangles[i];
  TriangleGeometry g;
  g.a = mesh.vertices[t[0]].cast<double>();
  g.ab = mesh.vertices[t[1]].cast<double>() - g.a;
  g.ac = mesh.vertices[t[2]].cast<double>() - g.a;
  g.area = triangle_area(mesh, i);
  g.normal = triangle_normal(mesh, i);
  if (g.normal.isZero()) g.area = 0.0;  // degenerate: no samples
  return g;
}

/// Chooses `skip` distinct strata out of `total` (Floyd's algorithm), sorted.
std::vector<std::uint64_t> strata_to_skip(std::uint64_t total, std::uint64_t skip,
                                          TriangleRng& rng) {
  std::vector<std::uint64_t> chosen;
  chosen.reserve(skip);
  for (std::uint64_t j = total - skip; j < total; ++j) {
    const std::uint64_t candidate = rng.below(j + 1);
    const bool taken = std::find(chosen.begin(), chosen.end(), candidate) != chosen.end();
    chosen.push_back(taken ? j : candidate);
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

/// Writes the n stratified samples of one triangle into positions[0..n).
void place_samples(const TriangleGeometry& g, std::uint64_t n, TriangleRng& rng, Vec3f* positions) {
  const auto m = static_cast<std::uint64_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  const std::uint64_t strata = m * m;
  // n > (m-1)², so at most 2m-1 strata are skipped: cheap to pick and to look up.
  const std::vector<std::uint64_t> skipped = strata_to_skip(strata, strata - n, rng);
  const double step = 1.0 / static_cast<double>(m);
  std::uint64_t stratum = 0, written = 0;
  std::size_t next_skip = 0;
  const auto emit = [&](double s, double t) {
    const bool skip = next_skip < skipped.size() && skipped[next_skip] == stratum;
    ++stratum;
    if (skip) {
      ++next_skip;
      return;
    }
    positions[written++] = (g.a + (s * step) * g.ab + (t * step) * g.ac).cast<float>();
  };
  // Grid cell (p, q) in units of the step: the "up" sub-triangle (p,q),(p+1,q),(p,q+1) exists for
  // p+q ≤ m-1, the "down" one (p+1,q),(p,q+1),(p+1,q+1) for p+q ≤ m-2. Together: m² strata.
  for (std::uint64_t p = 0; p < m; ++p) {
    for (std::uint64_t q = 0; p + q < m; ++q) {
      double r1 = rng.uniform(), r2 = rng.uniform();
      if (r1 + r2 > 1.0) {  // fold the unit square onto the triangle
        r1 = 1.0 - r1;
        r2 = 1.0 - r2;
      }
      const auto pd = static_cast<double>(p), qd = static_cast<double>(q);
      emit(pd + r1, qd + r2);
      if (p + q + 1 < m) {
        double d1 = rng.uniform(), d2 = rng.uniform();
        if (d1 + d2 > 1.0) {
          d1 = 1.0 - d1;
          d2 = 1.0 - d2;
        }
        emit(pd + 1.0 - d2, qd + 1.0 - d1);
      }
    }
  }
}

// Beyond this the sample arrays alone need tens of GB: certainly a wrong density or unit.
constexpr std::uint64_t kMaxSamples = 400'000'000;
// Bytes per sample of the sample arrays (32) and a backend's per-sample state, the estimate the
// guard reports.
constexpr double kBytesPerSample = 32.0 + 64.0;

}  // namespace

namespace {

/// False if the selection leaves the whole triangle out (not a target, or its box misses the area).
bool triangle_selected(const TriangleMesh& mesh, std::size_t i, const SampleSelection& selection) {
  if (selection.triangles && (i >= selection.triangles->size() || (*selection.triangles)[i] == 0)) return false;
  if (selection.area_bounds.isEmpty()) return true;
  Eigen::AlignedBox2d box;
  for (int k = 0; k < 3; ++k) box.extend(mesh.vertices[mesh.triangles[i][k]].head<2>().cast<double>());
  return box.intersects(selection.area_bounds);
}

}  // namespace

SampleSet sample_surface(const TriangleMesh& mesh, double density_per_m2, std::uint64_t seed,
                         const SampleSelection& selection) {
  if (!(std::isfinite(density_per_m2) && density_per_m2 > 0.0)) {
    std::ostringstream s;
    s << "sample density must be a positive finite number of samples per m² (got "
      << density_per_m2 << ")";
    throw ConfigError(s.str());
  }
  const std::size_t num_triangles = mesh.triangles.size();
  // Degenerate (and non-finite) triangles simply get no samples; bad indices are a broken mesh.
  const auto num_vertices = static_cast<long long>(mesh.vertices.size());
  for (std::size_t i = 0; i < num_triangles; ++i) {
    const Vec3i& t = mesh.triangles[i];
    if (t.minCoeff() < 0 || t.maxCoeff() >= num_vertices) {
      throw InputError("sampled mesh: triangle " + std::to_string(i) +
                       " has a vertex index out of range (the mesh has " +
                       std::to_string(num_vertices) + " vertices)");
    }
  }

  std::vector<std::uint64_t> counts(num_triangles);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, num_triangles),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        TriangleRng rng(seed, i);
                        counts[i] = triangle_selected(mesh, i, selection)
                                        ? sample_count(triangle_geometry(mesh, i).area * density_per_m2, rng)
                                        : 0;
                      }
                    });

  std::vector<std::uint64_t> offsets(num_triangles + 1, 0);
  for (std::size_t i = 0; i < num_triangles; ++i) offsets[i + 1] = offsets[i] + counts[i];
  const std::uint64_t total = offsets.back();
  if (total > kMaxSamples) {
    double area = 0.0;
    for (std::size_t i = 0; i < num_triangles; ++i)
      if (counts[i] > 0) area += triangle_area(mesh, i);
    std::ostringstream s;
    s.precision(3);
    s << "sampling.density_per_m2: " << area / 1e6 << " km² to sample at " << density_per_m2 << " samples/m² gives "
      << static_cast<double>(total) << " samples, about "
      << static_cast<double>(total) * kBytesPerSample / double(1ull << 30) << " GiB for the samples and their "
      << "observations (limit " << static_cast<double>(kMaxSamples) << " samples); lower sampling.density_per_m2"
      << (selection.restricts() ? "" : ", or set an area of interest (proxy.area_of_interest or proxy.target_buffer_m)");
    throw ConfigError(s.str());
  }

  SampleSet samples;
  samples.positions.resize(total);
  samples.normals.resize(total);
  samples.areas.resize(total);
  samples.triangles.resize(total);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, num_triangles),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        const std::uint64_t n = counts[i];
                        if (n == 0) continue;
                        TriangleRng rng(seed, i);
                        const TriangleGeometry g = triangle_geometry(mesh, i);
                        const double expected = g.area * density_per_m2;
                        sample_count(expected, rng);  // replay the first draw
                        const std::uint64_t first = offsets[i];
                        place_samples(g, n, rng, &samples.positions[first]);
                        const double area = expected >= 1.0 ? g.area / static_cast<double>(n)
                                                             : 1.0 / density_per_m2;
                        std::fill_n(&samples.normals[first], n, g.normal);
                        std::fill_n(&samples.areas[first], n, static_cast<float>(area));
                        std::fill_n(&samples.triangles[first], n, static_cast<std::uint32_t>(i));
                      }
                    });
  if (selection.inside_area)
    retain_samples(samples, [&](std::size_t k) { return selection.inside_area(samples.positions[k].head<2>().cast<double>()); });
  return samples;
}

std::size_t retain_samples(SampleSet& samples, const std::function<bool(std::size_t)>& keep) {
  std::size_t kept = 0;
  const std::size_t total = samples.size();
  for (std::size_t k = 0; k < total; ++k) {
    if (!keep(k)) continue;
    samples.positions[kept] = samples.positions[k];
    samples.normals[kept] = samples.normals[k];
    samples.areas[kept] = samples.areas[k];
    samples.triangles[kept] = samples.triangles[k];
    ++kept;
  }
  samples.positions.resize(kept);
  samples.normals.resize(kept);
  samples.areas.resize(kept);
  samples.triangles.resize(kept);
  return total - kept;
}

}  // namespace reconplan
