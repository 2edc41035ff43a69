# Injected with -DCMAKE_PROJECT_INCLUDE=... by launch-scripts/build-interfaces.sh when
# building against the ROS 2 Jazzy wheels from PyPI (not needed with a normal ROS install).
#
# The wheels' exported <pkg>__rosidl_generator_py targets carry the include folders of the
# image they were built in (/opt/python/cp311-cp311/...), and CMake's generate step then
# fails with "includes non-existent path". At the end of the top-level directory, rewrite
# those targets' INTERFACE_INCLUDE_DIRECTORIES to this interpreter's Python and NumPy
# include folders.
function(bearing_fix_wheel_include_dirs)
  if(NOT Python3_EXECUTABLE)
    find_program(Python3_EXECUTABLE NAMES python3 python REQUIRED)
  endif()
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" -c
      "import sysconfig, numpy; print(sysconfig.get_paths()['include'] + ';' + numpy.get_include())"
    OUTPUT_VARIABLE _includes OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "bearing_fix_wheel_include_dirs: cannot query ${Python3_EXECUTABLE}")
  endif()
  get_property(_targets DIRECTORY "${CMAKE_SOURCE_DIR}" PROPERTY IMPORTED_TARGETS)
  set(_fixed "")
  foreach(_target ${_targets})
    if(_target MATCHES "__rosidl_generator_py$")
      get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
      if(_dirs MATCHES "/opt/python/")
        set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_includes}")
        list(APPEND _fixed ${_target})
      endif()
    endif()
  endforeach()
  message(STATUS "bearing_fix_wheel_include_dirs: rewrote ${_fixed} to ${_includes}")
endfunction()

cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL bearing_fix_wheel_include_dirs)
