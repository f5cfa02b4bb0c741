# Mesh file formats (OBJ, OFF/nOFF, PLY, TetGen .node/.ele, Medit .mesh): the standard library
# only, so the fuzz build needs nothing else. Shared by the CLI, the benches and the tests.
add_library(gencode_io STATIC
  mesh_io.cpp
  files.cpp
  atomic_file.cpp
  chunked_writer.cpp
  obj.cpp
  off.cpp
  ply.cpp
  tetgen.cpp
  medit.cpp
  validation.cpp
  triangulation.cpp)
target_include_directories(gencode_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
# Installed (no headers) for the glTF binding's writes, when the tools are built.
if(GENCODE_TOOLS)
  set_target_properties(gencode_io PROPERTIES EXPORT_NAME io)
  install(TARGETS gencode_io EXPORT gencodeGltfTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
