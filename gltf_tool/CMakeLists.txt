# gltf_tool/: the tools, a folder per job. The mesh file formats (mesh_formats/) and the fuzz
# targets (fuzz/) need only the standard library and the codec, so the fuzz build
# (GENCODE_TOOLS=OFF) takes them alone; everything else needs tinygltf and Draco.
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
find_package(meshoptimizer REQUIRED)  # EXT_meshopt_compression input
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)

# The executables stay at build/gltf_tool/, where the scripts and the documents call them.
set(GENCODE_TOOLS_BINARY_DIR ${CMAKE_CURRENT_BINARY_DIR})

add_subdirectory(gltf)   # the glTF binding: the transcoder over tinygltf, the glTF commands
add_subdirectory(cli)    # the gencode command and its one option parser
add_subdirectory(bench)  # the benches and the Draco baseline
if(GENCODE_TESTS)
  add_subdirectory(test)
endif()
