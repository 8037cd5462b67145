# FindGmsh: the Gmsh C API (Debian: libgmsh-dev), which ships neither a CMake package nor a
# pkg-config file. Defines the imported target Gmsh::Gmsh (gmshc.h and libgmsh found on this
# machine), Gmsh_FOUND, GMSH_INCLUDE_DIR and GMSH_LIBRARY. Installed beside flexmbConfig.cmake
# so that a user's find_package(flexmb) finds Gmsh the same way when it links the static
# flexmb_fe of a build with structure files.
find_path(GMSH_INCLUDE_DIR gmshc.h)
find_library(GMSH_LIBRARY gmsh)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Gmsh REQUIRED_VARS GMSH_LIBRARY GMSH_INCLUDE_DIR)
if(Gmsh_FOUND AND NOT TARGET Gmsh::Gmsh)
  add_library(Gmsh::Gmsh UNKNOWN IMPORTED)
  set_target_properties(Gmsh::Gmsh PROPERTIES
    IMPORTED_LOCATION "${GMSH_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${GMSH_INCLUDE_DIR}")
endif()
mark_as_advanced(GMSH_INCLUDE_DIR GMSH_LIBRARY)
