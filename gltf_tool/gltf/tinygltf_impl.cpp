// The one translation unit that compiles tinygltf (glTF 2.0 I/O for the transcoder), with Draco
// support so that KHR_draco_mesh_compression input can be read and transcoded.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_ENABLE_DRACO
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <tiny_gltf.h>
