// The CPU rasterizer's kernels built for AVX2 (see cpu_kernels.inc; flags in CMakeLists.txt).
#define FACIES_ISA avx2
#define FACIES_ISA_NAME "AVX2"
#define FACIES_ISA_KERNELS KernelsAvx2
#include "cpu_kernels.inc"
