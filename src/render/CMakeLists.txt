facies_add_library(NAME render
  SOURCES
    animation_video.cc
    appearance.cc
    contact_sheet.cc
    cpu_kernels_avx2.cc
    cpu_kernels_sse2.cc
    cpu_kernels_sse41.cc
    cpu_renderer.cc
    egl_context.cc
    face_paint.cc
    framing.cc
    gl_renderer.cc
    renderer.cc
    scene.cc
    video_writer.cc
    worker_pool.cc
    vertex_paint.cc
  PUBLIC_DEPS facies::core facies::rig facies::anim
  PRIVATE_DEPS PkgConfig::EPOXY PkgConfig::STB Threads::Threads ${CMAKE_DL_LIBS})

# The CPU rasterizer's kernels, one build per instruction set (chosen at run time). No FMA and
# no contraction anywhere, so that every build computes the same bits; -Wno-psabi: the vector
# types' calling convention differs between the builds, which stay inside their own file.
set(kernel_flags -ffp-contract=off -fno-math-errno -Wno-psabi)
set_source_files_properties(cpu_kernels_sse2.cc PROPERTIES COMPILE_OPTIONS "${kernel_flags}")
set_source_files_properties(cpu_kernels_sse41.cc PROPERTIES
  COMPILE_OPTIONS "${kernel_flags};-msse4.1")
set_source_files_properties(cpu_kernels_avx2.cc PROPERTIES
  COMPILE_OPTIONS "${kernel_flags};-mavx2;-mno-fma")
