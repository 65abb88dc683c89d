cmake_minimum_required(VERSION 3.25)
project(kousen VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(KOUSEN_WERROR "Treat warnings as errors" OFF)
set(KOUSEN_SANITIZE "" CACHE STRING "Build with these sanitizers, e.g. address,undefined or thread")
option(KOUSEN_BUILD_TESTS "Build the test suite" ON)
option(KOUSEN_BUILD_BENCH "Build the benchmarks" ON)
option(KOUSEN_MPI "Render across MPI ranks (mpirun -np N kousen render) when Open MPI is found" ON)
option(KOUSEN_PYTHON "Build the Python module (import kousen) when pybind11 is found" ON)
option(KOUSEN_FUZZ "Build the libFuzzer targets (clang; with KOUSEN_SANITIZE=address,undefined)" OFF)

add_compile_options(-Wall -Wextra)
# No fused multiply-add contraction: a product-difference such as a cross product must give
# the same bits wherever the compiler inlines it (and exactly 0 for parallel vectors), so that
# the same ray gets the same answer on every code path.
add_compile_options(-ffp-contract=off)
if(KOUSEN_WERROR)
  add_compile_options(-Werror)
endif()
if(KOUSEN_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(KOUSEN_SANITIZE)
  add_compile_options(-fsanitize=${KOUSEN_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${KOUSEN_SANITIZE})
endif()
# The build runs where it is used, so tune for this machine. KOUSEN_MARCH names another target
# (bench/instruction_counts.sh builds for x86-64-v3, whose AVX2 Valgrind can run).
set(KOUSEN_MARCH native CACHE STRING "the -march of Release builds")
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=${KOUSEN_MARCH} -DNDEBUG")

find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(pugixml REQUIRED)
if(KOUSEN_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
# Without MPI, kousen builds and renders as one process.
set(KOUSEN_HAVE_MPI $<BOOL:${MPI_CXX_FOUND}>)
if(KOUSEN_MPI AND NOT MPI_CXX_FOUND)
  message(STATUS "Open MPI not found: kousen renders as one process (scripts/setup.sh installs it)")
endif()

add_subdirectory(src)
add_subdirectory(apps)
# Not in sanitizer builds: a sanitized module cannot load into an uninstrumented Python.
if(KOUSEN_PYTHON AND NOT KOUSEN_SANITIZE)
  # The module links the core in: position-independent, without semantic interposition so
  # that GCC still inlines the core's own calls (the renderer's speed is unchanged:
  # docs/performance.md).
  set_target_properties(kousen_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(kousen_core PRIVATE -fno-semantic-interposition)
  add_subdirectory(python)
endif()

if(KOUSEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KOUSEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(KOUSEN_FUZZ)
  add_subdirectory(fuzz)
endif()
