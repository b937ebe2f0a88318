facies_add_library(NAME render
  SOURCES
    appearance.cc
    contact_sheet.cc
    egl_context.cc
    face_paint.cc
    renderer.cc
    video_writer.cc
  PUBLIC_DEPS facies::core
  PRIVATE_DEPS PkgConfig::EPOXY PkgConfig::STB)
