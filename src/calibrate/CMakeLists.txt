facies_add_library(NAME calibrate
  SOURCES
    rig_calibration.cc
  PUBLIC_DEPS facies::core facies::rig
  PRIVATE_DEPS Ceres::ceres)
