// The glTF I/O the transcoder builds on: tinygltf as compiled by this project reads a binary
// glTF fixture, and writes and reads it back unchanged in what matters to the codec.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <filesystem>

namespace {

TEST(TinyGltf, ReadsAndWritesGlb) {
  tinygltf::TinyGLTF io;
  tinygltf::Model model;
  std::string err, warn;
  const std::string path = std::string(GENCODE_TESTDATA_DIR) + "/gltf/Box.glb";
  ASSERT_TRUE(io.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
  ASSERT_EQ(model.meshes.size(), 1u);
  ASSERT_EQ(model.meshes[0].primitives.size(), 1u);
  const auto& prim = model.meshes[0].primitives[0];
  EXPECT_EQ(model.accessors[prim.attributes.at("POSITION")].count, 24u);
  EXPECT_EQ(model.accessors[prim.indices].count, 36u);

  const auto out = std::filesystem::temp_directory_path() / "gencode_tinygltf_test.glb";
  ASSERT_TRUE(io.WriteGltfSceneToFile(&model, out.string(), true, true, true, true));
  tinygltf::Model back;
  ASSERT_TRUE(io.LoadBinaryFromFile(&back, &err, &warn, out.string())) << err;
  EXPECT_EQ(back.accessors.size(), model.accessors.size());
  EXPECT_EQ(back.buffers[0].data, model.buffers[0].data);
  std::filesystem::remove(out);
}

}  // namespace
