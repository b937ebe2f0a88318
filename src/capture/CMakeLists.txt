facies_add_library(NAME capture
  SOURCES
    bundle_adjustment.cc
    calibration.cc
    camera.cc
    triangulation.cc
    two_photo.cc
  PUBLIC_DEPS facies::core Eigen3::Eigen
  PRIVATE_DEPS Ceres::ceres)
