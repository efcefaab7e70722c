# hil_add_child_directories(): add every child directory of the calling
# directory that has a CMakeLists.txt, in name order, skipping those listed
# in HIL_EXCLUDE (paths relative to the project root). services/, tools/,
# tests/ and bench/ are only collections of such children.
macro(hil_add_child_directories)
  file(GLOB _hil_children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _hil_children)
  foreach(_hil_child IN LISTS _hil_children)
    file(RELATIVE_PATH _hil_rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${_hil_child})
    if(_hil_rel IN_LIST HIL_EXCLUDE)
      continue()
    endif()
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_hil_child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_hil_child}/CMakeLists.txt)
      add_subdirectory(${_hil_child})
    endif()
  endforeach()
endmacro()
