#pragma once
// The generator's random numbers. std::mt19937_64's output sequence is fixed by the standard,
// but std::uniform_real_distribution, std::normal_distribution etc. are not, so every
// distribution here is our own: the same seed gives the same dataset with any standard library.
#include <cstdint>
#include <random>
#include <vector>

namespace gts::synth {

// splitmix64 finaliser: a good 64-bit mix used to derive independent sub-seeds.
std::uint64_t mixSeed(std::uint64_t a, std::uint64_t b);
std::uint64_t mixSeed(std::uint64_t a, std::uint64_t b, std::uint64_t c);
std::uint64_t mixSeed(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d);

// Stream tags, so that e.g. object 3 and scene 3 never share a sub-seed.
enum class Stream : std::uint64_t {
  Object = 0x6f626a,
  Imposter = 0x696d70,
  TrainingView = 0x747276,
  Scene = 0x73636e,
  View = 0x766965,
};
inline std::uint64_t tag(Stream s) {
  return static_cast<std::uint64_t>(s);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t next() { return engine_(); }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [lo, hi] (inclusive), unbiased by rejection.
  int uniformInt(int lo, int hi);
  bool chance(double p) { return uniform() < p; }
  // Standard normal by the Box-Muller transform (one value per call; no hidden state so a
  // stream's values do not depend on how many were drawn before a copy was made).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  // An index drawn with probability proportional to weights[i].
  int weighted(const std::vector<double>& weights);
  template <class T>
  const T& pick(const std::vector<T>& items) {
    return items[uniformInt(0, static_cast<int>(items.size()) - 1)];
  }
  template <class T>
  void shuffle(std::vector<T>& items) {  // Fisher-Yates with our own uniformInt
    for (int i = static_cast<int>(items.size()) - 1; i > 0; --i)
      std::swap(items[i], items[uniformInt(0, i)]);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace gts::synth
