#pragma once
// Keyed random numbers. Every random draw of a trial comes from a key of
// (suite seed, terrain, seed index, trial index) and a named stream ("terrain", "start", "plan", ...),
// never from the policy, so every policy meets the same trial (paired comparison), and results do
// not depend on thread count, batch size or sharding.
//
// The generator (xoshiro256**) and the distributions are written here rather than taken from
// <random>: std::uniform_real_distribution and std::normal_distribution are implementation-defined,
// and results files must be bit-identical across standard libraries.
#include <cstdint>
#include <string>
#include <string_view>

namespace gecco {

/// Identifies one trial independently of the policy that runs it.
struct TrialKey {
  std::uint64_t suite_seed = 0;
  std::string terrain;
  std::uint32_t seed_index = 0;
  std::uint32_t trial_index = 0;

  /// A 64-bit digest of all four fields (stable across platforms and releases).
  std::uint64_t hash() const;
  /// "terrain/s<seed>/t<trial>", for logs and file names.
  std::string str() const;
  bool operator==(const TrialKey& o) const {
    return suite_seed == o.suite_seed && terrain == o.terrain && seed_index == o.seed_index &&
           trial_index == o.trial_index;
  }
};

/// 64-bit FNV-1a of a string, for deriving stream seeds from names.
std::uint64_t hashString(std::string_view s);
/// SplitMix64 finaliser: a bijective mix of 64 bits.
std::uint64_t mix64(std::uint64_t x);

class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  /// The stream `stream` of trial `key`: independent of every other stream of the same key.
  static Rng forKey(const TrialKey& key, std::string_view stream);

  std::uint64_t nextU64();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform integer in [lo, hi] (inclusive), without modulo bias.
  std::int64_t uniformInt(std::int64_t lo, std::int64_t hi);
  /// Normal(mean, stddev) by the Box-Muller transform.
  double normal(double mean, double stddev);
  bool bernoulli(double p);
  /// A new generator derived from this one's state and a name (does not advance this one).
  Rng split(std::string_view stream) const;

 private:
  std::uint64_t s_[4];
};

}  // namespace gecco
