cmake_minimum_required(VERSION 3.18)
project(flexmb VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release flags: CMake's default for Release, -O3 -DNDEBUG (override with
# -DCMAKE_C_FLAGS_RELEASE=...). No -ffast-math and no -march: -std=c11 keeps floating-point
# contraction off, so -O3 gives bit-identical results to -O2 (checked on V1-V3 and a mission).

option(FLEXMB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLEXMB_BUILD_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra -Werror)
add_compile_definitions(_XOPEN_SOURCE=700)
if(FLEXMB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd) # libccd: collision narrow phase
find_package(LAPACK REQUIRED)
# SUNDIALS (Debian libsundials-dev, 6.x): CVODE and ARKODE for the adaptive integrators.
set(FLEXMB_SUNDIALS_LIBS "")
foreach(lib sundials_cvode sundials_arkode sundials_nvecserial sundials_sunmatrixdense
    sundials_sunlinsoldense)
  find_library(FLEXMB_${lib}_LIBRARY NAMES ${lib} REQUIRED)
  list(APPEND FLEXMB_SUNDIALS_LIBS ${FLEXMB_${lib}_LIBRARY})
endforeach()
find_path(FLEXMB_SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)

# The library, layer by layer (docs/architecture.md): a folder includes only its own
# headers and those of the layers listed before it (tools/check_layers.sh).
set(FLEXMB_SOURCES
  # util
  src/util/clock.c
  src/util/error.c
  # engine
  src/engine/articulated.c
  src/engine/body_inertia.c
  src/engine/composite.c
  src/engine/data.c
  src/engine/euler_guard.c
  src/engine/forward.c
  src/engine/hinges.c
  src/engine/jourdain.c
  src/engine/outputs.c
  src/engine/solver_cholesky.c
  src/engine/solver_gauss.c
  src/engine/solver_tree.c
  src/engine/topology.c
  # compiler
  src/compiler/model_compile.c
  # integrate
  src/integrate/advance.c
  src/integrate/integrators.c
  src/integrate/stepper.c
  src/integrate/sun_compat.c
  src/integrate/sundials.c
  # contact
  src/contact/collision.c
  src/contact/contact.c
  # io
  src/io/csv.c
  src/mission/mission_file.c
  src/io/modal_file.c
  src/io/model_file.c
  src/io/number_format.c
  src/io/scenario_file.c
  src/io/signal.c
  src/io/yaml_read.c
  # run
  src/run/columns.c
  src/run/compare.c
  src/run/run_options.c
  src/run/simulate.c
  # mission
  src/mission/inverse_kinematics.c
  src/mission/joint_control.c
  src/mission/mission.c
  src/mission/planner.c
  # capture
  src/capture/capture.c
  src/capture/capture_run.c
)
add_library(flexmb ${FLEXMB_SOURCES})
target_include_directories(flexmb PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(flexmb PRIVATE PkgConfig::FYAML PkgConfig::CCD ${LAPACK_LIBRARIES} ${FLEXMB_SUNDIALS_LIBS}
  PUBLIC m)
target_include_directories(flexmb PRIVATE ${FLEXMB_SUNDIALS_INCLUDE_DIR})
set_target_properties(flexmb PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# FE modal analysis (kept apart from the dynamics engine).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/fe/CMakeLists.txt)
  add_subdirectory(src/fe)
endif()

# Command-line driver.
add_executable(flexmb_cli
  cli/main.c
  cli/cmd_run.c
  cli/cmd_capture.c
  cli/cmd_mission.c
  cli/cmd_compare.c
  cli/cmd_eval.c
  cli/cmd_bench.c
  cli/cmd_modal.c)
set_target_properties(flexmb_cli PROPERTIES OUTPUT_NAME flexmb)
target_link_libraries(flexmb_cli PRIVATE flexmb)
string(TOUPPER "${CMAKE_BUILD_TYPE}" FLEXMB_BT)
target_compile_definitions(flexmb_cli PRIVATE FLEXMB_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models"
  FLEXMB_C_FLAGS="${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${FLEXMB_BT}}")
if(TARGET flexmb_fe AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_modal.c)
  target_link_libraries(flexmb_cli PRIVATE flexmb_fe)
  target_compile_definitions(flexmb_cli PRIVATE FLEXMB_HAVE_FE=1)
endif()

# Install: library, headers, CLI, pkg-config and CMake package config.
install(TARGETS flexmb flexmb_cli EXPORT flexmbTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/flexmb DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT flexmbTargets NAMESPACE flexmb:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexmb)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/flexmbConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flexmbConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexmb)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flexmbConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexmbConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/flexmbConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexmb)
# relocatable pkg-config file: prefix relative to the .pc file's own directory
file(RELATIVE_PATH FLEXMB_PC_REL "/r/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/r")
set(FLEXMB_PC_PREFIX "\${pcfiledir}/${FLEXMB_PC_REL}")
configure_file(cmake/flexmb.pc.in ${CMAKE_CURRENT_BINARY_DIR}/flexmb.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexmb.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(FLEXMB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(examples) # option FLEXMB_BUILD_EXAMPLES (default ON)

# Performance tools (docs/performance.md): a small driver for callgrind counts
# (tools/callgrind_count.sh) and, when MuJoCo (Debian libmujoco-dev) is installed, the
# flexmb-vs-MuJoCo comparison on the same rigid model.
add_executable(flexmb_perf_driver tools/perf_driver.c)
target_link_libraries(flexmb_perf_driver PRIVATE flexmb)
find_library(FLEXMB_MUJOCO_LIBRARY NAMES mujoco)
find_path(FLEXMB_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
if(FLEXMB_MUJOCO_LIBRARY AND FLEXMB_MUJOCO_INCLUDE_DIR)
  add_executable(flexmb_vs_mujoco tools/mujoco_compare/mujoco_compare.c)
  target_include_directories(flexmb_vs_mujoco PRIVATE ${FLEXMB_MUJOCO_INCLUDE_DIR})
  target_link_libraries(flexmb_vs_mujoco PRIVATE flexmb ${FLEXMB_MUJOCO_LIBRARY})
  target_compile_definitions(flexmb_vs_mujoco PRIVATE
    FLEXMB_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")
  if(FLEXMB_BUILD_TESTS)
    # same system in both engines: V2 hinge angles and base position after 1 s within 1e-6
    add_test(NAME mujoco_agreement COMMAND flexmb_vs_mujoco --check-only)
  endif()
  message(STATUS "MuJoCo found (${FLEXMB_MUJOCO_LIBRARY}): building flexmb_vs_mujoco")
else()
  message(STATUS "MuJoCo not found (libmujoco-dev): flexmb_vs_mujoco is not built")
endif()
