# libFuzzer targets, one per reader (clang only): see docs/architecture.md, "Fuzzing". Each
# has a seed corpus in fuzz/corpus/<reader>/; scripts/test runs each over its corpus plus a
# fixed number of seeded mutations, scripts/fuzz searches open-endedly.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FACIES_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()
set(FACIES_FUZZERS
  obj=facies::core ply=facies::core gltf=facies::core
  rig=facies::rig landmarks=facies::rig example_shapes=facies::rig
  scene=facies::speech timeline=facies::anim arkit_csv=facies::anim
  capture_project=facies::capture surface=facies::model physics_config=facies::physics
  c3d=facies::mocap trc=facies::mocap marker_csv=facies::mocap landmark_take=facies::mocap
  marker_set=facies::mocap
  wav=facies::speech ssml=facies::speech dialogue=facies::speech
  livelink=facies::live)
foreach(entry ${FACIES_FUZZERS})
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 reader)
  list(GET parts 1 library)
  if(NOT TARGET ${library})  # a module this build left out (FACIES_WITH_*)
    continue()
  endif()
  add_executable(${reader}_fuzzer ${reader}_fuzzer.cc)
  target_link_libraries(${reader}_fuzzer PRIVATE ${library} facies_flags)
  target_link_options(${reader}_fuzzer PRIVATE -fsanitize=fuzzer)
  list(APPEND fuzzer_targets ${reader}_fuzzer)
endforeach()
add_custom_target(fuzzers DEPENDS ${fuzzer_targets})
