# Project-wide helpers: warnings, sanitizers, and one-line library, test and
# executable definitions so every folder's CMakeLists stays a few lines long.

# Flags every target of ours gets (not third-party code).
function(tt_apply_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(TT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(TT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TT_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Adds every immediate sub-folder that holds a CMakeLists.txt, so a new module
# needs no edit of its parent.
function(tt_add_subdirs)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child IN LISTS children)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

# tt_library(NAME SOURCES a.cpp ... DEPS lib ... [PRIVATE_DEPS lib ...])
# A static library whose public headers live in <folder>/include.
function(tt_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  tt_apply_flags(${name})
endfunction()

# tt_executable(NAME SOURCES main.cpp DEPS lib ...)
function(tt_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  tt_apply_flags(${name})
endfunction()

# tt_test(NAME SOURCES a_test.cpp ... DEPS lib ... [LABELS unit|integration|slow] [TIMEOUT s] [SERIAL])
# A GoogleTest binary registered with CTest test by test. Label "unit" tests
# are also run under the sanitizer build in CI, so keep them fast.
function(tt_test name)
  cmake_parse_arguments(ARG "SERIAL" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  if("unit" IN_LIST ARG_LABELS)
    # Collected for tt_unit_tests: the sanitizer flavour builds only these.
    set_property(GLOBAL APPEND PROPERTY TT_UNIT_TEST_TARGETS ${name})
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TT_CONFIG_DIR="${TT_CONFIG_DIR}"
    TT_SHARED_DATA_DIR="${TT_SHARED_DATA_DIR}"
    TT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  tt_apply_flags(${name})
  # SERIAL: ctest runs these alone (real-time runs under user-mode Linux,
  # whose timing the other tests' load would only blur).
  set(serial FALSE)
  if(ARG_SERIAL)
    set(serial TRUE)
  endif()
  include(GoogleTest)
  gtest_discover_tests(${name}
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT} RUN_SERIAL ${serial}
    DISCOVERY_TIMEOUT 60)
endfunction()

# tt_benchmark(NAME SOURCES b.cpp ... DEPS lib ...)
function(tt_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    TT_CONFIG_DIR="${TT_CONFIG_DIR}"
    TT_SHARED_DATA_DIR="${TT_SHARED_DATA_DIR}")
  tt_apply_flags(${name})
endfunction()
