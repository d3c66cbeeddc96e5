# Each folder is one library; see cmake/TtHelpers.cmake.
tt_add_subdirs()
