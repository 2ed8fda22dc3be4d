// Pins Rng's draws bit for bit, as random.hpp promises.
//
// Every seeded result of gaitgen starts here: the learner's random centres and phases, a random
// CPG start, random kicks, observation noise and rough terrain are all drawn from an Rng. The numbers below
// were recorded from this implementation (seeds 1 and 42) and are compared exactly. If one of them
// changes, every seeded run changes with it: the README's tables, the robustness baselines, the
// perf-gate workloads and any results.json someone kept to reproduce. Such a change is a change of
// the engine's definition and needs a commit that says so and refreshes what depends on it; it is
// never a tolerance to widen here.
//
// NextSeed and Uniform01 are integer arithmetic and an exact scale by 2^-53, the same on every
// platform. Uniform adds one multiply and one add, each rounded on its own; a build that fuses them
// into an FMA (-march with FMA and floating-point contraction) would move its last bit, and this
// test would say so. Normal goes through std::log, std::sqrt and
// std::cos; the values below are glibc's (x86-64). A C library whose log or cos rounds differently
// in the last bit would fail `NormalDrawsArePinned`, which is the point: it tells that the
// promise of identical runs across platforms does not hold there.

#include "gaitgen/core/random.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

namespace gaitgen {
namespace {

constexpr int kDraws = 5;

template <class Draw>
std::array<double, kDraws> FirstDraws(std::uint64_t seed, Draw draw) {
  Rng rng(seed);
  std::array<double, kDraws> out{};
  for (double& x : out) x = draw(rng);
  return out;
}

// EXPECT_EQ on doubles compares exactly (operator==), which is what a pin needs; hexadecimal
// literals state every bit of the recorded value.
void ExpectSame(const std::array<double, kDraws>& got, const std::array<double, kDraws>& want) {
  for (int i = 0; i < kDraws; ++i) EXPECT_EQ(got[i], want[i]) << "draw " << i << ": got " << std::hexfloat << got[i];
}

TEST(Rng, EngineIsTheStandardMersenneTwister) {
  // The C++ standard fixes mt19937_64's 10000th output from the default seed 5489
  // ([rand.predef]); NextSeed returns the engine's raw outputs.
  Rng rng(5489);
  for (int i = 0; i < 9999; ++i) rng.NextSeed();
  EXPECT_EQ(rng.NextSeed(), 9981545732273789042ull);
}

TEST(Rng, NextSeedDrawsArePinned) {
  Rng a(1);
  const std::array<std::uint64_t, kDraws> want1 = {0x2245bd5fbb686f68ull, 0x22eb92502318fa4eull, 0x7382d1e77ae6459aull,
                                                   0x0561d8057935c08eull, 0x59d47572ecfc6738ull};
  for (int i = 0; i < kDraws; ++i) EXPECT_EQ(a.NextSeed(), want1[i]) << "seed 1, draw " << i;
  Rng b(42);
  const std::array<std::uint64_t, kDraws> want42 = {0xc151df7d6ee5e2d6ull, 0xa3978fb9b92502a8ull, 0xc08c967f0e5e7b0aull,
                                                    0x22e2c43f8a1ad34eull, 0xe73ca28e4d361955ull};
  for (int i = 0; i < kDraws; ++i) EXPECT_EQ(b.NextSeed(), want42[i]) << "seed 42, draw " << i;
}

TEST(Rng, Uniform01DrawsArePinned) {
  const auto draw = [](Rng& r) { return r.Uniform01(); };
  ExpectSame(FirstDraws(1, draw),
             {0x1.122deafddb434p-3, 0x1.175c928118c7cp-3, 0x1.ce0b479deb99p-2, 0x1.5876015e4d7p-6, 0x1.6751d5cbb3f18p-2});
  ExpectSame(FirstDraws(42, draw),
             {0x1.82a3befaddcbcp-1, 0x1.472f1f73724ap-1, 0x1.81192cfe1cbcfp-1, 0x1.171621fc50d68p-3, 0x1.ce79451c9a6c3p-1});
}

TEST(Rng, Uniform01IsTheTop53BitsOfTheEngineOutput) {
  // The definition, not only its values: (x >> 11) · 2^−53, so [0, 1) with 53 random bits.
  Rng bits(42), uniform(42);
  for (int i = 0; i < 1000; ++i) {
    const double want = static_cast<double>(bits.NextSeed() >> 11) * 0x1.0p-53;
    ASSERT_EQ(uniform.Uniform01(), want) << "draw " << i;
  }
}

TEST(Rng, UniformDrawsArePinned) {
  // Uniform(−0.5, 0.5): the box the Matsuoka learner's centres start in.
  const auto draw = [](Rng& r) { return r.Uniform(-0.5, 0.5); };
  ExpectSame(FirstDraws(1, draw),
             {-0x1.76e90a81125e6p-2, -0x1.7451b6bf739c2p-2, -0x1.8fa5c310a338p-5, -0x1.ea789fea1b29p-2, -0x1.315c5468981dp-3});
  ExpectSame(FirstDraws(42, draw),
             {0x1.05477df5bb978p-2, 0x1.1cbc7dcdc928p-3, 0x1.023259fc3979ep-2, -0x1.7474ef01d794cp-2, 0x1.9cf28a3934d86p-2});
}

TEST(Rng, NormalDrawsArePinned) {
  // Box–Muller: each Normal consumes two Uniform01 draws.
  const auto draw = [](Rng& r) { return r.Normal(); };
  ExpectSame(FirstDraws(1, draw),
             {0x1.676a93ccea5p-2, 0x1.16007c53e018dp+0, 0x1.94108d1f8799fp-1, 0x1.01c9a344df5dfp+0, -0x1.b7153fc0ca37bp-1});
  ExpectSame(FirstDraws(42, draw),
             {-0x1.13c1b5ffc24acp+0, 0x1.183273ea220c2p+0, 0x1.cb7388d1af94dp+0, -0x1.d3021182b3742p-1, -0x1.3c0fd70de384bp-1});
}

TEST(Rng, DrawsShareOneStreamInCallOrder) {
  // Mixed calls consume the same engine in the order they are made: a Normal takes two
  // uniforms, so the uniform after it is the engine's third output.
  Rng mixed(1);
  const double n = mixed.Normal();
  const double u = mixed.Uniform01();
  Rng plain(1);
  plain.NextSeed();
  plain.NextSeed();
  EXPECT_EQ(n, 0x1.676a93ccea5p-2);
  EXPECT_EQ(u, static_cast<double>(plain.NextSeed() >> 11) * 0x1.0p-53);
  EXPECT_EQ(u, 0x1.ce0b479deb99p-2);
}

}  // namespace
}  // namespace gaitgen
