#pragma once
// Per-stream random engines keyed by (seed, stream index), independent of scheduling, and the normal quantile that
// turns a hashed uniform deviate into a normal one.
#include <cstdint>
#include <boost/random/mersenne_twister.hpp>

namespace saltation {

using Engine = boost::random::mt19937_64;

// SplitMix64 finaliser: decorrelates nearby (seed, index) pairs before seeding.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream_index);

// The engine for one stream: a given (seed, index) always yields the same sequence.
Engine make_stream(std::uint64_t seed, std::uint64_t stream_index);

// The standard normal quantile at probability 1/2 + q, |q| < 1/2: Wichura's (1988) algorithm AS 241 (PPND16),
// relative error about 1e-16; from q rather than p so that both tails keep their digits.
double centred_normal_quantile(double q);

}  // namespace saltation
