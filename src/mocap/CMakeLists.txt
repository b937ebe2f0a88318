# Performance-driven animation (docs/mocap.md): marker and landmark takes, marker sets, the head
# pose, the solve from measurements to rig parameters and the actor's calibration. Eigen only.
facies_add_library(NAME mocap
  SOURCES
    actor_calibration.cc
    c3d.cc
    frame_timeline.cc
    head_pose.cc
    landmark_take.cc
    lip_contact.cc
    marker_csv.cc
    marker_io.cc
    marker_set.cc
    marker_solver.cc
    marker_take.cc
    synthetic_take.cc
    take_filter.cc
    take_solve.cc
    text_cells.cc
    tracking_camera.cc
    trc.cc
  PUBLIC_DEPS facies::core facies::model facies::rig facies::anim Eigen3::Eigen
  PRIVATE_DEPS $<BUILD_INTERFACE:facies_internal> nlohmann_json::nlohmann_json)
