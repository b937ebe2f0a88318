# cmake --install: libraries, headers, the CLI, data and a package config, so that another
# project can find_package(facies) and link facies::facies. Only the built modules' libraries
# and headers are installed (facies_add_library installs each).
include(CMakePackageConfigHelpers)
# The data and the licence go with the CLI into the Debian package (component cli).
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/facies COMPONENT cli)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/facies COMPONENT cli)
install(EXPORT faciesTargets NAMESPACE facies:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facies)
configure_package_config_file(cmake/faciesConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/faciesConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facies)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/faciesConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/faciesConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/faciesConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facies)
