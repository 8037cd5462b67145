# flexmb_fe: FE modal analysis of rectangular plates (docs/fe_modal.md), kept apart from the
# dynamics engine. Needs CHOLMOD (Debian: libsuitesparse-dev) and LAPACK.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
if(NOT CHOLMOD_INCLUDE_DIR OR NOT CHOLMOD_LIBRARY)
  message(WARNING "CHOLMOD not found (Debian: libsuitesparse-dev): building without "
                  "flexmb_fe and the `flexmb modal` command")
  return()
endif()

add_library(flexmb_fe
  fe_element.c
  fe_assemble.c
  fe_lanczos.c
  fe_modes.c)
target_include_directories(flexmb_fe
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(flexmb_fe PUBLIC flexmb PRIVATE ${CHOLMOD_LIBRARY} ${LAPACK_LIBRARIES} m)
set_target_properties(flexmb_fe PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# Regenerate the shipped wing modal files bit for bit (tools/gen_wing_modes.sh records the
# exact commands): cmake --build <build> --target wing_modes
add_custom_target(wing_modes
  COMMAND sh ${PROJECT_SOURCE_DIR}/tools/gen_wing_modes.sh $<TARGET_FILE:flexmb_cli>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "Regenerating models/wings/*.fmbmodal.yaml with flexmb modal"
  VERBATIM)
add_dependencies(wing_modes flexmb_cli)
