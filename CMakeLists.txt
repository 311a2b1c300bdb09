cmake_minimum_required(VERSION 3.16)
project(mhf VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MHF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MHF_BUILD_TESTS "Build the tests" ON)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# LAPACK (Fortran interface) and CBLAS from the one OpenBLAS library: see
# src/la.c for why not LAPACKE
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
# the CLI draws its pictures with PLplot (cairo driver: plplot-driver-cairo)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

set(MHF_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(MHF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# X/Open 7: POSIX 2008 (realpath, sigaction, newlocale) and M_PI
add_compile_definitions(_XOPEN_SOURCE=700)

file(GLOB MHF_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
list(FILTER MHF_LIB_SOURCES EXCLUDE REGEX ".*/src/cli_.*\\.c$")
list(FILTER MHF_LIB_SOURCES EXCLUDE REGEX ".*/src/plot.*\\.c$")

add_library(mhf ${MHF_LIB_SOURCES})
add_library(mhf::mhf ALIAS mhf)
target_include_directories(mhf PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(mhf PRIVATE ${MHF_WARNINGS})
target_link_libraries(mhf PRIVATE PkgConfig::FFTW3 PkgConfig::OPENBLAS PkgConfig::FYAML m
  Threads::Threads)
set_target_properties(mhf PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
  POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(mhf PRIVATE MHF_VERSION="${PROJECT_VERSION}")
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
  set_source_files_properties(src/response.c src/freq_modal.c PROPERTIES
    COMPILE_OPTIONS -fcx-fortran-rules)
endif()

# The drawing (PLplot) is a module the CLI loads only when it draws: linking
# PLplot into the CLI made every command load and bind a dozen libraries.
# Build tree: next to the executable; installed: ${libdir}/mhf, found
# relative to the executable (relocatable), else at its configured path.
add_library(mhf_plot MODULE ${CMAKE_CURRENT_SOURCE_DIR}/src/plot_plplot.c)
set_target_properties(mhf_plot PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_include_directories(mhf_plot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(mhf_plot PRIVATE ${MHF_WARNINGS})
target_link_libraries(mhf_plot PRIVATE PkgConfig::PLPLOT m)
set(MHF_PLOT_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/mhf)
file(RELATIVE_PATH MHF_PLOT_MODULE_REL "${CMAKE_INSTALL_FULL_BINDIR}"
  "${CMAKE_INSTALL_PREFIX}/${MHF_PLOT_MODULE_DIR}")

file(GLOB MHF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli_*.c)
add_executable(mhf_cli ${MHF_CLI_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/src/plot.c)
set_target_properties(mhf_cli PROPERTIES OUTPUT_NAME mhf)
target_include_directories(mhf_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(mhf_cli PRIVATE ${MHF_WARNINGS})
target_compile_definitions(mhf_cli PRIVATE MHF_VERSION="${PROJECT_VERSION}"
  MHF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" MHF_PLOT_MODULE_NAME="mhf_plot.so"
  MHF_PLOT_MODULE_REL="${MHF_PLOT_MODULE_REL}"
  MHF_PLOT_MODULE_INSTALLED="${CMAKE_INSTALL_PREFIX}/${MHF_PLOT_MODULE_DIR}/mhf_plot.so")
target_link_libraries(mhf_cli PRIVATE mhf m ${CMAKE_DL_LIBS} Threads::Threads)
add_dependencies(mhf_cli mhf_plot)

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
install(TARGETS mhf EXPORT mhfTargets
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
  target_compile_options(mhf PRIVATE -fsanitize=fuzzer-no-link)
  # the stepper's generic body only (src/stepper.c, WITH_COPY_SIZE; the
  # files src/stepper_copies_*.c are then empty): its per-size copies are
  # most of this build's compile time
  target_compile_definitions(mhf PRIVATE MHF_NO_STEP_COPIES)
  enable_testing()
  set(MHF_FUZZ_TARGETS case run record_auto record_at2 record_single record_two_column record_csv)
  foreach(t ${MHF_FUZZ_TARGETS})
    if(t MATCHES "^record_(.*)$")
      string(TOUPPER "${CMAKE_MATCH_1}" fmt)
      add_executable(fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/fuzz_record.c)
      target_compile_definitions(fuzz_${t} PRIVATE FUZZ_FORMAT=MHF_RECORD_${fmt})
    else()
      add_executable(fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/fuzz_${t}.c)
    endif()
    target_compile_options(fuzz_${t} PRIVATE ${MHF_WARNINGS} -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${t} PRIVATE mhf m)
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
