# Every sub-folder with a CMakeLists.txt is one module (see cmake/TtHelpers.cmake).
tt_add_subdirs()
