facies_add_library(NAME core
  SOURCES
    adjacency.cc
    bounding_box.cc
    camera.cc
    check.cc
    data_dir.cc
    file.cc
    json_text.cc
    kd_tree.cc
    limits.cc
    mesh.cc
    morph_animation.cc
    names.cc
    roles.cc
    thread_pool.cc
    normals.cc
    triangulation.cc
    io/gltf.cc
    io/image.cc
    io/mesh_io.cc
    io/metadata.cc
    io/obj.cc
    io/ply.cc
  PUBLIC_DEPS Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader
    nanoflann::nanoflann PkgConfig::STB)
target_compile_definitions(facies_core PRIVATE
  FACIES_SOURCE_DATA_DIR="${FACIES_SOURCE_DATA_DIR}"
  FACIES_INSTALL_DATA_DIR="${FACIES_INSTALL_DATA_DIR}")
