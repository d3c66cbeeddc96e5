# libFuzzer targets (clang, TT_FUZZ=ON; scripts/build.sh fuzz, run by
# scripts/run_fuzzers.sh). Nothing at all when TT_FUZZ is OFF.
if(NOT TT_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TT_FUZZ needs clang (libFuzzer); configure with CMAKE_CXX_COMPILER=clang++")
endif()

# The code under test is compiled into the fuzzer itself so it carries the
# coverage instrumentation; generated protobuf and tt_core are linked as is.
set(TT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g)
set(TT_WIRE_DIR ${PROJECT_SOURCE_DIR}/common/wire)
add_executable(fuzz_wire_stream fuzz_wire_stream.cpp
  ${TT_WIRE_DIR}/src/framing.cpp ${TT_WIRE_DIR}/src/observation.cpp
  ${TT_WIRE_DIR}/src/clock_sync.cpp ${TT_WIRE_DIR}/src/validation.cpp
  ${TT_WIRE_DIR}/src/envelope_parser.cpp)
target_include_directories(fuzz_wire_stream PRIVATE ${TT_WIRE_DIR}/include)
target_link_libraries(fuzz_wire_stream PRIVATE tt_proto tt_core)
target_compile_options(fuzz_wire_stream PRIVATE ${TT_FUZZ_FLAGS})
target_link_options(fuzz_wire_stream PRIVATE ${TT_FUZZ_FLAGS})
tt_apply_flags(fuzz_wire_stream)

# scripts/test.sh builds just this, not the whole tree, in the fuzz flavour.
add_custom_target(tt_fuzzers DEPENDS fuzz_wire_stream)
