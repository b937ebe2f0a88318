# `cpack -G DEB` in the build folder: the Debian package `facies`, the `facies` program and the
# data it reads (share/facies), installed under /usr. Only the install component `cli` goes
# in: the libraries, headers, CMake package and Python package stay with `cmake --install`.
# The library dependencies are derived from the binary (dpkg-shlibdeps); Depends adds what the
# program runs or reads at run time without linking it. Tested by tests/package/deb_test.sh.
set(CPACK_PACKAGE_NAME facies)
set(CPACK_PACKAGE_VENDOR "The facies authors")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "facial animation engine: a talking head from text or a recording")
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(FACIES_PACKAGE_MAINTAINER "The facies authors <maintainers@facies.invalid>" CACHE STRING
  "The Maintainer field of the Debian package (name <email>)")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${FACIES_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
# CPack puts the summary first; this is the long description under it.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "facies makes the built-in ICT-FaceKit head (or any rigged head) speak: text to speech with
espeak-ng, lip-sync of a recording (PocketSphinx), muscle-based expressions, keyframed scenes
and motion-capture takes, written as MP4 video with sound (offscreen OpenGL, ffmpeg), glTF/GLB
with ARKit morph targets, Rhubarb mouth cues, OBJ, PLY and point caches.
The program links espeak-ng and is distributed under the GPL-3.0; facies' own source is MIT.")
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL cli)
set(CPACK_DEBIAN_CLI_PACKAGE_NAME facies)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # facies_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Run or loaded, not linked: ffmpeg encodes the video (render/video_writer.cc); libepoxy
# dlopens libEGL.so.1 and libGL.so.1 (libglvnd's dispatchers, libegl1 and libgl1), which load
# Mesa's EGL (libegl-mesa0) and its llvmpipe driver (libgl1-mesa-dri) where there is no GPU;
# espeak-ng-data holds the voices, pocketsphinx-en-us the recogniser's model
# (speech/recognizer.cc).
set(facies_runtime_depends ffmpeg libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri)
if(FACIES_WITH_SPEECH)
  list(APPEND facies_runtime_depends espeak-ng-data pocketsphinx-en-us)
endif()
if(FACIES_HAS_STUDIO)  # facies studio serves three.js from Debian's libjs-three
  list(APPEND facies_runtime_depends libjs-three)
endif()
list(JOIN facies_runtime_depends ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
set(CPACK_STRIP_FILES ON)
# xz: 17 MB, against 26 MB with gzip (56 MB unpacked, most of it the identity modes); some
# 40 CPU-seconds to compress (gzip 3), on two threads here.
set(CPACK_DEBIAN_COMPRESSION_TYPE xz)
set(CPACK_THREADS 0)  # xz on every core
set(CPACK_PACKAGE_DIRECTORY "${PROJECT_BINARY_DIR}/packages")
include(CPack)
