# tinygltf's implementation, compiled once, with Draco support for reading Draco-compressed
# glTF. The transcoder (`gencode compress`) builds on it.
add_library(gencode_tinygltf STATIC tinygltf_impl.cpp)
target_include_directories(gencode_tinygltf PUBLIC ${STB_INCLUDE_DIR})
target_link_libraries(gencode_tinygltf PUBLIC nlohmann_json::nlohmann_json draco::draco)

# The glTF binding (EXT_gencode_compression over tinygltf models), installed for engines as
# gencode::gltf: it does not contain tinygltf's implementation, which an engine compiles itself
# (here gencode_tinygltf gives it to the tools and tests).
find_package(Threads REQUIRED)
add_library(gencode_gltf STATIC gltf_transcoder.cpp meshopt_input.cpp task_pool.cpp)
# Installed as include/gencode/gltf_transcoder.h (#include <gencode/gltf_transcoder.h>).
target_include_directories(gencode_gltf PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(gencode_gltf PUBLIC gencode_static Threads::Threads $<BUILD_INTERFACE:gencode_tinygltf>
                      PRIVATE gencode_io $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> meshoptimizer::meshoptimizer)
set_target_properties(gencode_gltf PROPERTIES EXPORT_NAME gltf)
add_library(gencode::gltf ALIAS gencode_gltf)
install(TARGETS gencode_gltf EXPORT gencodeGltfTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES gltf_transcoder.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gencode)

# The glTF commands of the CLI (compress, decompress, info; batches).
add_library(gencode_gltf_commands STATIC gltf_commands.cpp batch.cpp)
target_include_directories(gencode_gltf_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gencode_gltf_commands PUBLIC gencode_gltf gencode_io nlohmann_json::nlohmann_json)
