# Every dependency is a Debian package found through its CMake config (scripts/deps installs
# them). Why each one is here: docs/architecture.md. Only what the enabled modules need is
# looked for (FACIES_WITH_*, CMakeLists.txt).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)
if(FACIES_WITH_CAPTURE OR FACIES_WITH_CALIBRATE)
  find_package(Ceres 2.1 REQUIRED)
endif()
# libepoxy, stb, espeak-ng, libsndfile and libsamplerate ship pkg-config files but no CMake
# configs.
find_package(PkgConfig REQUIRED)
if(FACIES_WITH_RENDER)
  pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy egl)
endif()
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
if(FACIES_WITH_SPEECH)
  pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)
  pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
  pkg_check_modules(SAMPLERATE REQUIRED IMPORTED_TARGET samplerate)
  # Speech recognition (speech/recognizer.h); its en-us model is pocketsphinx-en-us's.
  pkg_check_modules(POCKETSPHINX REQUIRED IMPORTED_TARGET pocketsphinx sphinxbase)
  # Debian's pocketsphinx.pc names /usr/include/sphinxbase, which multiarch moved under
  # /usr/include/<triplet>/: keep the folders that exist, or CMake refuses the target.
  get_target_property(_ps_includes PkgConfig::POCKETSPHINX INTERFACE_INCLUDE_DIRECTORIES)
  set(_ps_existing)
  foreach(_dir IN LISTS _ps_includes)
    if(EXISTS "${_dir}")
      list(APPEND _ps_existing "${_dir}")
    endif()
  endforeach()
  set_target_properties(PkgConfig::POCKETSPHINX PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_ps_existing}")
endif()
# live: Boost.Asio and Boost.Beast (header-only, Debian's libboost-dev) for the WebSocket and
# HTTP server, liblo for OSC (the VMC protocol).
if(FACIES_WITH_LIVE)
  find_package(Boost 1.74 REQUIRED)
  find_package(Threads REQUIRED)
  pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
endif()
# facies studio: cpp-httplib (Debian builds it as a shared library; its .pc carries the TLS,
# zlib and Brotli defines the library was built with, which the header must see too) and
# three.js, served from Debian's libjs-three folder. The studio speaks and renders, so only
# a build with speech and render looks for them.
if(FACIES_WITH_STUDIO AND FACIES_WITH_SPEECH AND FACIES_WITH_RENDER)
  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  find_path(FACIES_THREE_JS_DIR three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH
    REQUIRED)
endif()
