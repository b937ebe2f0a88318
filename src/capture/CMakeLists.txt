facies_add_library(NAME capture
  SOURCES
    bundle_adjustment.cc
    calibration.cc
    capture_documents.cc
    capture_project.cc
    point_triangulation.cc
    reconstruct_head.cc
    texture.cc
    two_photo.cc
  PUBLIC_DEPS facies::core facies::model Eigen3::Eigen
  # reconstruct_head.cc fits the default rig to the head (docs/architecture.md: capture uses rig)
  PRIVATE_DEPS facies::rig Ceres::ceres $<BUILD_INTERFACE:facies_internal> nlohmann_json::nlohmann_json)
