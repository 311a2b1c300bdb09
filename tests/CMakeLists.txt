# Unit tests: every tests/unit/test_*.c is one executable and one ctest.
# CLI tests: every tests/cli/*.sh runs with MHF (the binary), SRC (source
# tree), RECORDS (../shared/data/records, possibly absent) and a scratch dir.
set(MHF_RECORDS_DIR ${CMAKE_SOURCE_DIR}/../shared/data/records)
get_filename_component(MHF_RECORDS_DIR ${MHF_RECORDS_DIR} ABSOLUTE)

file(GLOB MHF_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.c)
foreach(src ${MHF_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # a test that reaches internal functions (it includes a header of src/)
  # links libmhf.a; one of the public API alone links the library the build
  # chose (libmhf.so with BUILD_SHARED_LIBS=ON)
  file(STRINGS ${src} internal_includes REGEX "^#include \"(test_stepper_util.h|(base|tool|records|outputs|case|model|linear|frequency|response|stepper|steady|design)/)")
  if(internal_includes OR name STREQUAL "test_alloc")
    target_link_libraries(${name} PRIVATE mhf_internal PkgConfig::FFTW3 m)
  else()
    target_link_libraries(${name} PRIVATE ${MHF_PUBLIC_LIB} m)
  endif()
  if(name STREQUAL "test_concurrent_plans")
    target_link_libraries(${name} PRIVATE Threads::Threads)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE MHF_TEST_RECORDS_DIR="${MHF_RECORDS_DIR}"
    MHF_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME unit.${name} COMMAND ${name})
  set_tests_properties(unit.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()

file(GLOB MHF_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${MHF_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script})
  set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
    ENVIRONMENT "MHF=$<TARGET_FILE:mhf_cli>;SRC=${CMAKE_SOURCE_DIR};RECORDS=${MHF_RECORDS_DIR};SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch/${name}")
endforeach()

# The library example of docs (examples/linear_peaks.c) builds and runs on the demo case.
add_executable(example_linear_peaks ${CMAKE_SOURCE_DIR}/examples/linear_peaks.c)
target_link_libraries(example_linear_peaks PRIVATE ${MHF_PUBLIC_LIB} m)
add_test(NAME example.linear_peaks COMMAND example_linear_peaks ${CMAKE_SOURCE_DIR}/cases/frame6/demo.yaml)
set_tests_properties(example.linear_peaks PROPERTIES PASS_REGULAR_EXPRESSION "y6 peak")

# The Python module's tests (tests/python/, pytest): skipped (77) when the
# module is not built. OpenBLAS on one thread, as the CLI runs small models:
# its idle workers spin on the cores the threads of the GIL test need.
if(MHF_PYTHON_BUILT)
  set(mhf_py_env "MHF_PYTHON_EXE=${MHF_PYTHON_EXECUTABLE}" "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    "OPENBLAS_NUM_THREADS=1")
else()
  set(mhf_py_env "MHF_PYTHON_EXE=")
endif()
add_test(NAME python.pytest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run.sh)
set_tests_properties(python.pytest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
  ENVIRONMENT "${mhf_py_env};MHF=$<TARGET_FILE:mhf_cli>;SRC=${CMAKE_SOURCE_DIR};RECORDS=${MHF_RECORDS_DIR};SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch/python")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/scratch/python)

# Installing gives a working package: find_package(mhf) and pkg-config.
# (Not under the sanitizers: the outside consumer is built without them.)
if(NOT MHF_SANITIZE)
add_test(NAME install.package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_package.sh
  ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scratch/install)
set_tests_properties(install.package PROPERTIES TIMEOUT 300)
if(MHF_PYTHON_BUILT)
  set_tests_properties(install.package PROPERTIES ENVIRONMENT "MHF_PYTHON_EXE=${MHF_PYTHON_EXECUTABLE}")
endif()
endif()

# ---- robustness (docs/robustness.md) ----------------------------------------
# Allocation failures: test_alloc makes the k-th allocation of libmhf fail for
# every k; its wrappers replace malloc, calloc, realloc, free, fftw_malloc and
# fftw_free in the static library's objects.
target_link_options(test_alloc PRIVATE
  -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=fftw_malloc,--wrap=fftw_free)

# Under the sanitizers every test reads the LeakSanitizer suppressions of
# third-party libraries (tests/lsan.supp: libfyaml, fontconfig).
if(MHF_SANITIZE)
  get_property(mhf_all_tests DIRECTORY PROPERTY TESTS)
  set_property(TEST ${mhf_all_tests} APPEND PROPERTY ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/lsan.supp")
endif()

# The architecture's rules (docs/architecture.md): no include or call
# cycle, the tool includes nothing internal but src/tool/tool.h, no library
# function over 150 lines.
find_program(MHF_PYTHON3_ANY NAMES python3)
if(MHF_PYTHON3_ANY)
  add_test(NAME arch.rules COMMAND ${MHF_PYTHON3_ANY} ${CMAKE_SOURCE_DIR}/tools/arch_check.py
    ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
endif()
