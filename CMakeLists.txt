cmake_minimum_required(VERSION 3.20)
project(gencode VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GENCODE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GENCODE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(GENCODE_TOOLS "Build gltf_tool (needs tinygltf, Draco)" ON)
option(GENCODE_TESTS "Build the tests (needs GoogleTest)" ON)

# Bit-exactness: no fused multiply-add contraction, no fast-math, anywhere.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers -ffp-contract=off -fno-fast-math)
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
if(GENCODE_FUZZ)
  # Coverage instrumentation for the library; the fuzz targets add the libFuzzer driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -g -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GENCODE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=address,undefined)
endif()

if(GENCODE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Where the shared corpus lives, when it is there (tests that use it skip nothing else).
set(GENCODE_CORPUS_DIR "${CMAKE_SOURCE_DIR}/../shared/corpus" CACHE PATH "The shared mesh corpus")
set(GENCODE_TESTDATA_DIR "${CMAKE_SOURCE_DIR}/testdata")

add_subdirectory(codec)
if(GENCODE_TOOLS)
  add_subdirectory(gltf_tool)
endif()
if(GENCODE_TESTS AND GENCODE_TOOLS)
  add_subdirectory(conformance)
endif()
if(GENCODE_FUZZ)
  # The mesh readers need nothing but the standard library, so they are fuzzed without the tools.
  add_executable(fuzz_mesh_io gltf_tool/fuzz/fuzz_mesh_io.cpp gltf_tool/mesh_io.cpp)
  target_include_directories(fuzz_mesh_io PRIVATE gltf_tool)
  target_link_options(fuzz_mesh_io PRIVATE -fsanitize=fuzzer)
  # The glTF binding's decoder (header-only tinygltf, no Draco, no image codecs).
  find_package(nlohmann_json 3 REQUIRED)
  find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
  add_executable(fuzz_gltf_decompress gltf_tool/fuzz/fuzz_gltf_decompress.cpp gltf_tool/gltf_transcoder.cpp)
  target_include_directories(fuzz_gltf_decompress PRIVATE gltf_tool ${STB_INCLUDE_DIR})
  target_link_libraries(fuzz_gltf_decompress PRIVATE gencode_static nlohmann_json::nlohmann_json)
  target_link_options(fuzz_gltf_decompress PRIVATE -fsanitize=fuzzer)
endif()
