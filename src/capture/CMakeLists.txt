facies_add_library(NAME capture
  SOURCES
    bundle_adjustment.cc
    calibration.cc
    camera.cc
    capture_project.cc
    face_fit.cc
    texture.cc
    triangulation.cc
    two_photo.cc
  PUBLIC_DEPS facies::core facies::model Eigen3::Eigen
  PRIVATE_DEPS Ceres::ceres $<BUILD_INTERFACE:facies_internal> nlohmann_json::nlohmann_json)
