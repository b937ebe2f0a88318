# Tissue physics: a layered spring-mass skin driven by the rig (docs/physics.md). Eigen's
# sparse Cholesky (header-only) factors the implicit step; nothing else is needed.
facies_add_library(NAME physics
  SOURCES
    physics_config.cc
    tissue_forces.cc
    tissue_mesh.cc
    tissue_options.cc
    tissue_simulation.cc
    tissue_stage.cc
  PUBLIC_DEPS facies::core facies::rig Eigen3::Eigen
  PRIVATE_DEPS $<BUILD_INTERFACE:facies_internal> nlohmann_json::nlohmann_json)
