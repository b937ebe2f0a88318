# The library's private headers shared across modules (src/internal/facies_internal/: the JSON
# field reader, compiled into core). Build-tree only: never installed, so no public header and
# no installed target depends on it; each module links it privately.
add_library(facies_internal INTERFACE)
target_include_directories(facies_internal INTERFACE ${PROJECT_SOURCE_DIR}/src/internal)
target_link_libraries(facies_internal INTERFACE nlohmann_json::nlohmann_json)

facies_add_library(NAME core
  SOURCES
    adjacency.cc
    bounding_box.cc
    camera.cc
    check.cc
    data_dir.cc
    file.cc
    json_fields.cc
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
    io/gltf_morph_targets.cc
    io/image.cc
    io/mesh_io.cc
    io/metadata.cc
    io/obj.cc
    io/ply.cc
  PUBLIC_DEPS Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS $<BUILD_INTERFACE:facies_internal> nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader
    nanoflann::nanoflann PkgConfig::STB)
# The installed data relative to the installed programs (../share/facies): an installed facies
# looks there first, so that a moved prefix (a Debian package, dpkg -x) finds its own data.
file(RELATIVE_PATH facies_data_dir_from_bin "${CMAKE_INSTALL_FULL_BINDIR}" "${FACIES_INSTALL_DATA_DIR}")
target_compile_definitions(facies_core PRIVATE
  FACIES_SOURCE_DATA_DIR="${FACIES_SOURCE_DATA_DIR}"
  FACIES_INSTALL_DATA_DIR="${FACIES_INSTALL_DATA_DIR}"
  FACIES_DATA_DIR_FROM_BIN="${facies_data_dir_from_bin}")
