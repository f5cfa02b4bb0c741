# tinygltf's implementation, compiled once, with Draco support for reading Draco-compressed
# glTF. The transcoder (`gencode compress`) builds on it.
add_library(gencode_tinygltf STATIC tinygltf_impl.cpp)
target_include_directories(gencode_tinygltf PUBLIC ${STB_INCLUDE_DIR})
target_link_libraries(gencode_tinygltf PUBLIC nlohmann_json::nlohmann_json draco::draco)

# The glTF binding (EXT_gencode_compression over tinygltf models) and its commands.
add_library(gencode_gltf STATIC gltf_transcoder.cpp gltf_commands.cpp meshopt_input.cpp)
target_include_directories(gencode_gltf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gencode_gltf PUBLIC gencode_tinygltf gencode_static gencode_io nlohmann_json::nlohmann_json
                      meshoptimizer::meshoptimizer)
