// bench_lane_math's kernels for AVX-512F, 8 lanes (CMakeLists.txt: the flags of src/flight/lanes_w8.cpp).
#define SALTATION_KERNEL_WIDTH 8
#define SALTATION_KERNEL_NS kernels_avx512
#include "lane_math_kernels.hpp"

std::vector<bench::Kernel> kernels_avx512::kernels() { return table(); }
