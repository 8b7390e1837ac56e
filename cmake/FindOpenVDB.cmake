# find_package(OpenVDB): the OpenVDB library and its headers, as the imported target
# OpenVDB::openvdb (with TBB and Imath, whose types its headers use).
#
# OpenVDB's own find module wants Boost.Iostreams' CMake files, which Debian's
# libopenvdb-dev does not pull in; the library and its headers are enough here.
include(FindPackageHandleStandardArgs)
find_package(TBB QUIET)
find_package(Imath QUIET)  # OpenVDB's half type
find_path(OpenVDB_INCLUDE_DIR openvdb/openvdb.h)
find_library(OpenVDB_LIBRARY openvdb)
find_package_handle_standard_args(OpenVDB
  REQUIRED_VARS OpenVDB_LIBRARY OpenVDB_INCLUDE_DIR TBB_FOUND Imath_FOUND)
if(OpenVDB_FOUND AND NOT TARGET OpenVDB::openvdb)
  add_library(OpenVDB::openvdb SHARED IMPORTED)
  set_target_properties(OpenVDB::openvdb PROPERTIES
    IMPORTED_LOCATION ${OpenVDB_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${OpenVDB_INCLUDE_DIR}
    INTERFACE_LINK_LIBRARIES "TBB::tbb;Imath::Imath")
endif()
mark_as_advanced(OpenVDB_INCLUDE_DIR OpenVDB_LIBRARY)
