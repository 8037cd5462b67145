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

# A control loop of one's own (docs/c_api.md): the same PD controller at 1 kHz and sampled at
# 50 Hz with its torques held, on the post-impact flexible model, with the run's guards on; a
# step of 0.05 s on its 13.5 Hz coupled system is stopped before it moves, a derivative gain
# the 50 Hz sampling makes unstable when the monitor sees the drift
add_executable(pd_loop pd_loop.c)
target_link_libraries(pd_loop PRIVATE flexmb)
if(FLEXMB_BUILD_TESTS)
  add_test(NAME example_pd_loop_1khz COMMAND pd_loop models/post_impact_flex.yaml --rate 1000
    --dt 0.001 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME example_pd_loop_50hz COMMAND pd_loop models/post_impact_flex.yaml --rate 50
    --dt 0.001 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(example_pd_loop_1khz example_pd_loop_50hz PROPERTIES
    PASS_REGULAR_EXPRESSION "largest joint error 0\\.0[0-4][0-9]* rad.*\nhealth: energy drift [0-9.e-]+, momentum drift [0-9.e-]+ \\(checked\\), 5001 samples, 0 warnings")
  add_test(NAME example_pd_loop_guard COMMAND pd_loop models/post_impact_flex.yaml --rate 20
    --dt 0.05 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(example_pd_loop_guard PROPERTIES
    PASS_REGULAR_EXPRESSION "stopped after 0 steps: dt: dt = 0\\.05 s is too large")
  add_test(NAME example_pd_loop_unstable COMMAND pd_loop models/post_impact_flex.yaml --rate 50
    --dt 0.001 --kd 1500 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(example_pd_loop_unstable PROPERTIES
    PASS_REGULAR_EXPRESSION "stopped after [0-9]+ steps: [a-z ]*momentum: .* drifted by")
endif()
