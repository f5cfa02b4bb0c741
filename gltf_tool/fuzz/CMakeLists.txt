# libFuzzer targets for the tools (GENCODE_FUZZ, clang). They land in the top of the build tree
# beside fuzz_decode, where scripts/test.sh runs them.

# The mesh readers need nothing but the standard library.
add_executable(fuzz_mesh_io fuzz_mesh_io.cpp)
target_link_libraries(fuzz_mesh_io PRIVATE gencode_io)
target_link_options(fuzz_mesh_io PRIVATE -fsanitize=fuzzer)

# The glTF binding's decoder: header-only tinygltf, no Draco, no image codecs, so the
# transcoder is compiled here rather than linked from the tools' library.
find_package(nlohmann_json 3 REQUIRED)
find_package(meshoptimizer REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
add_executable(fuzz_gltf_decompress fuzz_gltf_decompress.cpp ../gltf/gltf_transcoder.cpp ../gltf/meshopt_input.cpp
               ../gltf/task_pool.cpp)
target_include_directories(fuzz_gltf_decompress PRIVATE ../gltf ${STB_INCLUDE_DIR})
target_link_libraries(fuzz_gltf_decompress PRIVATE gencode_static gencode_io nlohmann_json::nlohmann_json
                      meshoptimizer::meshoptimizer)
target_link_options(fuzz_gltf_decompress PRIVATE -fsanitize=fuzzer)

set_target_properties(fuzz_mesh_io fuzz_gltf_decompress PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
