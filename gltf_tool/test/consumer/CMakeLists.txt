# An engine's build against an installed GEncode (cmake --install build --prefix P, then
# cmake -S . -B b -DCMAKE_PREFIX_PATH=P): the glTF binding and the raw-stream API, as an engine
# would use them. ctest's install_consumer builds it against a fresh install.
cmake_minimum_required(VERSION 3.20)
project(gencode_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(gencode 0.1 REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)  # tinygltf's includes

# The decoder of glTF assets: tinygltf (the engine's own copy; compiled in decode_gltf.cpp) and
# the binding.
add_executable(decode_gltf decode_gltf.cpp)
target_include_directories(decode_gltf PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(decode_gltf PRIVATE gencode::gltf)

# The raw-stream API alone.
add_executable(decode_stream decode_stream.cpp)
target_link_libraries(decode_stream PRIVATE gencode::gencode)
