add_subdirectory(01_load_head)
add_subdirectory(02_say)
