add_subdirectory(01_load_head)
if(FACIES_WITH_SPEECH)  # it speaks
  add_subdirectory(02_say)
endif()
add_subdirectory(03_track)
