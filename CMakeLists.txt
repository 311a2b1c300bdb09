cmake_minimum_required(VERSION 3.16)
project(mhf VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# MHF_SANITIZE: OFF; ON or address (AddressSanitizer and
# UndefinedBehaviorSanitizer); thread (ThreadSanitizer)
set(MHF_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON (= address), address or thread")
option(MHF_BUILD_TESTS "Build the tests" ON)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# LAPACK (Fortran interface) and CBLAS from the one OpenBLAS library: see
# src/base/la.c for why not LAPACKE
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
# the CLI draws its pictures with PLplot (cairo driver: plplot-driver-cairo)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

set(MHF_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(MHF_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(MHF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# X/Open 7: POSIX 2008 (realpath, sigaction, newlocale) and M_PI
add_compile_definitions(_XOPEN_SOURCE=700)

# ---- the library: src/, one folder a layer (docs/architecture.md) ----------
# Every file is listed: a new file joins the library only when named here.
set(MHF_LIB_SOURCES
  # base: errors, helpers, the number printer, the LAPACK and FFTW wrappers
  src/base/error.c src/base/util.c src/base/dtoa.c src/base/la.c src/base/band.c src/base/fft.c
  # leaves: ground records and synthetic motions, response histories
  src/records/record.c src/records/synthetic.c
  src/outputs/history.c
  # case file -> model
  src/case/case.c
  src/case/matrix_market.c
  src/model/model.c src/model/modal.c
  # model -> linearization -> frequency response -> time response
  src/linear/describe.c src/linear/linear.c src/linear/linear_iter.c
  src/frequency/freq_modal.c
  src/response/response.c src/response/peaks.c src/response/window.c
  # model -> stepper (and what is built on it)
  src/stepper/stepper.c src/stepper/relay.c src/stepper/stepper_peaks.c
  src/stepper/stepper_law.c src/stepper/stepper_reduce.c src/stepper/stepper_sparse.c
  src/stepper/stepper_copies_hi.c src/stepper/stepper_copies_lo.c src/stepper/element.c
  src/steady/steady.c
  # on top: response spectra and gain design (issue 21)
  src/design/run.c src/design/spectrum.c src/design/spec.c src/design/design.c
  src/design/design_yaml.c
  # on top: record suites (mhf/suite.h)
  src/suite/suite_file.c src/suite/suite_run.c src/suite/suite_stats.c
  # PSD models (read by the case file) and random vibration on the linear system
  src/stochastic/psd.c src/stochastic/peak.c src/stochastic/rvt.c
  src/stochastic/montecarlo.c)
list(TRANSFORM MHF_LIB_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)

# One set of objects, compiled once with hidden visibility (only what
# include/mhf/ marks MHF_API is exported), makes both libraries: libmhf.so
# (SONAME libmhf.so.0; target mhf, what find_package(mhf) consumers get as
# mhf::mhf) and libmhf.a (target mhf_static; the CLI and the tests that
# reach internal functions link it).
add_library(mhf_objects OBJECT ${MHF_LIB_SOURCES})
target_include_directories(mhf_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(mhf_objects PRIVATE ${MHF_WARNINGS})
target_compile_definitions(mhf_objects PRIVATE MHF_VERSION="${PROJECT_VERSION}" MHF_BUILDING)
set_target_properties(mhf_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  C_VISIBILITY_PRESET hidden)
target_link_libraries(mhf_objects PRIVATE PkgConfig::FFTW3 PkgConfig::OPENBLAS PkgConfig::FYAML)

set(MHF_LIB_DEPS PkgConfig::FFTW3 PkgConfig::OPENBLAS PkgConfig::FYAML m Threads::Threads)
add_library(mhf SHARED $<TARGET_OBJECTS:mhf_objects>)
add_library(mhf_static STATIC $<TARGET_OBJECTS:mhf_objects>)
add_library(mhf::mhf ALIAS mhf)
add_library(mhf::mhf_static ALIAS mhf_static)
foreach(t mhf mhf_static)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PRIVATE ${MHF_LIB_DEPS})
endforeach()
set_target_properties(mhf PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
set_target_properties(mhf_static PROPERTIES OUTPUT_NAME mhf)
# internal code (the CLI, tests of internal functions) sees src/ too
add_library(mhf_internal INTERFACE)
target_include_directories(mhf_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mhf_internal INTERFACE mhf_static)
# consumers of the public API inside this tree (the example, tests that use
# include/ only) link the library BUILD_SHARED_LIBS chooses
if(BUILD_SHARED_LIBS)
  set(MHF_PUBLIC_LIB mhf)
else()
  set(MHF_PUBLIC_LIB mhf_static)
endif()
# Complex products without C's NaN recovery (a test of every result and a
# call of __muldc3 when it is NaN, which also kept the loops from being
# vectorised) and divisions by Smith's method: the same values for finite
# data, 0.5-2 ms less for the frame's linear run. Non-finite models and
# records are refused on input (mhf_model_validate, the record reader) and
# the CLI checks its histories, so C's infinity rules have nothing to
# recover.
include(CheckCCompilerFlag)
check_c_compiler_flag(-fcx-fortran-rules MHF_HAVE_CX_FORTRAN_RULES)
if(MHF_HAVE_CX_FORTRAN_RULES)
  set_source_files_properties(src/response/response.c src/frequency/freq_modal.c PROPERTIES
    TARGET_DIRECTORY mhf_objects
    COMPILE_OPTIONS -fcx-fortran-rules)
endif()

# The drawing (PLplot) is a module the CLI loads only when it draws: linking
# PLplot into the CLI made every command load and bind a dozen libraries.
# Build tree: next to the executable; installed: ${libdir}/mhf, found
# relative to the executable (relocatable), else at its configured path.
add_library(mhf_plot MODULE ${CMAKE_CURRENT_SOURCE_DIR}/cli/plot_plplot.c)
set_target_properties(mhf_plot PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_include_directories(mhf_plot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_compile_options(mhf_plot PRIVATE ${MHF_WARNINGS})
target_link_libraries(mhf_plot PRIVATE PkgConfig::PLPLOT m)
set(MHF_PLOT_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/mhf)
file(RELATIVE_PATH MHF_PLOT_MODULE_REL "${CMAKE_INSTALL_FULL_BINDIR}"
  "${CMAKE_INSTALL_PREFIX}/${MHF_PLOT_MODULE_DIR}")

# ---- the tool: cli/, a client of include/ plus src/tool/tool.h ------------
set(MHF_CLI_SOURCES main.c common.c progress.c run.c show.c frf.c rvt.c element.c gallery.c
  plot_cmd.c plot.c plot_run.c plot_rvt.c spectrum.c design.c suite.c suite_io.c plot_suite.c compare.c
  compare_read.c)
list(TRANSFORM MHF_CLI_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/cli/)
add_executable(mhf_cli ${MHF_CLI_SOURCES})
set_target_properties(mhf_cli PROPERTIES OUTPUT_NAME mhf)
# the one internal header the tool may include: src/tool/tool.h
target_include_directories(mhf_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tool)
target_compile_options(mhf_cli PRIVATE ${MHF_WARNINGS})
target_compile_definitions(mhf_cli PRIVATE MHF_VERSION="${PROJECT_VERSION}"
  MHF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" MHF_PLOT_MODULE_NAME="mhf_plot.so"
  MHF_PLOT_MODULE_REL="${MHF_PLOT_MODULE_REL}"
  MHF_PLOT_MODULE_INSTALLED="${CMAKE_INSTALL_PREFIX}/${MHF_PLOT_MODULE_DIR}/mhf_plot.so")
target_link_libraries(mhf_cli PRIVATE mhf_static m ${CMAKE_DL_LIBS} Threads::Threads)
add_dependencies(mhf_cli mhf_plot)

# MPI for `mhf suite` under mpirun (docs/suites.md): a module the CLI loads
# only when it runs under mpirun, so that no other command (nor a serial
# suite) pays MPI's start-up. Built when MPI is found (-DMHF_MPI=OFF: never).
find_package(MPI COMPONENTS C QUIET)
option(MHF_MPI "Build the MPI module of mhf suite (when MPI is found)" ${MPI_C_FOUND})
if(MHF_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "MHF_MPI=ON but no MPI was found (tools/setup.sh installs libopenmpi-dev)")
endif()
if(MHF_MPI)
  add_library(mhf_mpi MODULE ${CMAKE_CURRENT_SOURCE_DIR}/cli/suite_mpi.c)
  set_target_properties(mhf_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
    C_VISIBILITY_PRESET hidden)
  target_include_directories(mhf_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli
    ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(mhf_mpi PRIVATE ${MHF_WARNINGS})
  target_link_libraries(mhf_mpi PRIVATE MPI::MPI_C)
  target_compile_definitions(mhf_cli PRIVATE MHF_MPI_MODULE_NAME="mhf_mpi.so"
    MHF_MPI_MODULE_INSTALLED="${CMAKE_INSTALL_PREFIX}/${MHF_PLOT_MODULE_DIR}/mhf_mpi.so")
  add_dependencies(mhf_cli mhf_mpi)
  install(TARGETS mhf_mpi LIBRARY DESTINATION ${MHF_PLOT_MODULE_DIR})
  message(STATUS "mhf suite: MPI module (${MPI_C_LIBRARIES})")
endif()

# The CLI takes OpenBLAS from its static archive (Debian's
# libopenblas-pthread-dev ships it), with libgfortran and libquadmath
# static too when the compiler has their archives: loading the shared
# OpenBLAS and the Fortran run time cost 5.5 ms of every run (a fifth of a
# short one: bench/README.md). --as-needed then drops the shared OpenBLAS
# that libmhf's own link interface names. The library, its tests and its
# consumers link OpenBLAS as they like (shared by default).
option(MHF_CLI_STATIC_BLAS "Link the mhf CLI with OpenBLAS's static archive when there is one" ON)
if(MHF_CLI_STATIC_BLAS)
  find_library(MHF_OPENBLAS_ARCHIVE NAMES libopenblas.a HINTS ${OPENBLAS_LIBRARY_DIRS}
    NO_DEFAULT_PATH)
  if(MHF_OPENBLAS_ARCHIVE)
    set(fortran_rt)
    foreach(rt gfortran quadmath)
      execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=lib${rt}.a
        OUTPUT_VARIABLE rt_a OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(IS_ABSOLUTE "${rt_a}" AND EXISTS "${rt_a}")
        list(APPEND fortran_rt "${rt_a}")
      else()
        list(APPEND fortran_rt ${rt})
      endif()
    endforeach()
    target_link_libraries(mhf_cli PRIVATE ${MHF_OPENBLAS_ARCHIVE} ${fortran_rt} m Threads::Threads)
    target_link_options(mhf_cli PRIVATE -Wl,--as-needed)
    # no build RPATH either: it named only the shared OpenBLAS's folder, and
    # the loader searched it (and, for CMake's trailing ':', the current
    # directory) for every other library first
    set_target_properties(mhf_cli PROPERTIES SKIP_BUILD_RPATH ON)
    message(STATUS "mhf CLI: OpenBLAS linked statically (${MHF_OPENBLAS_ARCHIVE}; ${fortran_rt})")
  endif()
endif()

# ---- install: library, headers, binary, pkg-config, CMake package ----
install(TARGETS mhf mhf_static EXPORT mhfTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS mhf_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS mhf_plot LIBRARY DESTINATION ${MHF_PLOT_MODULE_DIR})
install(DIRECTORY include/mhf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT mhfTargets NAMESPACE mhf:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mhf)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/mhfConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/mhfConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mhf)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mhfConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mhfConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/mhfConfigVersion.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mhf)
# relocatable: the prefix is found from the .pc file's own folder
file(RELATIVE_PATH MHF_PC_UP "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
configure_file(cmake/mhf.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mhf.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mhf.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- the Python module: python/ (docs/python.md) ----------------------------
# AUTO (default): built when Python 3 with its development files and NumPy is
# found, except under the sanitizers (the interpreter would need their run
# time preloaded); ON: required; OFF: not built.
set(MHF_PYTHON AUTO CACHE STRING "Build the Python module: AUTO, ON or OFF")
set(MHF_PYTHON_BUILT OFF)
if(MHF_PYTHON STREQUAL "ON" OR (MHF_PYTHON STREQUAL "AUTO" AND NOT MHF_SANITIZE))
  add_subdirectory(python)
else()
  message(STATUS "mhf Python module: not built (MHF_PYTHON=${MHF_PYTHON}, MHF_SANITIZE=${MHF_SANITIZE})")
endif()

if(MHF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- fuzzing (docs/robustness.md) -------------------------------------------
# libFuzzer targets for the case parser, each record reader and the whole
# `mhf run` path, built with clang and the sanitizers:
#   CC=clang cmake -S . -B build-fuzz -DMHF_SANITIZE=ON -DMHF_FUZZ=ON
# Each target is also a ctest that runs it for MHF_FUZZ_SECONDS on its seed
# corpus (tests/fuzz/corpus/<target>, regressions included), writing new
# inputs only into the build folder.
option(MHF_FUZZ "Build the libFuzzer targets and their ctests (clang, with MHF_SANITIZE)" OFF)
set(MHF_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz ctest runs its target")
if(MHF_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MHF_FUZZ needs clang (CC=clang cmake -DMHF_FUZZ=ON ...)")
  endif()
  if(NOT MHF_SANITIZE)
    message(FATAL_ERROR "MHF_FUZZ needs MHF_SANITIZE=ON (the fuzzers find bugs through the sanitizers)")
  endif()
  target_compile_options(mhf_objects PRIVATE -fsanitize=fuzzer-no-link)
  # the stepper's generic body only (src/stepper/stepper.c, WITH_COPY_SIZE; the
  # files src/stepper/stepper_copies_*.c are then empty): its per-size copies are
  # most of this build's compile time
  target_compile_definitions(mhf_objects PRIVATE MHF_NO_STEP_COPIES)
  enable_testing()
  set(MHF_FUZZ_TARGETS case spectrum run matrix_market record_auto record_at2 record_single
    record_two_column record_csv suite compare psd)
  foreach(t ${MHF_FUZZ_TARGETS})
    if(t MATCHES "^record_(.*)$")
      string(TOUPPER "${CMAKE_MATCH_1}" fmt)
      add_executable(fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/fuzz_record.c)
      target_compile_definitions(fuzz_${t} PRIVATE FUZZ_FORMAT=MHF_RECORD_${fmt})
    else()
      add_executable(fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/fuzz_${t}.c)
    endif()
    if(t STREQUAL "compare") # mhf compare's reader, built alone (cli/compare_read.h)
      target_sources(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare_read.c)
      target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli
        ${CMAKE_CURRENT_SOURCE_DIR}/src/tool)
    endif()
    target_compile_options(fuzz_${t} PRIVATE ${MHF_WARNINGS} -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${t} PRIVATE mhf_internal m)
    set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/corpus/${t})
    set(work ${CMAKE_CURRENT_BINARY_DIR}/fuzz/${t})
    add_test(NAME fuzz.${t}
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
        LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tests/lsan.supp
        $<TARGET_FILE:fuzz_${t}> -max_total_time=${MHF_FUZZ_SECONDS} -timeout=10
        -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1
        -artifact_prefix=${work}/crash- ${work}/corpus ${seeds})
    set_tests_properties(fuzz.${t} PROPERTIES TIMEOUT 300)
    file(MAKE_DIRECTORY ${work}/corpus)
  endforeach()
endif()
