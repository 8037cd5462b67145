# libFuzzer harnesses of the file readers (FLEXMB_FUZZ=ON, clang; tools/fuzz.sh builds and runs
# them, with the seed corpora and dictionaries of this folder). The whole build then carries
# -fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow (CMakeLists.txt); the
# harnesses add libFuzzer's main.
set(FLEXMB_FUZZERS model scenario capture modal trace table urdf)
add_custom_target(fuzzers)
foreach(f ${FLEXMB_FUZZERS})
  add_executable(fuzz_${f} fuzz_${f}.c fuzz_common.c)
  target_link_libraries(fuzz_${f} PRIVATE flexmb m)
  target_include_directories(fuzz_${f} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(fuzz_${f} PRIVATE FLEXMB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${f} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_${f})
endforeach()
# The study reader (flexmb-study), and the structure reader when the FE library is built with
# Gmsh (its reader is part of it; nothing is meshed; its header includes CHOLMOD's).
set(FLEXMB_FUZZERS_MORE study)
if(TARGET flexmb_fe AND FLEXMB_HAVE_GMSH)
  list(APPEND FLEXMB_FUZZERS_MORE structure)
endif()
foreach(f ${FLEXMB_FUZZERS_MORE})
  add_executable(fuzz_${f} fuzz_${f}.c fuzz_common.c)
  target_include_directories(fuzz_${f} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(fuzz_${f} PRIVATE FLEXMB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${f} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_${f})
endforeach()
target_link_libraries(fuzz_study PRIVATE flexmb m)
if(TARGET fuzz_structure)
  target_include_directories(fuzz_structure PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(fuzz_structure PRIVATE flexmb_fe flexmb m)
endif()
