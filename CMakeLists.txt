cmake_minimum_required(VERSION 3.25)
project(raildyn VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "High-frequency vertical vehicle-track interaction")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RAILDYN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RAILDYN_BUILD_BENCH "Build the benchmarks" ON)
option(RAILDYN_WITH_HDF5 "HDF5 time-series output ([output] format = \"hdf5\"), if HDF5 is found" ON)
option(RAILDYN_BUILD_PYTHON "Build the Python module raildyn (python/), if pybind11 is found" ON)
option(RAILDYN_MPI "Spread the cases of `raildyn study` over MPI ranks (mpirun), if MPI is found" ON)
option(RAILDYN_WERROR "Treat compiler warnings as errors (CI's build, scripts/test.sh)" OFF)
option(RAILDYN_FUZZ "Build the libFuzzer targets in fuzz/ (clang; every library with ASan+UBSan; scripts/fuzz.sh)" OFF)

# Dependencies: Debian packages only (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Spectra 1.0 REQUIRED)  # header-only eigensolvers (solver/modes.cpp)
find_package(Ceres 2.1 REQUIRED)    # Levenberg–Marquardt of `raildyn calibrate` (solver/least_squares.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# Optional: HDF5 (Debian libhdf5-dev) for [output] format = "hdf5".
if(RAILDYN_WITH_HDF5)
  enable_language(C)  # FindHDF5 test-compiles a C program
  find_package(HDF5 COMPONENTS C)
  if(NOT HDF5_FOUND)
    message(STATUS "HDF5 not found: raildyn is built without [output] format = \"hdf5\"")
  endif()
endif()
# Optional: the Python module (Debian pybind11-dev, python3-dev; python3-numpy and
# python3-pytest for its tests). The Debian interpreter is preferred over one
# earlier in PATH (e.g. pyenv's), since the Debian python3-* packages are its.
if(RAILDYN_BUILD_PYTHON AND NOT RAILDYN_FUZZ)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND)
    # The layer libraries are linked into the Python module too: position-
    # independent code, without semantic interposition (so that GCC still
    # inlines across functions as in a plain executable).
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      add_compile_options(-fno-semantic-interposition)
    endif()
  else()
    message(STATUS "pybind11 not found: the Python module is not built")
  endif()
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(RAILDYN_WERROR)
  add_compile_options(-Werror)
endif()
if(RAILDYN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RAILDYN_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# One static library per layer; the link order enforces the direction of
# dependencies: core -> {track, vehicle, contact, excitation, analysis (signal
# processing, FFTW)} -> solver -> simulation -> io -> commands -> cli, python.
function(raildyn_layer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/raildyn/${name}/*.cpp)
  add_library(raildyn_${name} STATIC ${_src})
  target_include_directories(raildyn_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(raildyn_${name} PUBLIC ${ARG_DEPS})
endfunction()

raildyn_layer(core DEPS Eigen3::Eigen fmt::fmt)
raildyn_layer(track DEPS raildyn_core)
raildyn_layer(vehicle DEPS raildyn_core)
raildyn_layer(contact DEPS raildyn_core)
raildyn_layer(excitation DEPS raildyn_core)
raildyn_layer(analysis DEPS raildyn_core PkgConfig::FFTW3)
raildyn_layer(solver DEPS raildyn_track raildyn_vehicle raildyn_contact raildyn_excitation raildyn_analysis)
target_link_libraries(raildyn_solver PRIVATE Spectra::Spectra Ceres::ceres)
raildyn_layer(simulation DEPS raildyn_solver raildyn_analysis)
raildyn_layer(io DEPS raildyn_simulation raildyn_analysis tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
if(HDF5_FOUND)
  target_link_libraries(raildyn_io PUBLIC HDF5::HDF5)
  target_compile_definitions(raildyn_io PUBLIC RAILDYN_HAVE_HDF5=1)
endif()

# The command layer (docs/architecture.md): one file per command, each a
# function from a typed request to a typed result; app/ and python/ call it.
raildyn_layer(commands DEPS raildyn_io)

if(RAILDYN_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(RAILDYN_MPI AND MPI_C_FOUND)
  foreach(_layer commands)  # the MPI study (commands/study_mpi.cpp)
    target_link_libraries(raildyn_${_layer} PRIVATE MPI::MPI_C)
    target_compile_definitions(raildyn_${_layer} PRIVATE RAILDYN_HAVE_MPI=1)
  endforeach()
  message(STATUS "raildyn study: MPI ${MPI_C_VERSION} (mpirun -np N raildyn study ...)")
else()
  message(STATUS "raildyn study: threads only (no MPI)")
endif()

add_executable(raildyn app/main.cpp app/analyze_cli.cpp)
target_link_libraries(raildyn PRIVATE raildyn_commands CLI11::CLI11)

# `raildyn plot` runs share/raildyn/plot.py (python3 + matplotlib), found next to
# the executable: <bin>/share/raildyn/plot.py in the build tree (copied here),
# <prefix>/share/raildyn/plot.py when installed.
configure_file(share/raildyn/plot.py ${CMAKE_BINARY_DIR}/share/raildyn/plot.py COPYONLY)
install(TARGETS raildyn RUNTIME DESTINATION bin)
install(FILES share/raildyn/plot.py DESTINATION share/raildyn)

if(RAILDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RAILDYN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RAILDYN_BUILD_PYTHON AND NOT RAILDYN_FUZZ AND pybind11_FOUND)
  add_subdirectory(python)
endif()
if(RAILDYN_FUZZ)
  add_subdirectory(fuzz)
endif()
