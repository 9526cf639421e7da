#pragma once
// The kernels bench_lane_math times and compares: one entry per library and instruction set.
#include <cstddef>
#include <vector>

namespace bench {
using Fn = void (*)(const double* x, double* y, std::size_t n);
struct Kernel {
  const char* library;
  Fn exp, log;
};
}  // namespace bench

namespace kernels_avx2 {
std::vector<bench::Kernel> kernels();
}
namespace kernels_avx512 {
std::vector<bench::Kernel> kernels();
}
