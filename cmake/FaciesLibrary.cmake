# facies_add_library(NAME <module> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Adds the static library facies_<module> with the alias facies::<module>; its public headers
# live in include/facies/<module>/ and are installed with it.
function(facies_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target facies_${ARG_NAME})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(facies::${ARG_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_NAME} POSITION_INDEPENDENT_CODE ON
    UNITY_BUILD ${FACIES_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS}
    $<BUILD_INTERFACE:facies_flags>)
  install(TARGETS ${target} EXPORT faciesTargets)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/facies/${ARG_NAME}
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/facies)
  # The umbrella target, the package config and the header checks take the modules from here.
  set_property(GLOBAL APPEND PROPERTY FACIES_MODULES ${ARG_NAME})
endfunction()
