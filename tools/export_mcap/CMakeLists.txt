# tt_export_mcap: a rally's logs as one MCAP file for Foxglove (issue 14,
# docs/viewer.md). C++ reads the logs (sim/world's readers) and computes the
# arm's frames (motion_node/kinematics); mcap_writer.mjs writes the file with
# npm's @mcap/core, protobufjs and @foxglove/schemas (package-lock.json,
# installed into the build folder), the tt.v1 schemas as protoc's
# FileDescriptorSet of proto/.
find_program(TT_NPM npm)
find_program(TT_NODE node)
if(NOT TT_NPM OR NOT TT_NODE OR NOT TARGET tt_world)
  message(WARNING "npm or node not found (scripts/install_deps.sh): tt_export_mcap is not built")
  return()
endif()

set(TT_MCAP_NODE_MODULES ${CMAKE_CURRENT_BINARY_DIR}/npm/node_modules CACHE INTERNAL "tt_export_mcap's npm packages")
set(npm_stamp ${CMAKE_CURRENT_BINARY_DIR}/npm/npm_ci.stamp)
add_custom_command(
  OUTPUT ${npm_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/npm
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${CMAKE_CURRENT_BINARY_DIR}/npm
  COMMAND ${TT_NPM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${npm_stamp}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/npm
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci (tools/export_mcap/package-lock.json)"
  VERBATIM)

set(proto_dir ${CMAKE_SOURCE_DIR}/proto)
set(TT_MCAP_DESCRIPTORS ${CMAKE_CURRENT_BINARY_DIR}/tt_v1.desc CACHE INTERNAL "the tt.v1 FileDescriptorSet")
add_custom_command(
  OUTPUT ${TT_MCAP_DESCRIPTORS}
  COMMAND protobuf::protoc --descriptor_set_out=${TT_MCAP_DESCRIPTORS} --include_imports
          -I ${proto_dir} ${proto_dir}/tt/v1/link.proto ${proto_dir}/tt/v1/rally_log.proto
  DEPENDS ${proto_dir}/tt/v1/link.proto ${proto_dir}/tt/v1/rally_log.proto protobuf::protoc
  COMMENT "protoc: the tt.v1 FileDescriptorSet for MCAP schemas"
  VERBATIM)
add_custom_target(tt_export_mcap_runtime ALL DEPENDS ${npm_stamp} ${TT_MCAP_DESCRIPTORS})

tt_library(tt_rally_export SOURCES src/rally_messages.cpp
  DEPS tt_world tt_kinematics
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json)
tt_executable(tt_export_mcap SOURCES app/main.cpp
  DEPS tt_rally_export tt_world tt_core CLI11::CLI11 spdlog::spdlog fmt::fmt)
target_compile_definitions(tt_export_mcap PRIVATE
  TT_NODE="${TT_NODE}"
  TT_MCAP_WRITER="${CMAKE_CURRENT_SOURCE_DIR}/mcap_writer.mjs"
  TT_MCAP_NODE_MODULES="${TT_MCAP_NODE_MODULES}"
  TT_MCAP_DESCRIPTORS="${TT_MCAP_DESCRIPTORS}"
  TT_PROTO_DIR="${proto_dir}")
add_dependencies(tt_export_mcap tt_export_mcap_runtime)
