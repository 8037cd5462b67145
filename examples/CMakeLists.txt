# Examples: short programs on the public API alone (include/flexmb/*.h).
option(FLEXMB_BUILD_EXAMPLES "Build the examples" ON)
if(NOT FLEXMB_BUILD_EXAMPLES)
  return()
endif()

# CVODE on a shipped model without a scenario file
add_executable(cvode_model cvode_model.c)
target_link_libraries(cvode_model PRIVATE flexmb)
if(FLEXMB_BUILD_TESTS)
  # free motion: energy and momenta stay at their initial values within 1000 rtol
  add_test(NAME example_cvode_model
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_invariants.sh $<TARGET_FILE:cvode_model>
      ${PROJECT_SOURCE_DIR}/models/post_impact_flex.yaml)
endif()

# The README's example (the whole program behind its lines), run from the source tree
add_executable(quick_start quick_start.c)
target_link_libraries(quick_start PRIVATE flexmb)
if(FLEXMB_BUILD_TESTS)
  add_test(NAME example_quick_start COMMAND quick_start WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(example_quick_start PROPERTIES
    PASS_REGULAR_EXPRESSION "^t = 20 s, kinetic energy [0-9.]+ J, angular momentum")
endif()
