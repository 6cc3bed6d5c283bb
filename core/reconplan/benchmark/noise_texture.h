#pragma once
// A solid 3D procedural texture for the rendered benchmark images (paper §5.2, the "noise"
// variant): fractal value noise evaluated at the surface point itself, so every surface gets rich,
// non-repeating texture at a constant world resolution, whatever its UV layout or triangle size.
// Lattice values come from an integer hash of the cell, so the texture is reproducible across
// runs, thread counts and platforms for a given seed.
#include <cstdint>

#include "reconplan/geometry/types.h"

namespace reconplan {

struct NoiseTextureOptions {
  double base_period_m = 4.0;   ///< wavelength of the coarsest octave
  int octaves = 7;              ///< each halves the wavelength (7: 4 m down to 6 cm)
  double persistence = 0.6;     ///< amplitude ratio of successive octaves
  std::uint64_t seed = 1;
};

class NoiseTexture {
 public:
  /// Throws ConfigError for a non-positive period, octaves outside [1, 24] or persistence outside (0, 1].
  explicit NoiseTexture(const NoiseTextureOptions& options = {});
  /// Value in [0, 1] at a world point (metres).
  double value(const Vec3d& p) const;
  /// Single-octave value noise in [0, 1] at lattice coordinates (exposed for tests).
  double lattice_noise(const Vec3d& q, std::uint64_t octave) const;

 private:
  NoiseTextureOptions options_;
  double normalisation_ = 1.0;
};

}  // namespace reconplan
