// The canonical text dumps that conformance/ compares decoders with (conformance/README.md):
// of a decoded stream, and of a decoded (plain) glTF model. Integers in decimal, floats as C99
// hex floats, so that a comparison of two dumps is exact.
#pragma once

#include "gencode.h"

namespace tinygltf {
class Model;
}

namespace cli {

void dump_stream(const gencode::DecodedMesh& decoded);
// Every primitive's accessors in a fixed order: attributes, morph targets, indices.
void dump_gltf(const tinygltf::Model& model);

}  // namespace cli
