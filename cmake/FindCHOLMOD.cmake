# FindCHOLMOD: SuiteSparse's CHOLMOD (Debian: libsuitesparse-dev), which ships neither a CMake
# package nor a pkg-config file in its 5.x releases. Defines the imported target
# CHOLMOD::CHOLMOD (include directory and library found on this machine), CHOLMOD_FOUND,
# CHOLMOD_INCLUDE_DIR and CHOLMOD_LIBRARY. Installed beside flexmbConfig.cmake so that a user's
# find_package(flexmb) finds CHOLMOD the same way when it links the static flexmb_fe.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR)
if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::CHOLMOD)
  add_library(CHOLMOD::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
endif()
mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY)
