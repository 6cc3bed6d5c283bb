#include "reconplan/benchmark/noise_texture.h"

#include <cmath>
#include <string>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

/// SplitMix64 finaliser: a well-mixed 64-bit hash.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double lattice_value(std::int64_t i, std::int64_t j, std::int64_t k, std::uint64_t salt) {
  std::uint64_t h = mix(salt);
  h = mix(h ^ static_cast<std::uint64_t>(i));
  h = mix(h ^ static_cast<std::uint64_t>(j));
  h = mix(h ^ static_cast<std::uint64_t>(k));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
}

/// Quintic fade: C2-continuous interpolation, no visible lattice creases in the shading.
double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

}  // namespace

NoiseTexture::NoiseTexture(const NoiseTextureOptions& options) : options_(options) {
  if (!(options.base_period_m > 0.0) || !std::isfinite(options.base_period_m)) {
    throw ConfigError("noise texture: base_period_m = " + std::to_string(options.base_period_m) + " must be positive");
  }
  if (options.octaves < 1 || options.octaves > 24) {
    throw ConfigError("noise texture: octaves = " + std::to_string(options.octaves) + " must lie in [1, 24]");
  }
  if (!(options.persistence > 0.0 && options.persistence <= 1.0)) {
    throw ConfigError("noise texture: persistence = " + std::to_string(options.persistence) + " must lie in (0, 1]");
  }
  double sum = 0.0, amplitude = 1.0;
  for (int o = 0; o < options.octaves; ++o, amplitude *= options.persistence) sum += amplitude;
  normalisation_ = 1.0 / sum;
}

double NoiseTexture::lattice_noise(const Vec3d& q, std::uint64_t octave) const {
  const double fx = std::floor(q.x()), fy = std::floor(q.y()), fz = std::floor(q.z());
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy), k = static_cast<std::int64_t>(fz);
  const double tx = fade(q.x() - fx), ty = fade(q.y() - fy), tz = fade(q.z() - fz);
  const std::uint64_t salt = options_.seed * 0x100000001B3ull + octave;
  const auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const auto c = [&](int di, int dj, int dk) { return lattice_value(i + di, j + dj, k + dk, salt); };
  const double x00 = lerp(c(0, 0, 0), c(1, 0, 0), tx), x10 = lerp(c(0, 1, 0), c(1, 1, 0), tx);
  const double x01 = lerp(c(0, 0, 1), c(1, 0, 1), tx), x11 = lerp(c(0, 1, 1), c(1, 1, 1), tx);
  return lerp(lerp(x00, x10, ty), lerp(x01, x11, ty), tz);
}

double NoiseTexture::value(const Vec3d& p) const {
  double sum = 0.0, amplitude = 1.0, frequency = 1.0 / options_.base_period_m;
  for (int o = 0; o < options_.octaves; ++o) {
    // A per-octave offset keeps the lattices of successive octaves from lining up at the origin.
    const Vec3d offset = Vec3d(0.37, 0.71, 0.13) * o;
    sum += amplitude * lattice_noise(p * frequency + offset, static_cast<std::uint64_t>(o));
    amplitude *= options_.persistence;
    frequency *= 2.0;
  }
  return sum * normalisation_;
}

}  // namespace reconplan
