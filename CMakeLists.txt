cmake_minimum_required(VERSION 3.21)

# The version lives in addon/genusmap/core/version.py (also read by the add-on and the Python API).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/addon/genusmap/core/version.py" _genusmap_version_line
     REGEX "^__version__ = ")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" GENUSMAP_VERSION "${_genusmap_version_line}")
project(genusmap VERSION ${GENUSMAP_VERSION} LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GENUSMAP_BUILD_PYTHON "Build the pybind11 module and the Blender add-on package" ON)
option(GENUSMAP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GENUSMAP_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(GENUSMAP_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(GENUSMAP_BUILD_BENCH "Configure the benchmark peers in bench/ (built on demand only, never by default)" ON)
set(GENUSMAP_MESH_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/meshes" CACHE PATH "The shared test meshes")

if(GENUSMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (all Debian packages; bin/install-deps installs them) ----
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(Boost 1.71 REQUIRED)            # Boost Graph is header-only: max-flow, Dijkstra
find_package(CGAL REQUIRED)                   # self-intersection checks and corefinement Booleans (sphere, morph)
find_package(Threads REQUIRED)                # parallel_for: the morph's correspondence evaluations

# CHOLMOD (SuiteSparse) behind Eigen's CholmodSupport; Eigen's SimplicialLDLT otherwise.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
  message(STATUS "genusmap: CHOLMOD found: ${CHOLMOD_LIBRARY}")
  set(GENUSMAP_HAVE_CHOLMOD ON)
else()
  message(STATUS "genusmap: CHOLMOD not found, sparse solves use Eigen's SimplicialLDLT")
  set(GENUSMAP_HAVE_CHOLMOD OFF)
endif()

# ---- the native library ----
file(GLOB_RECURSE GENUSMAP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/native/src/*.cpp")
add_library(genusmap_native STATIC ${GENUSMAP_SOURCES})
target_include_directories(genusmap_native
  PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/native/include"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/native/src")
target_link_libraries(genusmap_native PUBLIC Eigen3::Eigen Threads::Threads PRIVATE OpenMeshCore Boost::headers CGAL::CGAL)
target_compile_definitions(genusmap_native PRIVATE _USE_MATH_DEFINES)
if(GENUSMAP_HAVE_CHOLMOD)
  target_include_directories(genusmap_native PRIVATE "${CHOLMOD_INCLUDE_DIR}")
  target_link_libraries(genusmap_native PUBLIC "${CHOLMOD_LIBRARY}")
  target_compile_definitions(genusmap_native PUBLIC GENUSMAP_HAVE_CHOLMOD=1)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(genusmap_native PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()

# ---- Python module + add-on package: build/python/genusmap is the complete add-on ----
set(GENUSMAP_PACKAGE_DIR "${CMAKE_CURRENT_BINARY_DIR}/python/genusmap")
if(GENUSMAP_BUILD_PYTHON)
  find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  add_custom_target(addon_package ALL
    COMMAND "${CMAKE_COMMAND}" -DSRC="${CMAKE_CURRENT_SOURCE_DIR}/addon/genusmap" -DDST="${GENUSMAP_PACKAGE_DIR}"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/sync_package.cmake"
    COMMENT "Copying the add-on package to ${GENUSMAP_PACKAGE_DIR}")
  file(GLOB_RECURSE GENUSMAP_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/native/python/*.cpp")
  pybind11_add_module(_genusmap ${GENUSMAP_BINDING_SOURCES})
  target_link_libraries(_genusmap PRIVATE genusmap_native)
  target_include_directories(_genusmap PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/native/src")
  set_target_properties(_genusmap PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${GENUSMAP_PACKAGE_DIR}")
  add_dependencies(_genusmap addon_package)

  set(GENUSMAP_ZIP "${CMAKE_CURRENT_BINARY_DIR}/genusmap-${PROJECT_VERSION}.zip")
  add_custom_target(addon_zip ALL
    COMMAND "${CMAKE_COMMAND}" -DPACKAGE="${GENUSMAP_PACKAGE_DIR}" -DZIP="${GENUSMAP_ZIP}"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/make_zip.cmake"
    DEPENDS _genusmap addon_package
    COMMENT "Packing the Blender add-on ${GENUSMAP_ZIP}")
endif()

# ---- tests, fuzzers, benchmarks ----
if(GENUSMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/native)
endif()
if(GENUSMAP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(GENUSMAP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
