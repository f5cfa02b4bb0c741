# The Draco baseline the benches compare against (Draco in process, draco_encoder's settings).
add_library(gencode_draco_baseline STATIC draco_baseline.cpp)
target_include_directories(gencode_draco_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gencode_draco_baseline PUBLIC draco::draco)

# GEncode and Draco side by side on the same mesh files and quantisation.
add_executable(gencode_bench bench.cpp)
target_link_libraries(gencode_bench PRIVATE gencode_cli_options gencode_gltf gencode_static gencode_io
                      gencode_draco_baseline nlohmann_json::nlohmann_json)

# EXT_gencode_compression against KHR_draco_mesh_compression (draco_transcoder) on glTF assets.
add_executable(gencode_gltf_bench gltf_bench.cpp)
target_link_libraries(gencode_gltf_bench PRIVATE gencode_cli_options gencode_gltf)

# Attribute bytes against Draco's on glTF triangle primitives (see the file's header).
add_executable(gencode_attribute_bench attribute_bench.cpp)
target_link_libraries(gencode_attribute_bench PRIVATE gencode_cli_options gencode_gltf gencode_static gencode_tinygltf)

set_target_properties(gencode_bench gencode_gltf_bench gencode_attribute_bench
                      PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${GENCODE_TOOLS_BINARY_DIR})
