# The tools by job: mesh file formats (mesh_formats/), the fuzz targets (fuzz/), and, with
# GENCODE_TOOLS, everything that needs tinygltf and Draco.
add_subdirectory(mesh_formats)
if(GENCODE_FUZZ)
  add_subdirectory(fuzz)
endif()
if(NOT GENCODE_TOOLS)
  return()
endif()

find_package(draco REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)

# tinygltf's implementation, compiled once, with Draco support for reading Draco-compressed
# glTF. The transcoder (`gencode compress`) builds on it.
add_library(gencode_tinygltf STATIC tinygltf_impl.cpp)
target_include_directories(gencode_tinygltf PUBLIC ${STB_INCLUDE_DIR})
target_link_libraries(gencode_tinygltf PUBLIC nlohmann_json::nlohmann_json draco::draco)

# The Draco baseline the bench compares against.
add_library(gencode_draco_baseline STATIC draco_baseline.cpp)
target_include_directories(gencode_draco_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gencode_draco_baseline PUBLIC draco::draco)

# The glTF transcoder (EXT_gencode_compression over tinygltf models).
add_library(gencode_gltf STATIC gltf_transcoder.cpp gltf_commands.cpp)
target_include_directories(gencode_gltf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gencode_gltf PUBLIC gencode_tinygltf gencode_static nlohmann_json::nlohmann_json)

add_executable(gencode main.cpp)
target_link_libraries(gencode PRIVATE gencode_gltf gencode_static gencode_io nlohmann_json::nlohmann_json)

add_executable(gencode_bench bench.cpp)
target_link_libraries(gencode_bench PRIVATE gencode_gltf gencode_static gencode_io gencode_draco_baseline nlohmann_json::nlohmann_json)

if(GENCODE_TESTS)
  add_executable(gltf_tool_tests test/mesh_io_test.cpp test/draco_baseline_test.cpp test/corpus_roundtrip_test.cpp
    test/tinygltf_test.cpp test/gltf_transcoder_test.cpp test/attribute_corpus_test.cpp)
  target_link_libraries(gltf_tool_tests PRIVATE gencode_gltf gencode_io gencode_draco_baseline gencode_tinygltf gencode_static GTest::gtest_main)
  target_compile_definitions(gltf_tool_tests PRIVATE
    GENCODE_TESTDATA_DIR="${GENCODE_TESTDATA_DIR}" GENCODE_CORPUS_DIR="${GENCODE_CORPUS_DIR}")
  gtest_discover_tests(gltf_tool_tests DISCOVERY_TIMEOUT 60)
  # The bench as a smoke test: both coders' round trips are checked (its exit status); no timing
  # is asserted (times are for the bench's reader, not for tests).
  add_test(NAME bench_smoke COMMAND gencode_bench --repeats 1 ${GENCODE_TESTDATA_DIR}/samples)
  # glTF-Validator (npm, installed into .tools/ by scripts/install_deps.sh) on the transcoder's
  # outputs: the shipped assets, and the corpus when it is there.
  add_test(NAME gltf_validator COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/gltf_validator_test.sh $<TARGET_FILE:gencode>
           ${CMAKE_SOURCE_DIR}/.tools ${GENCODE_TESTDATA_DIR}/gltf ${GENCODE_CORPUS_DIR}/gltf)
  add_test(NAME gencode_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.sh $<TARGET_FILE:gencode> ${GENCODE_TESTDATA_DIR})
endif()

# EXT_gencode_compression against KHR_draco_mesh_compression (draco_transcoder) on glTF assets.
add_executable(gencode_gltf_bench gltf_bench.cpp)
target_link_libraries(gencode_gltf_bench PRIVATE gencode_gltf)

# Attribute bytes against Draco's on glTF triangle primitives (see the file's header).
add_executable(gencode_attribute_bench attribute_bench.cpp)
target_link_libraries(gencode_attribute_bench PRIVATE gencode_static gencode_tinygltf)
