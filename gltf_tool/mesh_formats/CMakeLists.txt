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
target_include_directories(gencode_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
