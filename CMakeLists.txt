cmake_minimum_required(VERSION 3.20)
project(fourd VERSION 0.7.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Catch2 REQUIRED)
find_package(nlohmann_json REQUIRED)
# FFTW (Debian libfftw3-dev) for the analytic signal (envelopes) and spectral work in seismic/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_library(SEGYIO_LIB segyio REQUIRED)
find_path(SEGYIO_INCLUDE segyio/segy.h REQUIRED)
# Gmsh (Debian libgmsh-dev) meshes the sections for the modified-DEM engine; no CMake package.
find_library(GMSH_LIB gmsh REQUIRED)
find_path(GMSH_INCLUDE gmsh.h REQUIRED)
# CHOLMOD (Debian libsuitesparse-dev) is the sparse Cholesky of the FEM reference, through
# Eigen's CholmodSupport. Without it the FEM falls back to Eigen's SimplicialLDLT (slower).
find_path(CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIB cholmod)

# One library per module; sources are globbed so a new file pair needs no edit here.
function(fourd_module name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(fourd_${name} STATIC ${srcs})
  target_include_directories(fourd_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fourd_${name} PUBLIC OpenMP::OpenMP_CXX fmt::fmt Eigen3::Eigen ${ARGN})
endfunction()

fourd_module(core)
target_include_directories(fourd_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(fourd_core PUBLIC ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
fourd_module(geomech fourd_core GSL::gsl ${GMSH_LIB})
target_include_directories(fourd_geomech SYSTEM PUBLIC ${GMSH_INCLUDE})
if(CHOLMOD_INCLUDE AND CHOLMOD_LIB)
  target_include_directories(fourd_geomech SYSTEM PUBLIC ${CHOLMOD_INCLUDE})
  target_link_libraries(fourd_geomech PUBLIC ${CHOLMOD_LIB})
  target_compile_definitions(fourd_geomech PUBLIC FOURD_HAVE_CHOLMOD=1)
endif()
fourd_module(rockphys fourd_core)
fourd_module(seismic fourd_core PkgConfig::FFTW3)
target_include_directories(fourd_seismic SYSTEM PUBLIC ${SEGYIO_INCLUDE})
target_link_libraries(fourd_seismic PUBLIC ${SEGYIO_LIB})

# apps: everything but main.cpp is a library so the tests can drive the pipeline.
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
list(FILTER app_srcs EXCLUDE REGEX ".*/main\\.cpp$")
add_library(fourd_apps STATIC ${app_srcs})
target_include_directories(fourd_apps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fourd_apps PUBLIC fourd_geomech fourd_rockphys fourd_seismic
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_compile_definitions(fourd_apps PUBLIC FOURD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(fourd apps/main.cpp)
target_link_libraries(fourd PRIVATE fourd_apps CLI11::CLI11)
target_compile_definitions(fourd PRIVATE FOURD_VERSION="${PROJECT_VERSION}")

enable_testing()
include(CTest)
file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*/test_*.cpp)
add_executable(fourd_tests tests/main.cpp ${test_srcs})
target_link_libraries(fourd_tests PRIVATE fourd_apps Catch2::Catch2)
target_compile_definitions(fourd_tests PRIVATE FOURD_BINARY="$<TARGET_FILE:fourd>")
add_dependencies(fourd_tests fourd)
# One CTest test per module tag. (catch_discover_tests registers a test per TEST_CASE, but
# Catch2 v2 reads commas and brackets in a name as filter syntax, and such tests would then
# silently run nothing.) The last entry runs whatever carries no module tag.
foreach(tag core rockphys seismic apps render)
  add_test(NAME ${tag} COMMAND fourd_tests "[${tag}]" --warn NoTests)
endforeach()
# geomech in two: its validation cases (one test, the suite's longest) beside the rest, so that
# ctest -j 2 runs them side by side; COST (seconds measured here) starts the longest first on a
# fresh build, which has no timings of its own yet.
add_test(NAME geomech COMMAND fourd_tests "[geomech]~[validation]" --warn NoTests)
add_test(NAME geomech_validation COMMAND fourd_tests "[geomech][validation]" --warn NoTests)
add_test(NAME untagged COMMAND fourd_tests "~[core]~[geomech]~[rockphys]~[seismic]~[apps]~[render]")
# ctest -j N runs N of these at once, so each runs on one OpenMP thread: two processes of two
# threads on two cores spin in each other's barriers (the suite took 3x longer here, and 7x on
# the CI machine, where geomech passed ctest's default 1500 s limit). Tests of threading set
# their thread counts themselves. The limit is stated, for machines slower than this one.
set_tests_properties(core geomech geomech_validation rockphys seismic apps render untagged PROPERTIES
  ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 3600)
set_tests_properties(geomech_validation PROPERTIES COST 450)
set_tests_properties(apps PROPERTIES COST 250)
set_tests_properties(seismic PROPERTIES COST 150)
set_tests_properties(geomech PROPERTIES COST 50)

# libFuzzer harnesses (clang only; bench/fuzz.sh configures a separate build with the
# sanitizer flags and runs them). Not part of the default build or CI.
option(FOURD_FUZZ "Build the libFuzzer harnesses fuzz/fuzz_*.cpp" OFF)
if(FOURD_FUZZ)
  foreach(f scene segy)
    add_executable(fuzz_${f} fuzz/fuzz_${f}.cpp)
    target_link_libraries(fuzz_${f} PRIVATE fourd_apps)
    target_link_options(fuzz_${f} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
if(bench_srcs)
  add_executable(fourd_bench bench/main.cpp ${bench_srcs})
  target_link_libraries(fourd_bench PRIVATE fourd_apps)
  target_compile_definitions(fourd_bench PRIVATE FOURD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
