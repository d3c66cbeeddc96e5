# tt_proto: the wire schema (tt.v1), generated code only. Generated sources are
# third-party style code: compiled without our warning flags.
set(TT_PROTO_FILES ${CMAKE_CURRENT_SOURCE_DIR}/tt/v1/link.proto)
set(TT_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${TT_PROTO_OUT}/tt/v1)
add_custom_command(
  OUTPUT ${TT_PROTO_OUT}/tt/v1/link.pb.cc ${TT_PROTO_OUT}/tt/v1/link.pb.h
  COMMAND protobuf::protoc --cpp_out=${TT_PROTO_OUT} -I ${CMAKE_CURRENT_SOURCE_DIR} ${TT_PROTO_FILES}
  DEPENDS ${TT_PROTO_FILES} protobuf::protoc
  COMMENT "protoc tt/v1/link.proto"
  VERBATIM)
add_library(tt_proto STATIC ${TT_PROTO_OUT}/tt/v1/link.pb.cc)
target_include_directories(tt_proto SYSTEM PUBLIC ${TT_PROTO_OUT})
target_link_libraries(tt_proto PUBLIC protobuf::libprotobuf)
target_compile_options(tt_proto PRIVATE -w)
