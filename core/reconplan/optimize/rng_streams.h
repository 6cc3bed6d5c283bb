#pragma once
// Independent random streams derived from the config seed, so that every random choice of the
// optimizers is a function of (seed, purpose, view id, round) and never of the thread schedule.
#include <cstdint>
#include <random>

namespace reconplan {

/// SplitMix64 finaliser: a bijective mixing of 64 bits.
constexpr std::uint64_t mix_bits(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Stream purposes, so that e.g. the set selection of round r and the search of view r differ.
enum class StreamPurpose : std::uint64_t { SetSelection = 1, ViewCreation = 2, ViewRound = 3, Adaptation = 4 };

inline std::mt19937_64 derive_stream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t a,
                                     std::uint64_t b = 0) {
  std::uint64_t s = mix_bits(seed ^ mix_bits(static_cast<std::uint64_t>(purpose)));
  s = mix_bits(s ^ mix_bits(a + 0x632BE59BD9B4E019ull));
  s = mix_bits(s ^ mix_bits(b + 0x85157AF5ull));
  std::seed_seq seq{static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(s >> 32)};
  return std::mt19937_64(seq);
}

}  // namespace reconplan
