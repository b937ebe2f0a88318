// The CPU rasterizer's kernels built for SSE2 (see cpu_kernels.inc; flags in CMakeLists.txt).
#define FACIES_ISA sse2
#define FACIES_ISA_NAME "SSE2"
#define FACIES_ISA_KERNELS KernelsSse2
#include "cpu_kernels.inc"
