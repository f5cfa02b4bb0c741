# The one option parser, shared by the gencode command and the benches.
add_library(gencode_cli_options STATIC options.cpp)
target_include_directories(gencode_cli_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gencode_cli_options PUBLIC gencode_gltf gencode_static)

# gencode: encode / decode / info / dump on mesh files and streams, compress / decompress /
# info / dump on glTF.
add_executable(gencode main.cpp stream_commands.cpp dump.cpp)
target_link_libraries(gencode PRIVATE gencode_cli_options gencode_gltf_commands gencode_static gencode_io nlohmann_json::nlohmann_json)
set_target_properties(gencode PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${GENCODE_TOOLS_BINARY_DIR})
install(TARGETS gencode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
