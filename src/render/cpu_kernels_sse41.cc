// The CPU rasterizer's kernels built for SSE4.1 (see cpu_kernels.inc; flags in CMakeLists.txt).
#define FACIES_ISA sse41
#define FACIES_ISA_NAME "SSE4.1"
#define FACIES_ISA_KERNELS KernelsSse41
#include "cpu_kernels.inc"
