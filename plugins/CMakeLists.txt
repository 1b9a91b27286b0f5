# Every in-tree plugin: one folder each, built with rmpkit_add_plugin().
file(GLOB plugin_folders LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(folder ${plugin_folders})
  if(IS_DIRECTORY ${folder} AND EXISTS ${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
