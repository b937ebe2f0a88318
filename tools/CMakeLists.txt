# Regenerates data/head.glb from the kit's OBJ: cmake --build build --target bake-head
add_executable(bake_builtin_head bake_builtin_head.cc)
target_link_libraries(bake_builtin_head PRIVATE facies::model facies_flags)
add_custom_target(bake-head
  COMMAND bake_builtin_head ${PROJECT_SOURCE_DIR}/data/ict-facekit ${PROJECT_SOURCE_DIR}/data/head.glb
  COMMENT "Baking data/head.glb from data/ict-facekit")
