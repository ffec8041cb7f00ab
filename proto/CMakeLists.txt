# Wire messages, the run-config schema and checkpoints.
add_library(irvic_proto STATIC irvic/config.proto irvic/wire.proto irvic/checkpoint.proto irvic/experiment.proto)
protobuf_generate(TARGET irvic_proto LANGUAGE cpp
  IMPORT_DIRS "${CMAKE_CURRENT_SOURCE_DIR}"
  PROTOC_OUT_DIR "${CMAKE_CURRENT_BINARY_DIR}")
target_include_directories(irvic_proto PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(irvic_proto PUBLIC protobuf::libprotobuf)
target_compile_options(irvic_proto PRIVATE -Wno-unused-parameter)
