# The Python module (docs/python.md): the package python/mhf/ and its C
# extension python/src/_mhf.c, built into ${CMAKE_BINARY_DIR}/python/mhf so
# that PYTHONPATH=build/python python3 -c "import mhf" works from a build.
#
# The interpreter: the one that has NumPy. The python3 first on PATH may be a
# version manager's without it, so unless Python3_EXECUTABLE is given, each
# candidate (python3 on PATH, then Debian's /usr/bin/python3) is asked to
# import numpy and the first that can is handed to FindPython3 (which must
# then find its development files and the NumPy component).

if(CMAKE_VERSION VERSION_LESS 3.18)
  if(MHF_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "MHF_PYTHON=ON needs CMake 3.18 or later (FindPython3's Development.Module)")
  endif()
  message(STATUS "mhf Python module: not built (CMake ${CMAKE_VERSION}; 3.18 or later is needed)")
  set(MHF_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()

if(NOT DEFINED Python3_EXECUTABLE)
  find_program(MHF_PATH_PYTHON3 NAMES python3)
  mark_as_advanced(MHF_PATH_PYTHON3)
  foreach(cand ${MHF_PATH_PYTHON3} /usr/bin/python3)
    if(EXISTS "${cand}")
      execute_process(COMMAND "${cand}" -c "import numpy"
        RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(Python3_EXECUTABLE "${cand}")
        break()
      endif()
    endif()
  endforeach()
endif()

find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT Python3_Development.Module_FOUND)
  if(MHF_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "MHF_PYTHON=ON but no Python 3 with its development files and NumPy "
      "was found (Debian: apt-get install python3-dev python3-numpy; or -DPython3_EXECUTABLE=...)")
  endif()
  message(STATUS "mhf Python module: not built (no Python 3 with development files and NumPy; "
    "apt-get install python3-dev python3-numpy)")
  set(MHF_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "mhf Python module: ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
  "NumPy ${Python3_NumPy_VERSION})")

set(pkg ${CMAKE_BINARY_DIR}/python/mhf)
Python3_add_library(mhf_python MODULE WITH_SOABI ${CMAKE_CURRENT_SOURCE_DIR}/src/_mhf.c)
set_target_properties(mhf_python PROPERTIES OUTPUT_NAME _mhf LIBRARY_OUTPUT_DIRECTORY ${pkg}
  C_VISIBILITY_PRESET hidden)
target_compile_options(mhf_python PRIVATE ${MHF_WARNINGS})
target_compile_definitions(mhf_python PRIVATE MHF_VERSION="${PROJECT_VERSION}")
# libmhf.a (position-independent objects, the public API only is used): the
# module carries the library and needs no libmhf.so at run time
target_link_libraries(mhf_python PRIVATE mhf_static Python3::NumPy m)

# the pure-Python part, copied next to the extension at build time
set(MHF_PY_FILES __init__.py)
foreach(f ${MHF_PY_FILES})
  add_custom_command(OUTPUT ${pkg}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/mhf/${f} ${pkg}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mhf/${f})
  list(APPEND MHF_PY_OUT ${pkg}/${f})
endforeach()
add_custom_target(mhf_python_files ALL DEPENDS ${MHF_PY_OUT})
add_dependencies(mhf_python mhf_python_files)

# Installed into the prefix's site-packages: lib/pythonX.Y/site-packages (the
# interpreter's posix_prefix layout) unless MHF_PYTHON_INSTALL_DIR says
# otherwise (relative to the prefix, or absolute).
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '', 'base': ''}).lstrip('/'))"
  OUTPUT_VARIABLE py_rel OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT py_rel)
  set(py_rel lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(MHF_PYTHON_INSTALL_DIR ${py_rel} CACHE STRING "Where cmake --install puts the mhf Python package")
install(TARGETS mhf_python LIBRARY DESTINATION ${MHF_PYTHON_INSTALL_DIR}/mhf)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/mhf/__init__.py DESTINATION ${MHF_PYTHON_INSTALL_DIR}/mhf)

set(MHF_PYTHON_BUILT ON PARENT_SCOPE)
set(MHF_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
