// bench_lane_math's kernels for AVX2 + FMA, 4 lanes (CMakeLists.txt: the flags of src/flight/lanes_w4.cpp).
#define SALTATION_KERNEL_WIDTH 4
#define SALTATION_KERNEL_NS kernels_avx2
#include "lane_math_kernels.hpp"

std::vector<bench::Kernel> kernels_avx2::kernels() { return table(); }
