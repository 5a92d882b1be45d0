cmake_minimum_required(VERSION 3.15...3.31)
# The version lives in one place, the Python package's _version.py (the
# wheel, the sdist and the add-on's manifest read it too).
file(STRINGS cpp/python/dragonfly_core/_version.py _dragonfly_version_line REGEX "^__version__ = ")
string(REGEX REPLACE "^__version__ = \"([0-9.]+)\".*" "\\1" _dragonfly_version "${_dragonfly_version_line}")
project(dragonfly_flight VERSION ${_dragonfly_version} LANGUAGES CXX)

# One build for everything: the core library, the Python module
# (dragonfly_core._core, also what `pip install .` builds through
# scikit-build-core), the GoogleTest unit tests and the Google Benchmark
# benchmarks. A pip build (SKBUILD) needs only the module.
if(SKBUILD)
  set(_dragonfly_dev OFF)
else()
  set(_dragonfly_dev ON)
endif()
option(DRAGONFLY_BUILD_PYTHON "Build the dragonfly_core Python module" ON)
option(DRAGONFLY_BUILD_TESTS "Build the C++ unit tests (GoogleTest)" ${_dragonfly_dev})
option(DRAGONFLY_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ${_dragonfly_dev})
option(DRAGONFLY_WERROR "Treat compiler warnings as errors (CI's GCC and Clang builds)" OFF)
# scripts/test.sh builds the tests (and the module) with address,undefined:
# a memory error or undefined behaviour then fails the run.
set(DRAGONFLY_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
if(DRAGONFLY_SANITIZE)
  add_compile_options(-fsanitize=${DRAGONFLY_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${DRAGONFLY_SANITIZE})
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# GLM from the system (Debian: libglm-dev). Its CMake package exists on
# Debian 12 and sid; the header alone is accepted as a fallback.
find_package(glm CONFIG QUIET)
if(NOT TARGET glm::glm)
  find_path(GLM_INCLUDE_DIR glm/glm.hpp)
  if(NOT GLM_INCLUDE_DIR)
    message(FATAL_ERROR
      "GLM was not found. Install the Debian/Ubuntu package libglm-dev "
      "(sudo apt-get install libglm-dev), or point CMAKE_PREFIX_PATH at a GLM installation.")
  endif()
  add_library(glm::glm INTERFACE IMPORTED)
  set_target_properties(glm::glm PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${GLM_INCLUDE_DIR}")
endif()

set(DRAGONFLY_CORE_SOURCES
  cpp/core/fourier_series.cpp
  cpp/core/parameters.cpp
  cpp/core/gait_table.cpp
  cpp/core/attitude_table.cpp
  cpp/core/species.cpp
  cpp/core/wing_kinematics.cpp
  cpp/core/aerodynamics.cpp
  cpp/core/wake.cpp
  cpp/core/body.cpp
  cpp/core/inertia.cpp
  cpp/core/attitude_control.cpp
  cpp/core/attitude_trim.cpp
  cpp/core/dragonfly.cpp
  cpp/core/wind.cpp
  cpp/core/interception.cpp
  cpp/core/obstacles.cpp
  cpp/core/scene.cpp
  cpp/core/scene_reader.cpp
  cpp/core/target_track.cpp
  cpp/core/route.cpp
  cpp/core/perch_queue.cpp
  cpp/core/steering.cpp
  cpp/core/pilot_model.cpp
  cpp/core/pilot_transition.cpp
  cpp/core/pilot.cpp
  cpp/core/swarm.cpp
  cpp/core/avoidance.cpp
  cpp/core/worker_pool.cpp
  cpp/core/recorder.cpp
  cpp/core/world.cpp
  cpp/core/world_units.cpp
  cpp/core/simulation.cpp
  cpp/core/trim.cpp
  cpp/core/start.cpp
  cpp/core/message.cpp
  cpp/core/budget.cpp
  cpp/core/envelope.cpp
  cpp/core/batch.cpp
  cpp/core/batch_scalar.cpp
)
# The batched step's SIMD kernels (docs/DEVELOPERS.md, "The batch layout"):
# xsimd (Debian: libxsimd-dev, header-only), one file per instruction set,
# each compiled for its own and chosen at run time (batch.cpp). Without
# xsimd, or off x86-64, the batch runs its scalar kernel: the same bits.
find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp)
set(_dragonfly_batch_x86 OFF)
if(XSIMD_INCLUDE_DIR AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang"
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_dragonfly_batch_x86 ON)
  set(_dragonfly_batch_arch sse2 "-msse2" avx2 "-mavx2" avx512 "-mavx512f")
  set(_dragonfly_batch_wide "")
  while(_dragonfly_batch_arch)
    list(POP_FRONT _dragonfly_batch_arch _name _flag)
    list(APPEND _dragonfly_batch_wide cpp/core/batch_${_name}.cpp)
    # Not -mfma: the kernels' multiplies and adds stay separate. No LTO:
    # nothing of this file may be inlined into, or chosen by the linker
    # for, code that runs on processors without the instruction set.
    set_source_files_properties(cpp/core/batch_${_name}.cpp PROPERTIES COMPILE_OPTIONS "${_flag};-fno-lto")
  endwhile()
elseif(NOT XSIMD_INCLUDE_DIR)
  message(WARNING "xsimd was not found (Debian: libxsimd-dev): the batched step runs its scalar kernel only")
endif()
add_library(dragonfly_core_lib STATIC ${DRAGONFLY_CORE_SOURCES})
if(_dragonfly_batch_x86)
  # Their own object library: built without LTO, and the objects a test
  # looks at (scripts/check_batch_objects.sh).
  add_library(dragonfly_batch_wide OBJECT ${_dragonfly_batch_wide})
  target_include_directories(dragonfly_batch_wide PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/core ${XSIMD_INCLUDE_DIR})
  target_link_libraries(dragonfly_batch_wide PRIVATE glm::glm)
  target_sources(dragonfly_core_lib PRIVATE $<TARGET_OBJECTS:dragonfly_batch_wide>)
  target_compile_definitions(dragonfly_core_lib PRIVATE DRAGONFLY_BATCH_X86=1)
endif()
# The step calls across files (kinematics, aerodynamics, wake, body): link-time
# optimisation lets the compiler inline them.
include(CheckIPOSupported)
check_ipo_supported(RESULT _dragonfly_ipo OUTPUT _dragonfly_ipo_message LANGUAGES CXX)
# Clang's LTO objects need a linker plugin that Debian's GNU ld lacks (the
# archive of bitcode is "file format not recognized"): on Linux, Clang
# builds (CI's warning check) go without it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(_dragonfly_ipo OFF)
endif()
if(DRAGONFLY_SANITIZE)
  set(_dragonfly_ipo OFF)
endif()
if(_dragonfly_ipo)
  set_property(TARGET dragonfly_core_lib PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
endif()
target_include_directories(dragonfly_core_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp/core)
target_link_libraries(dragonfly_core_lib PUBLIC glm::glm)
find_package(Threads REQUIRED)
target_link_libraries(dragonfly_core_lib PUBLIC Threads::Threads)
# Same bits on every build of the same compiler: no fused multiply-add
# contraction behind our back, no fast-math. Warnings: all of GCC's and
# Clang's usual ones, pedantic ISO C++ (the tests and benchmarks too).
set(DRAGONFLY_WARNINGS "")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(DRAGONFLY_WARNINGS -Wall -Wextra -Wpedantic)
  if(DRAGONFLY_WERROR)
    list(APPEND DRAGONFLY_WARNINGS -Werror)
  endif()
  target_compile_options(dragonfly_core_lib PRIVATE ${DRAGONFLY_WARNINGS} -ffp-contract=off)
  if(TARGET dragonfly_batch_wide)
    target_compile_options(dragonfly_batch_wide PRIVATE ${DRAGONFLY_WARNINGS} -ffp-contract=off)
  endif()
elseif(MSVC)
  # Visual C++ contracts no floating point unless /fp:fast or /fp:contract.
  target_compile_options(dragonfly_core_lib PRIVATE /W4 /fp:precise)
endif()

if(DRAGONFLY_BUILD_PYTHON)
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                    OUTPUT_VARIABLE _pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    find_package(pybind11 CONFIG HINTS "${_pybind11_dir}")
  endif()
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR
      "pybind11 was not found: `pip install pybind11` (or Debian's python3-pybind11), "
      "or configure with -DDRAGONFLY_BUILD_PYTHON=OFF.")
  endif()
  pybind11_add_module(_core MODULE cpp/python/bindings.cpp)
  target_link_libraries(_core PRIVATE dragonfly_core_lib)
  target_compile_options(_core PRIVATE ${DRAGONFLY_WARNINGS})
  # A wheel must load on other Linux distributions than the one that built
  # it: the C++ runtime goes inside the module (only glibc stays a shared
  # dependency, which auditwheel's manylinux tag states), its symbols hidden
  # so that they never meet the host's (Blender's own libstdc++).
  if(SKBUILD AND CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_link_options(_core PRIVATE -static-libstdc++ -static-libgcc -Wl,--exclude-libs,ALL)
  endif()
  if(SKBUILD)
    install(TARGETS _core LIBRARY DESTINATION dragonfly_core)
  else()
    # A developer build drops the module next to the package sources' copy
    # in the build tree, so PYTHONPATH=build/python works without installing.
    set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/dragonfly_core)
    file(GLOB _pkg_files ${CMAKE_CURRENT_SOURCE_DIR}/cpp/python/dragonfly_core/*.py)
    foreach(_f ${_pkg_files})
      get_filename_component(_name ${_f} NAME)
      configure_file(${_f} ${CMAKE_BINARY_DIR}/python/dragonfly_core/${_name} COPYONLY)
    endforeach()
  endif()
endif()

if(DRAGONFLY_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG QUIET)
  if(NOT TARGET GTest::gtest_main)
    find_package(GTest QUIET)
  endif()
  if(NOT TARGET GTest::gtest_main)
    message(FATAL_ERROR "GoogleTest was not found: install libgtest-dev, or configure with -DDRAGONFLY_BUILD_TESTS=OFF.")
  endif()
  file(GLOB DRAGONFLY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/*.cpp)
  add_executable(dragonfly_tests ${DRAGONFLY_TEST_SOURCES})
  target_link_libraries(dragonfly_tests PRIVATE dragonfly_core_lib GTest::gtest_main)
  target_compile_options(dragonfly_tests PRIVATE ${DRAGONFLY_WARNINGS})
  include(GoogleTest)
  gtest_discover_tests(dragonfly_tests)
  # The SIMD kernels' machine code: no FMA or estimates, no symbol another
  # file could take from them (scripts/check_batch_objects.sh).
  find_program(DRAGONFLY_OBJDUMP objdump)
  find_program(DRAGONFLY_NM nm)
  if(_dragonfly_batch_x86 AND DRAGONFLY_OBJDUMP AND DRAGONFLY_NM)
    add_test(NAME BatchObjects.NoFmaNoEstimatesNoSharedSymbols
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_batch_objects.sh
                     $<TARGET_OBJECTS:dragonfly_batch_wide>)
  endif()
endif()

if(DRAGONFLY_BUILD_BENCH)
  find_package(benchmark CONFIG QUIET)
  if(NOT TARGET benchmark::benchmark)
    message(FATAL_ERROR "Google Benchmark was not found: install libbenchmark-dev, or configure with -DDRAGONFLY_BUILD_BENCH=OFF.")
  endif()
  add_executable(dragonfly_bench bench/bench_step.cpp)
  target_link_libraries(dragonfly_bench PRIVATE dragonfly_core_lib benchmark::benchmark)
  target_compile_options(dragonfly_bench PRIVATE ${DRAGONFLY_WARNINGS})
endif()
