// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/read_assimp.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/error.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

using ::testing::HasSubstr;

constexpr char kTwoObjects[] = R"(# two triangles as two objects
o first
v 0 0 0
v 1 0 0
v 0 1 0
f 1 2 3
o second
v 0 0 1
v 1 0 1
v 0 1 1
f 4 5 6
)";

TEST(ReadAssimp, ObjObjectsBecomeParts) {
  const Soup s = read_assimp(test::write_file("two.obj", kTwoObjects));
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_EQ(s.parts[0].num_faces(), 1u);
  EXPECT_EQ(s.parts[1].V(0, 2), 1.0);
  EXPECT_EQ(s.parts[1].file_face, (std::vector<int64_t>{1}));
}

// a glTF whose only node moves and scales its triangle: buffer as a data URI
constexpr char kGltf[] = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0, "translation": [10, 0, 0], "scale": [2, 2, 2]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"byteLength": 42, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIA"}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                  {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]
})";

TEST(ReadAssimp, GltfNodeTransformIsApplied) {
  const Soup s = read_assimp(test::write_file("t.gltf", kGltf));
  ASSERT_EQ(s.parts.size(), 1u);
  ASSERT_EQ(s.parts[0].V.rows(), 3);
  // (1, 0, 0) scaled by 2 and moved by 10 along x
  EXPECT_FLOAT_EQ(s.parts[0].V(1, 0), 12.0f);
  EXPECT_FLOAT_EQ(s.parts[0].V(2, 1), 2.0f);
}

TEST(ReadAssimp, GlbBinaryChunkIsRead) {
  // the same triangle as a GLB: JSON chunk without a buffer uri, then the BIN chunk
  std::string json = kGltf;
  const size_t uri = json.find(", \"uri\"");
  json.erase(uri, json.find('}', uri) - uri);
  while (json.size() % 4) {
    json += ' ';
  }
  std::string bin;
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint16_t idx[3] = {0, 1, 2};
  bin.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
  bin.append(2, '\0');
  auto word = [](uint32_t w) { return std::string(reinterpret_cast<const char*>(&w), 4); };
  const uint32_t total = uint32_t(12 + 8 + json.size() + 8 + bin.size());
  const std::string glb = word(0x46546C67) + word(2) + word(total) + word(uint32_t(json.size())) +
                          word(0x4E4F534A) + json + word(uint32_t(bin.size())) + word(0x004E4942) +
                          bin;
  const Soup s = read_assimp(test::write_file("t.glb", glb));
  ASSERT_EQ(s.parts.size(), 1u);
  EXPECT_FLOAT_EQ(s.parts[0].V(1, 0), 12.0f);
}

constexpr char kCollada[] = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 1 0 0 0 1 0</float_array>
        <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s">
    <node id="a" name="a"><matrix>1 0 0 0 0 1 0 0 0 0 1 5 0 0 0 1</matrix>
      <instance_geometry url="#tri"/></node>
    <node id="b" name="b"><matrix>1 0 0 3 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
      <instance_geometry url="#tri"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";

TEST(ReadAssimp, ColladaInstancesKeepTheirOwnTransforms) {
  const Soup s = read_assimp(test::write_file("t.dae", kCollada));
  ASSERT_EQ(s.parts.size(), 2u);
  double z_a = 0, x_b = 0;
  for (const SoupPart& p : s.parts) {
    if (p.name == "a") {
      z_a = p.V(0, 2);
    } else {
      x_b = p.V(0, 0);
    }
  }
  EXPECT_FLOAT_EQ(z_a, 5.0f);
  EXPECT_FLOAT_EQ(x_b, 3.0f);
}

TEST(ReadAssimp, ColladaUnitsBecomeMetres) {
  std::string cm = kCollada;
  cm.replace(cm.find("meter=\"1\""), 9, "meter=\"0.01\"");
  const Soup s = read_assimp(test::write_file("cm.dae", cm));
  double x_max = 0;
  for (const SoupPart& p : s.parts) {
    x_max = std::max(x_max, p.V.col(0).maxCoeff());
  }
  // node b's triangle reaches x = 3 + 1 file units: 4 cm
  EXPECT_NEAR(x_max, 0.04, 1e-6);
}

TEST(ReadAssimp, BadFilesAreInputErrors) {
  EXPECT_THROW(read_assimp(test::write_file("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")),
               InputError);
  EXPECT_THROW(
      read_assimp(test::write_file("bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\n")),
      InputError);
  try {
    read_assimp(test::write_file("junk.obj", "this is not a mesh\n"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("junk.obj"));
  }
}

}  // namespace
}  // namespace plinth
