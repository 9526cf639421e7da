#pragma once
// The kernels bench_lane_math times and compares: one entry per library and instruction set.
#include <cstddef>
#include <new>
#include <vector>

namespace bench {
// The allocator of the benchmark's buffers: 64-byte aligned, as the engine's lanes are.
template <class T>
struct Aligned {
  using value_type = T;
  Aligned() = default;
  template <class U>
  Aligned(const Aligned<U>&) {}  // NOLINT
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64))); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(64)); }
  bool operator==(const Aligned&) const { return true; }
  bool operator!=(const Aligned&) const { return false; }
};
using Buffer = std::vector<double, Aligned<double>>;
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
