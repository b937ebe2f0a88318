facies_add_benchmark(NAME io SOURCES core/io_bench.cc DEPS facies::model tinyobjloader::tinyobjloader)
facies_add_benchmark(NAME deform SOURCES rig/deform_bench.cc DEPS facies::rig)
facies_add_benchmark(NAME timeline SOURCES anim/timeline_bench.cc DEPS facies::anim)
facies_add_benchmark(NAME render SOURCES render/render_bench.cc DEPS facies::render facies::model)
