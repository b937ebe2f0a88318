facies_add_library(NAME render
  SOURCES
    animation_video.cc
    appearance.cc
    contact_sheet.cc
    egl_context.cc
    face_paint.cc
    renderer.cc
    video_writer.cc
  PUBLIC_DEPS facies::core facies::rig facies::anim
  PRIVATE_DEPS PkgConfig::EPOXY PkgConfig::STB)
