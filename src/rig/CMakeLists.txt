facies_add_library(NAME rig
  SOURCES
    blendshapes.cc
    example_shapes.cc
    expressions.cc
    eye_rig.cc
    face_regions.cc
    landmark_fit.cc
    pose_catalog.cc
    muscle_models.cc
    muscles/lee.cc
    muscles/linear.cc
    muscles/muscle_kind.cc
    muscles/roll.cc
    muscles/sheet.cc
    muscles/sphincter.cc
    rig.cc
    rig_params.cc
    rig_spec.cc
    shape_metrics.cc
  PUBLIC_DEPS facies::core facies::model
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
