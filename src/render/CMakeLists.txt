facies_add_library(NAME render
  SOURCES
    egl_context.cc
    image.cc
    renderer.cc
  PUBLIC_DEPS facies::core
  PRIVATE_DEPS PkgConfig::EPOXY PkgConfig::STB)
