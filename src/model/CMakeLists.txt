facies_add_library(NAME model
  SOURCES
    ict_head.cc
    morphable_head.cc
    face_fit.cc
    conformation.cc
    implicit.cc
    marching_cubes.cc
    mesh_voxels.cc
    mesh_distance.cc
    closest_point.cc
    nurbs.cc
    nurbs_fit.cc
    fit_terms.cc
    adaptive_tessellation.cc
    hierarchical_surface.cc
    welded_mesh.cc
    surface_io.cc
  PUBLIC_DEPS facies::core
  PRIVATE_DEPS $<BUILD_INTERFACE:facies_internal> nlohmann_json::nlohmann_json)
