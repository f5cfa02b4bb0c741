// EXT_meshopt_compression input (gltfpack -c, glTF-Transform's meshopt): its buffer views are
// decoded (libmeshoptimizer) before tinygltf sees the asset, which refuses the fallback buffer
// such files carry (a byteLength, no data), so that the transcoder meets plain buffer views.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gltf_transcoder {

// Decodes every compressed buffer view of `doc` in place. The decoded bytes go at the end of
// `bin` (a GLB's BIN chunk: `binary`) or into a new data-URI buffer (.gltf); the views point
// at them, the fallback buffers go, and so does the extension's name. `changed` says whether
// there was anything to decode. External buffers are read from `base_dir`.
bool decode_meshopt_views(nlohmann::json& doc, std::vector<uint8_t>& bin, bool binary, const std::string& base_dir,
                          bool& changed, std::string& error);

}  // namespace gltf_transcoder
