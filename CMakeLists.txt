cmake_minimum_required(VERSION 3.16)
project(pdlvo VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Never -march=native: Debian's Ceres and PCL are built without it and Eigen's
# alignment assumptions would then differ between us and them.
add_compile_options(-Wall -Wextra)

# The square-root batch's accumulation and the brightness fit run AVX2/FMA
# copies where the processor has both (chosen at run time,
# src/common/cpu_features.h). With PDLVO_PORTABLE they never do, so that
# every x86-64 machine repeats a run to the bit.
option(PDLVO_PORTABLE "Only portable code: no processor-specific copies chosen at run time" OFF)
if(PDLVO_PORTABLE)
  add_compile_definitions(PDLVO_PORTABLE)
endif()

option(PDLVO_WERROR "Treat compiler warnings as errors" OFF)
if(PDLVO_WERROR)
  add_compile_options(-Werror)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer on everything built here (the
# Debian libraries stay uninstrumented). Use a build dir of its own: build-asan.
option(PDLVO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(PDLVO_SANITIZE)
  set(PDLVO_SANITIZER_FLAGS
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options(${PDLVO_SANITIZER_FLAGS})
  add_link_options(${PDLVO_SANITIZER_FLAGS})
  # Eigen assumes malloc is not 16-byte aligned under ASan and then frees with
  # its own header; Debian's Ceres and PCL, built without ASan, allocate with
  # plain malloc. Both sides must agree, or freeing their matrices overflows.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  # GCC's flow analysis under the sanitizers reports uninitialised members
  # inside libstdc++'s <regex> that a plain build does not (a known false positive).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# libFuzzer targets in fuzz/ (clang++ only; build dir build-fuzz, see
# scripts/run_fuzzers.sh). The libraries get coverage instrumentation and
# ASan + UBSan; only the fuzz targets link libFuzzer's main.
option(PDLVO_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang++)" OFF)
if(PDLVO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PDLVO_FUZZ needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  set(PDLVO_FUZZ_FLAGS
    -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options(${PDLVO_FUZZ_FLAGS})
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)  # as for PDLVO_SANITIZE
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
# Nothing here needs VTK; Debian's PCL config would otherwise search it (and MPI).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.10 REQUIRED COMPONENTS common io kdtree filters registration)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
# Optional: libmatio reads the Ford Campus dataset's own scans (SCANS/Scan%04d.mat).
# Without it the Ford reader reads pcd/ scans only and says so for a SCANS/ folder.
option(PDLVO_WITH_MATIO "Read MATLAB .mat scans (Ford Campus) when libmatio is found" ON)
if(PDLVO_WITH_MATIO)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(MATIO QUIET IMPORTED_TARGET matio)
  endif()
endif()
if(MATIO_FOUND)
  message(STATUS "matio ${MATIO_VERSION} found: Ford SCANS/*.mat scans are readable")
else()
  message(STATUS "matio not found (or PDLVO_WITH_MATIO=OFF): Ford scans are read from pcd/ only")
endif()

# Where tests and benchmarks find the read-only shared data and the project's data.
set(PDLVO_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Read-only shared data")
if(NOT EXISTS "${PDLVO_SHARED_DIR}/data")
  message(WARNING "No shared data at ${PDLVO_SHARED_DIR}/data (real KITTI, PandaSet, calibration and trajectory "
                  "files): the tests that read them are skipped, each naming what it misses. Set "
                  "-DPDLVO_SHARED_DIR=<folder holding data/>.")
endif()
set(PDLVO_DATA_DIR "${CMAKE_SOURCE_DIR}/data")

add_subdirectory(src/common)
add_subdirectory(src/geometry)
add_subdirectory(src/image)
add_subdirectory(src/camera)
add_subdirectory(src/lidar)
add_subdirectory(src/io)
add_subdirectory(src/evaluation)
add_subdirectory(src/synthetic)
add_subdirectory(factors)
add_subdirectory(problems)
add_subdirectory(src/odometry)
add_subdirectory(src/lidar_reference)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(test)
endif()

add_subdirectory(bench)

if(PDLVO_FUZZ)
  add_subdirectory(fuzz)
endif()
