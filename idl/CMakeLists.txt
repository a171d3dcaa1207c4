# btrl_proto: protobuf schemas (sweep configs users write, the checkpoint layout), compiled with
# protoc at build time into the build tree as idl/<name>.pb.{h,cc} (include "idl/<name>.pb.h").
# (DDS IDL for fastddsgen will live here too.)
find_package(Protobuf REQUIRED)

set(BTRL_PROTOS sweep_config checkpoint)
set(BTRL_PROTO_SRCS)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/idl)
foreach(p ${BTRL_PROTOS})
  set(out ${PROJECT_BINARY_DIR}/idl/${p}.pb.cc ${PROJECT_BINARY_DIR}/idl/${p}.pb.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND protobuf::protoc --proto_path=${PROJECT_SOURCE_DIR} --cpp_out=${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR}/idl/${p}.proto
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/${p}.proto protobuf::protoc
    COMMENT "protoc idl/${p}.proto"
    VERBATIM)
  list(APPEND BTRL_PROTO_SRCS ${PROJECT_BINARY_DIR}/idl/${p}.pb.cc)
endforeach()

add_library(btrl_proto ${BTRL_PROTO_SRCS})
target_link_libraries(btrl_proto PUBLIC protobuf::libprotobuf)
target_include_directories(btrl_proto PUBLIC ${PROJECT_BINARY_DIR})
# Generated code is not ours to warn about.
target_compile_options(btrl_proto PRIVATE -w)
