# flocktrack::proto — protobuf schemas of scenarios and run records.
# (flocktrack.idl, the DDS wire types, is compiled by each backend in
# transport/<vendor>/ with its vendor's IDL compiler.)
add_library(flocktrack_proto scenario.proto record.proto)
add_library(flocktrack::proto ALIAS flocktrack_proto)
protobuf_generate(TARGET flocktrack_proto LANGUAGE cpp PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(flocktrack_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(flocktrack_proto PUBLIC protobuf::libprotobuf)
set_target_properties(flocktrack_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
