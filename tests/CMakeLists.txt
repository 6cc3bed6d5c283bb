# Core tests live in tests/<module>/*_test.cpp. A module folder with its own CMakeLists.txt declares
# its tests itself (to link a higher module library or build helper plugins); otherwise its
# *_test.cpp files build into test_<module>, linked against reconplan_core. CTest names are
# "<module>.<Suite>.<Test>". Plugin tests are declared with their plugin (reconplan_add_plugin).
file(GLOB _test_modules LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(_dir IN LISTS _test_modules)
  if(IS_DIRECTORY "${_dir}")
    get_filename_component(_module "${_dir}" NAME)
    if(EXISTS "${_dir}/CMakeLists.txt")
      add_subdirectory("${_dir}")
    else()
      file(GLOB _srcs CONFIGURE_DEPENDS "${_dir}/*_test.cpp")
      if(_srcs)
        reconplan_add_test(NAME "${_module}" SOURCES ${_srcs})
      endif()
    endif()
  endif()
endforeach()
