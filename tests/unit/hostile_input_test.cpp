// Hostile files and arguments (issue 21 items 4, 5, 7-11): every reader and
// command refuses them with one line and exit code 2, in bounded time and
// memory, and reads nothing outside what the user named. The inputs are
// generated here from the fixtures; each test names the cause it covers.

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "penmime/figure.h"
#include "penmime/input_limits.h"
#include "penmime/package.h"
#include "penmime/pen_trace.h"
#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/gltf.h"
#include "penmime/pipeline/import.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/recipe.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using test::run_penmime;

using test::expect_refused;
using test::in_quotes;
using test::write_text;

// The message of the ImportError `f` throws, or "" when it throws none.
template <typename F>
std::string import_error(F&& f) {
  try {
    f();
  } catch (const ImportError& e) {
    return e.what();
  }
  return "";
}

// A BVH of `joints` joints, each the child of the previous one (`deep`) or
// of the root (flat), with one frame.
std::string generated_bvh(int joints, bool deep) {
  std::string text =
      "HIERARCHY\nROOT J0\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition "
      "Zposition Zrotation Xrotation Yrotation\n";
  for (int j = 1; j < joints; ++j) {
    text += " JOINT J" + std::to_string(j) + "\n {\n OFFSET 0 1 0\n CHANNELS 0\n";
    if (!deep) text += " }\n";
  }
  if (deep)
    for (int j = 1; j < joints; ++j) text += " }\n";
  text += "}\nMOTION\nFrames: 1\nFrame Time: 0.033333\n0 90 0 0 0 0\n";
  return text;
}

class HostileInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::fresh_test_dir("hostile"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// ---- item 5: BVH hierarchy depth; item 9: joints --------------------------

TEST_F(HostileInput, ADeepBvhHierarchyIsRefusedAtTheDepthLimit) {
  for (const int depth : {kMaxHierarchyDepth + 1, 30000}) {
    const std::string why =
        import_error([&] { parse_bvh(generated_bvh(depth, true), "deep.bvh"); });
    EXPECT_NE(why.find("more than 1000 joints deep"), std::string::npos) << depth << ": " << why;
  }
  // At the limit it reads.
  EXPECT_EQ(parse_bvh(generated_bvh(kMaxHierarchyDepth, true), "deep.bvh").skeleton().joint_count(),
            kMaxHierarchyDepth);
  write_text(dir_ / "deep.bvh", generated_bvh(100000, true));
  expect_refused(run_penmime("inspect " + in_quotes(dir_ / "deep.bvh")), "joints deep");
}

TEST_F(HostileInput, AFlatHierarchyBeyondTheJointLimitIsRefused) {
  const std::string why =
      import_error([&] { parse_bvh(generated_bvh(100000, false), "flat.bvh"); });
  EXPECT_NE(why.find("more than 10000 joints"), std::string::npos) << why;
}

// Reading, inspect and fk are linear in joints: a flat skeleton at the limit
// runs in the time of a few hundred joints' work each (CTest's timeout
// catches a quadratic step; the figures are in the commit message).
TEST_F(HostileInput, AFlatHierarchyAtTheJointLimitInspectsAndRunsFk) {
  write_text(dir_ / "flat.bvh", generated_bvh(kMaxJoints, false));
  const auto inspect = run_penmime("inspect " + in_quotes(dir_ / "flat.bvh") + " --units 0.01");
  ASSERT_EQ(inspect.exit_code, 0) << inspect.err;
  EXPECT_NE(inspect.out.find("joints: 10000"), std::string::npos);
  const auto fk = run_penmime("fk " + in_quotes(dir_ / "flat.bvh") + " --units 0.01 --raw");
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  const nlohmann::json line = nlohmann::json::parse(fk.out);
  ASSERT_EQ(line["joints"].size(), size_t(kMaxJoints));
  // The root is at 90 (its Yposition), every child one unit above it.
  EXPECT_EQ(line["joints"]["J0"], nlohmann::json::array({0.0, 90.0, 0.0}));
  EXPECT_EQ(line["joints"]["J9999"], nlohmann::json::array({0.0, 91.0, 0.0}));
}

// ---- item 10: BOM, control characters, long lines, LFS pointers ----------

TEST_F(HostileInput, AByteOrderMarkStartsABvhAndAPenTrace) {
  const std::string bvh = test::file_contents(test::fixture("stick_figure.bvh"));
  write_text(dir_ / "bom.bvh", "\xEF\xBB\xBF" + bvh);
  const auto r = run_penmime("inspect " + in_quotes(dir_ / "bom.bvh"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const PenTraceResult trace = parse_pen_trace(
      "\xEF\xBB\xBF# penmime pen trace 1\nt,x,y,pressure,tilt_x,tilt_y,buttons,in_range\n"
      "0,1,2,0.5,0,0,0,1\n",
      "bom.pen.csv");
  ASSERT_TRUE(trace) << trace.error;
  EXPECT_EQ(trace.samples.size(), 1u);
}

TEST_F(HostileInput, ErrorLinesEscapeControlCharactersAndStayShort) {
  const std::string token = "\x1b[31mred\x07" + std::string(5000, 'x');
  write_text(dir_ / "control.bvh", "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n " + token + "\n}\n");
  const auto r = run_penmime("inspect " + in_quotes(dir_ / "control.bvh"));
  expect_refused(r, "\\x1b[31mred\\x07");
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
  EXPECT_LE(r.err.size(), 530u);  // 512 characters, "penmime: " and the newline
}

// The cut line counts its "...": 352 + 160 characters and the ellipsis made
// 515 (adversarial pass 5, C11).
TEST_F(HostileInput, ACutErrorLineIsAtMost512CharactersWithItsEllipsis) {
  write_text(dir_ / "long.bvh",
             "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n " + std::string(5000, 'x') + "\n}\n");
  const auto r = run_penmime("inspect " + in_quotes(dir_ / "long.bvh"));
  expect_refused(r, "...");
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n');
  EXPECT_LE(r.err.size() - 1, 512u) << r.err;
}

// C1 controls (U+0080-U+009F; U+009B starts a terminal escape sequence)
// are control characters too: no name holds one, no error line shows one.
TEST_F(HostileInput, C1ControlCharactersAreRefusedAndEscaped) {
  std::string bvh = test::file_contents(test::fixture("stick_figure.bvh"));
  const size_t joint = bvh.find("JOINT ") + 6;
  bvh.insert(joint,
             "Hi\xC2\x9B"
             "31m");
  write_text(dir_ / "c1.bvh", bvh);
  const auto r = run_penmime("inspect " + in_quotes(dir_ / "c1.bvh"));
  expect_refused(r, "name has a control character");
  EXPECT_EQ(r.err.find("\xC2\x9B"), std::string::npos) << r.err;
  // A message quoting one escapes it.
  write_text(dir_ / "c1.pen.csv",
             "t,x,y\n\xC2\x9B"
             "1,2,3\n");
  const auto trace = run_penmime("run " + in_quotes(PENMIME_STUDIO_PACKAGE) + " --pen " +
                                 in_quotes(dir_ / "c1.pen.csv"));
  EXPECT_EQ(trace.exit_code, 2) << trace.err;
  EXPECT_EQ(trace.err.find("\xC2\x9B"), std::string::npos) << trace.err;
}

// A lone byte 0x80-0x9F is not UTF-8 but is a C1 control (0x9B is CSI) on an
// 8-bit terminal: error lines escaped only its UTF-8 form (adversarial pass 5,
// C9). Valid UTF-8 stays as it is.
TEST_F(HostileInput, BytesThatAreNotUtf8AreEscapedInErrorLines) {
  write_text(dir_ / "raw.bvh", "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 1\x9b[31m\n}\n");
  const auto value = run_penmime("inspect " + in_quotes(dir_ / "raw.bvh"));
  expect_refused(value, "1\\x9b[31m");
  EXPECT_EQ(value.err.find('\x9b'), std::string::npos) << value.err;
  const auto name = run_penmime("inspect " + in_quotes(dir_ / "caf\xc3\xa9\x9b\xff.bvh"));
  expect_refused(name, "caf\xc3\xa9\\x9b\\xff.bvh");
  EXPECT_EQ(name.err.find('\x9b'), std::string::npos) << name.err;
  EXPECT_EQ(name.err.find('\xff'), std::string::npos) << name.err;
}

// A long path first, the reason last: a line cut to its length keeps the end.
TEST_F(HostileInput, ALongPathKeepsTheErrorsReason) {
  fs::path deep = dir_;
  for (int k = 0; k < 40; ++k) deep /= std::string(50, 'e');
  fs::create_directories(deep);
  write_text(deep / "x.bvh", "HIERARCHY\nROOT\n");
  const auto r = run_penmime("inspect " + in_quotes(deep / "x.bvh"));
  expect_refused(r, "x.bvh:2: ROOT without a name");
  EXPECT_LE(r.err.size(), 530u);  // 512 characters, "penmime: " and the newline
}

TEST_F(HostileInput, AGitLfsPointerSaysWhatItIs) {
  const std::string pointer =
      "version https://git-lfs.github.com/spec/v1\noid sha256:"
      "4d7a214614ab2935c943f9e0ff69d22eadbb8f32b1258daaa5e2ca24d17e2393\nsize 12345\n";
  for (const char* name : {"walk.bvh", "figure.gltf", "figure.glb"}) {
    write_text(dir_ / name, pointer);
    expect_refused(run_penmime("inspect " + in_quotes(dir_ / name)), "Git LFS pointer");
  }
}

// ---- item 8: glTF values tinygltf would misread ---------------------------

class GltfJson : public HostileInput {
 protected:
  // The cubic_rotation fixture with `change` applied to its JSON, imported.
  std::string import_changed(const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json doc =
        nlohmann::json::parse(test::file_contents(test::fixture("cubic_rotation.gltf")));
    change(doc);
    const fs::path path = dir_ / "changed.gltf";
    write_text(path, doc.dump());
    return import_error([&] { import_file(path.string()); });
  }
};

TEST_F(GltfJson, TheFixtureImportsUnchanged) {
  EXPECT_EQ(import_changed([](nlohmann::json&) {}), "");
}

// tinygltf read an interpolation that is no string as LINEAR (adversarial
// pass 5, C18).
TEST_F(GltfJson, AnInterpolationThatIsNotAStringIsRefused) {
  const std::string why = import_changed(
      [](nlohmann::json& d) { d["animations"][0]["samplers"][0]["interpolation"] = 5; });
  EXPECT_NE(why.find("animations[0].samplers[0].interpolation: expected LINEAR, STEP or "
                     "CUBICSPLINE, found 5"),
            std::string::npos)
      << why;
}

TEST_F(GltfJson, ANegativeByteOffsetIsRefused) {
  const std::string why =
      import_changed([](nlohmann::json& d) { d["bufferViews"][0]["byteOffset"] = -4; });
  EXPECT_NE(
      why.find("bufferViews[0].byteOffset: expected an integer from 0 to 2147483647, found -4"),
      std::string::npos)
      << why;
  const std::string fraction =
      import_changed([](nlohmann::json& d) { d["accessors"][1]["byteOffset"] = 2.5; });
  EXPECT_NE(fraction.find("accessors[1].byteOffset"), std::string::npos) << fraction;
}

TEST_F(GltfJson, AChannelTargetingNodeMinusOneIsRefused) {
  const std::string why = import_changed(
      [](nlohmann::json& d) { d["animations"][0]["channels"][1]["target"]["node"] = -1; });
  EXPECT_NE(why.find("animations[0].channels[1].target.node: expected an integer from 0 to"),
            std::string::npos)
      << why;
}

TEST_F(GltfJson, AnUnknownChannelPathIsRefused) {
  const std::string why = import_changed(
      [](nlohmann::json& d) { d["animations"][0]["channels"][0]["target"]["path"] = "foo"; });
  EXPECT_NE(why.find("animations[0].channels[0].target.path: unknown path \"foo\""),
            std::string::npos)
      << why;
}

// tinygltf keeps indices in int: 2^32 + 5 read as node 5 (the adversarial pass, G1).
TEST_F(GltfJson, IndicesBeyondInt32OrBeyondTheirArrayAreRefused) {
  using Json = nlohmann::json;
  const std::vector<std::pair<std::string, std::function<Json&(Json&)>>> places = {
      {"animations[0].channels[0].target.node",
       [](Json& d) -> Json& { return d["animations"][0]["channels"][0]["target"]["node"]; }},
      {"animations[0].channels[0].sampler",
       [](Json& d) -> Json& { return d["animations"][0]["channels"][0]["sampler"]; }},
      {"animations[0].samplers[0].input",
       [](Json& d) -> Json& { return d["animations"][0]["samplers"][0]["input"]; }},
      {"animations[0].samplers[0].output",
       [](Json& d) -> Json& { return d["animations"][0]["samplers"][0]["output"]; }},
      {"accessors[0].bufferView", [](Json& d) -> Json& { return d["accessors"][0]["bufferView"]; }},
      {"bufferViews[0].buffer", [](Json& d) -> Json& { return d["bufferViews"][0]["buffer"]; }},
      {"skins[0].joints[0]", [](Json& d) -> Json& { return d["skins"][0]["joints"][0]; }},
      {"nodes[0].children[0]", [](Json& d) -> Json& { return d["nodes"][0]["children"][0]; }},
      {"scenes[0].nodes[0]", [](Json& d) -> Json& { return d["scenes"][0]["nodes"][0]; }},
  };
  const std::vector<Json> values = {
      Json(4294967301ull), Json(2147483648ull), Json(18446744073709551615ull),
      Json(-4294967291ll), Json(3.5),           Json(9999)};
  int refused = 0;
  for (const auto& [where, at] : places)
    for (const Json& value : values) {
      const std::string why = import_changed([&](Json& d) { at(d) = value; });
      EXPECT_NE(why.find(where + ": "), std::string::npos)
          << where << " = " << value << ": " << why;
      refused += why.find(where + ": ") != std::string::npos;
    }
  EXPECT_EQ(refused, int(places.size() * values.size()));
}

TEST_F(GltfJson, BadTransformsVersionsAndRequiredExtensionsAreRefused) {
  EXPECT_NE(import_changed([](nlohmann::json& d) {
              d["nodes"][2]["translation"] = {"x", 0, 0};
            }).find("nodes[2].translation: expected 3 numbers"),
            std::string::npos);
  EXPECT_NE(import_changed([](nlohmann::json& d) {
              d["nodes"][0]["rotation"] = {0, 0, 1};
            }).find("nodes[0].rotation: expected 4 numbers"),
            std::string::npos);
  EXPECT_NE(import_changed([](nlohmann::json& d) {
              d["asset"]["version"] = "3.0";
            }).find("asset.version \"3.0\": this importer reads glTF 2.x"),
            std::string::npos);
  for (const char* extension : {"EXT_meshopt_compression", "XYZ_bogus"}) {
    const std::string why =
        import_changed([&](nlohmann::json& d) { d["extensionsRequired"] = {extension}; });
    EXPECT_NE(why.find("requires the extension \"" + std::string(extension) + "\""),
              std::string::npos)
        << why;
  }
  // A required material extension changes nothing the importer reads.
  EXPECT_EQ(import_changed([](nlohmann::json& d) {
              d["extensionsRequired"] = {"KHR_materials_unlit"};
              d["extensionsUsed"] = {"KHR_materials_unlit"};
            }),
            "");
}

TEST_F(GltfJson, AMissingDefaultSceneAndNonTextNodeNamesAreRefused) {
  EXPECT_NE(import_changed([](nlohmann::json& d) {
              d["scene"] = 5;
            }).find("scene: 5 is no index into scenes (1 of them)"),
            std::string::npos);
  const std::string why =
      import_changed([](nlohmann::json& d) { d["nodes"][1]["name"] = "Ro\x1b[31mot"; });
  EXPECT_NE(why.find("node 1's name has a control character"), std::string::npos) << why;
}

// What the spec forbids and the second adversarial pass found accepted (S8).
TEST_F(GltfJson, AMatrixWithTrsARootListedTwiceAndASecondBufferWithoutUriAreRefused) {
  const struct {
    std::function<void(nlohmann::json&)> change;
    const char* part;
  } cases[] = {
      {[](nlohmann::json& d) {
         d["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
         d["nodes"][0]["translation"] = {0, 0, 0};
       },
       "nodes[0]: a matrix and translation, rotation or scale"},
      {[](nlohmann::json& d) { d["scenes"][0]["nodes"].push_back(d["scenes"][0]["nodes"][0]); },
       "scenes[0].nodes: node 0 is listed twice"},
      {[](nlohmann::json& d) {
         d["buffers"].push_back({{"byteLength", 4}});
       },
       "buffers[1]: no uri"},
  };
  for (const auto& [change, part] : cases) {
    const std::string why = import_changed(change);
    EXPECT_NE(why.find(part), std::string::npos) << why;
  }
}

// A Draco primitive whose bitstream is no Draco data, or whose extension
// names no bufferView, is refused with the primitive it belongs to.
TEST_F(GltfJson, DamagedDracoDataIsRefusedWithItsPrimitive) {
  const std::string path = test::shared_data("gltf/CesiumMan-draco/CesiumMan.gltf");
  if (!fs::exists(path)) GTEST_SKIP() << path;
  nlohmann::json doc = nlohmann::json::parse(test::file_contents(path));
  const fs::path& dir = dir_;
  fs::copy_file(fs::path(path).parent_path() / "0.bin", dir / "0.bin");
  std::string bin = test::file_contents((dir / "0.bin").string());
  const auto& extension =
      doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"];
  const auto& view = doc["bufferViews"][extension["bufferView"].get<int>()];
  const size_t start = view.value("byteOffset", 0), length = view["byteLength"];
  for (size_t i = start + length / 4; i < start + length; ++i) bin[i] = char(i * 37);
  std::ofstream(dir / "0.bin", std::ios::binary) << bin;
  std::ofstream(dir / "bad.gltf") << doc.dump();
  expect_refused(run_penmime("inspect " + in_quotes((dir / "bad.gltf").string())),
                 "mesh 0 primitive 0 KHR_draco_mesh_compression");
  doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"].erase("bufferView");
  std::ofstream(dir / "no_view.gltf") << doc.dump();
  expect_refused(run_penmime("inspect " + in_quotes((dir / "no_view.gltf").string())),
                 "expected an object with a bufferView and attributes");
}

// tinygltf keeps a Draco extension's bufferView and attribute ids in int, as
// it does indices: 2^32 + 3 read bufferView 3 and the file imported.
TEST_F(GltfJson, DracoIdsBeyondInt32AreRefused) {
  const std::string path = test::shared_data("gltf/CesiumMan-draco/CesiumMan.gltf");
  if (!fs::exists(path)) GTEST_SKIP() << path;
  const nlohmann::json original = nlohmann::json::parse(test::file_contents(path));
  fs::copy_file(fs::path(path).parent_path() / "0.bin", dir_ / "0.bin");
  const std::string draco = "meshes[0].primitives[0].extensions.KHR_draco_mesh_compression";
  for (const char* property : {"bufferView", "attributes.POSITION"})
    for (const uint64_t value : {4294967296ull + 4, 2147483648ull}) {
      nlohmann::json doc = original;
      nlohmann::json& extension =
          doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"];
      (property == std::string("bufferView") ? extension["bufferView"]
                                             : extension["attributes"]["POSITION"]) = value;
      std::ofstream(dir_ / "wrapped.gltf") << doc.dump();
      expect_refused(run_penmime("inspect " + in_quotes((dir_ / "wrapped.gltf").string())),
                     draco + "." + property + ": expected an integer from 0 to 2147483647");
    }
}

// A mesh is read once for every node that uses it: 2,000 nodes using
// CesiumMan's took 960 MB and 11 s from 170 KB, 10,000 with a larger mesh
// would take any amount. The vertices of all nodes' meshes are limited,
// checked by the counts the accessors declare before they are read.
TEST_F(GltfJson, MeshesUsedByManyNodesAreHeldToTheVertexLimit) {
  nlohmann::json doc =
      nlohmann::json::parse(test::file_contents(test::fixture("skinned_mesh.gltf")));
  const int position = doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  doc["accessors"][position]["count"] = 2000000;  // never read: refused before
  for (int k = 0; k < 5; ++k)
    doc["nodes"].push_back({{"name", "copy" + std::to_string(k)}, {"mesh", 0}});
  const fs::path path = dir_ / "copies.gltf";
  write_text(path, doc.dump());
  expect_refused(run_penmime("inspect " + in_quotes(path)),
                 "copies.gltf: meshes: the meshes of the nodes hold more than the limit of "
                 "10000000 vertices together");
}

// nlohmann-json's exception text never reaches the user (M1).
TEST_F(GltfJson, MalformedJsonSaysWhereItBreaks) {
  const std::string good = test::file_contents(test::fixture("cubic_rotation.gltf"));
  const std::vector<std::string> bad = {good + "garbage", good.substr(0, good.size() / 2),
                                        "[1, 2, 3]",      "{\"asset\": {\"version\": \"\\ud800\"}}",
                                        "{\"a\": 1e400}", std::string("{\"a\x01\": 1}")};
  for (size_t k = 0; k < bad.size(); ++k) {
    write_text(dir_ / "bad.gltf", bad[k]);
    const test::CommandResult r = run_penmime("inspect " + in_quotes(dir_ / "bad.gltf"));
    EXPECT_EQ(r.exit_code, 2) << k << ": " << r.err;
    EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << k << ": " << r.err;
    EXPECT_NE(r.err.find("bad.gltf: the JSON "), std::string::npos) << k << ": " << r.err;
  }
}

TEST_F(GltfJson, MoreNodesThanTheJointLimitAreRefused) {
  const std::string why = import_changed([](nlohmann::json& d) {
    for (int k = 0; k < kMaxJoints; ++k) d["nodes"].push_back({{"name", "n" + std::to_string(k)}});
  });
  EXPECT_NE(why.find("nodes: more than the limit of 10000"), std::string::npos) << why;
}

// ---- item 8: --units -----------------------------------------------------

TEST_F(HostileInput, UnitsThatAreNoScaleAreRefused) {
  const std::string bvh = in_quotes(test::fixture("stick_figure.bvh"));
  for (const char* units : {"nan", "1e308", "inf", "0", "-1", "1e-300"})
    expect_refused(run_penmime("fk " + bvh + " --units " + units), "--units");
  EXPECT_EQ(run_penmime("fk " + bvh + " --units 0.01 --frames 0").exit_code, 0);
}

TEST_F(HostileInput, PositionsTooLargeInMetresAreRefused) {
  // The root's Xposition of every frame line becomes 3e38 (a float, in the file's units).
  write_text(dir_ / "huge.bvh",
             test::with_bvh_frames(
                 test::file_contents(test::fixture("stick_figure.bvh")),
                 [](const std::string& line) { return "3e38" + line.substr(line.find(' ')); }));
  expect_refused(run_penmime("fk " + in_quotes(dir_ / "huge.bvh") + " --units 1000"),
                 "too large once in metres");
}

// What set add refuses, inspect and fk refused too late or not at all: an
// offset of 10,000.01 m, a glTF node 10^5 m away.
TEST_F(HostileInput, InspectAndFkKeepToTheLimitsASetHolds) {
  std::string bvh = test::file_contents(test::fixture("stick_figure.bvh"));
  bvh.replace(bvh.find("OFFSET 0 12 0"), 13, "OFFSET 0 1000001 0");
  write_text(dir_ / "far.bvh", bvh);
  nlohmann::json gltf =
      nlohmann::json::parse(test::file_contents(test::fixture("folded_node.gltf")));
  gltf["nodes"][3]["translation"][1] = 1e5;
  write_text(dir_ / "far.gltf", gltf.dump());
  for (const char* file : {"far.bvh' --units 0.01", "far.gltf'"})
    for (const char* command : {"inspect '", "fk '"}) {
      const std::string args = command + (dir_ / "").string() + file;
      expect_refused(run_penmime(args), " m, beyond ±10000 m, at frame 0", args);
    }
}

// ---- item 7: recipes -------------------------------------------------------

std::string recipe_with(const std::string& example_fields, const std::string& top = "") {
  return R"({"name": "r", )" + top + R"("examples": [{"file": "walk.bvh", "module": "locomotion")" +
         example_fields + "}]}";
}

std::string recipe_error(const std::string& text) {
  return import_error([&] { parse_recipe(text, "hostile.json"); });
}

TEST(HostileRecipe, FilesOutsideTheDataFolderAreRefused) {
  for (const char* file : {"../outside.bvh", "clips/../../outside.bvh", "/etc/passwd", "//x.bvh"}) {
    const std::string why = recipe_error(R"({"examples": [{"file": ")" + std::string(file) +
                                         R"(", "module": "standing"}]})");
    EXPECT_TRUE(why.starts_with("hostile.json: examples[0].file: '" + std::string(file) + "'"))
        << why;
  }
}

TEST(HostileRecipe, RangesBeyondTheFrameLimitAreRefused) {
  for (const char* range : {"[0, 4294967297]", "[4294967296, 4294967297]", "[-1, 5]", "[0.5, 5]"}) {
    const std::string why = recipe_error(recipe_with(R"(, "range": )" + std::string(range)));
    EXPECT_NE(why.find("hostile.json: examples[0].range["), std::string::npos) << range << why;
  }
  EXPECT_EQ(recipe_error(recipe_with(R"(, "range": [0, 9999999])")), "");
}

// A borrow's joint map 60,000 levels deep crashed the build (freeing it
// recursed once per level): JSON deeper than 64 levels is refused before it
// is parsed, with its line; a few levels are read as before.
TEST(HostileRecipe, JsonNestedPastTheDepthLimitIsRefusedBeforeParsing) {
  for (int levels : {65, 60000}) {
    const std::string deep = std::string(levels, '[') + std::string(levels, ']');
    const std::string why = recipe_error(recipe_with(
        "", R"("borrow": [{"from": "studio", "module": "jump", "map": {"a":)" + deep + "}}],\n"));
    EXPECT_EQ(why, "hostile.json:1: the JSON nests deeper than 64 levels") << levels;
  }
  const std::string shallow = std::string(60, '[') + std::string(60, ']');
  EXPECT_EQ(recipe_error(recipe_with("", R"("x": )" + shallow + ", ")).find("nests deeper"),
            std::string::npos);
}

// nlohmann reads up to a NUL as if the text ended there, and skips a
// byte-order mark after the one the reader took off.
TEST(HostileRecipe, ANulByteOrASecondByteOrderMarkIsRefused) {
  using namespace std::string_literals;
  EXPECT_EQ(recipe_error(recipe_with("") + "\n\0garbage"s),
            "hostile.json:2: a NUL byte, which JSON text never holds");
  EXPECT_EQ(recipe_error("\xEF\xBB\xBF" + recipe_with("")),
            "hostile.json:1: a second byte-order mark");
}

TEST(HostileRecipe, ParameterAndConfigValuesOutOfBoundsAreRefused) {
  const std::string param = recipe_error(recipe_with(R"(, "parameters": {"speed": 1e308})"));
  EXPECT_NE(param.find("hostile.json: examples[0].parameters.speed: a parameter value must be"),
            std::string::npos)
      << param;
  EXPECT_NE(param.find("1e+308"), std::string::npos) << param;
  const std::string config = recipe_error(recipe_with("", R"("config": {"speed_gain": 1e308}, )"));
  EXPECT_NE(config.find("hostile.json: config.speed_gain: speed_gain: 1e+308 is outside 0 to 1"),
            std::string::npos)
      << config;
  const std::string alpha = recipe_error(recipe_with("", R"("config": {"filter_alpha": 2}, )"));
  EXPECT_NE(alpha.find("filter_alpha: 2 is outside 0.001 to 1"), std::string::npos) << alpha;
  const std::string units = recipe_error(recipe_with(R"(, "units": 1e308)"));
  EXPECT_NE(units.find("examples[0].units: metres per unit"), std::string::npos) << units;
}

TEST(HostileRecipe, UnknownParametersAndConfigKeysNameTheRecipeAndTheExample) {
  const std::string param = recipe_error(recipe_with(R"(, "parameters": {"height": 1})"));
  EXPECT_NE(param.find("hostile.json: examples[0].parameters.height: no parameter of module "
                       "locomotion (its parameters: speed, angle"),
            std::string::npos)
      << param;
  const std::string key = recipe_error(recipe_with("", R"("config": {"sped_gain": 1}, )"));
  EXPECT_NE(key.find("hostile.json: config.sped_gain: no config key"), std::string::npos) << key;
}

TEST_F(HostileInput, ALinkInTheDataFolderToAFileOutsideIsRefused) {
  fs::create_directories(dir_ / "data");
  fs::copy_file(test::fixture("stick_figure.bvh"), dir_ / "outside.bvh");
  fs::create_symlink(dir_ / "outside.bvh", dir_ / "data" / "walk.bvh");
  write_text(dir_ / "recipe.json", R"({"examples": [{"file": "walk.bvh", "module": "standing"}]})");
  const auto r =
      run_penmime("build " + in_quotes(dir_ / "recipe.json") + " --data " +
                  in_quotes(dir_ / "data") + " -o " + in_quotes(dir_ / "out.pmset.sqlite"));
  expect_refused(r, "leads outside --data");
  EXPECT_FALSE(fs::exists(dir_ / "out.pmset.sqlite"));
}

// ---- item 4: pen time stamps, run's duration bound, --fps ------------------

std::string trace_with_times(std::initializer_list<const char*> times) {
  std::string text = "# penmime pen trace 1\nt,x,y,pressure,tilt_x,tilt_y,buttons,in_range\n";
  for (const char* t : times) text += std::string(t) + ",100,100,0.1,0,0,0,1\n";
  return text;
}

class HostileRun : public HostileInput {
 protected:
  test::CommandResult run_trace(const std::string& trace, const std::string& options = "") {
    write_text(dir_ / "t.pen.csv", trace);
    return run_penmime("run '" PENMIME_STUDIO_PACKAGE "' --pen " + in_quotes(dir_ / "t.pen.csv") +
                       " " + options);
  }
};

TEST_F(HostileRun, ATraceLongerThanTheDurationBoundIsRefused) {
  expect_refused(run_trace(trace_with_times({"0", "1e5"})), "--max-duration");
  expect_refused(run_trace(trace_with_times({"0", "10"}), "--max-duration 5"),
                 "lasts 10 s, longer than the 5 s allowed");
  EXPECT_EQ(run_trace(trace_with_times({"0", "10"}), "--max-duration 20 --fps 10").exit_code, 0);
}

TEST_F(HostileRun, TimeStampsNear1e14SecondsReplayInBoundedTime) {
  for (const char* start : {"3e14", "1e15"}) {
    const std::string second = std::to_string(std::stod(start) + 0.5);
    const auto r = run_trace(trace_with_times({start, second.c_str()}), "--fps 30");
    EXPECT_EQ(r.exit_code, 0) << start << ": " << r.err;
  }
}

TEST_F(HostileRun, FpsThatIsNoNumberIsRefused) {
  for (const char* fps : {"nan", "inf", "0", "1e9"})
    expect_refused(run_trace(trace_with_times({"0", "1"}), std::string("--fps ") + fps), "--fps");
}

// ---- item 10: the package and trace a command replays ---------------------

TEST_F(HostileRun, AMissingPackageIsNamedOnce) {
  const auto r = run_penmime("run " + in_quotes(dir_ / "nosuch.pmpkg") + " --pen '" +
                             test::fixture("../traces/slow_stroke.pen.csv") + "'");
  expect_refused(r, "nosuch.pmpkg: no such file");
  EXPECT_EQ(r.err.find("nosuch.pmpkg"), r.err.rfind("nosuch.pmpkg")) << r.err;
}

TEST_F(HostileRun, AMotionSetGivenAsAPackageSaysToExportIt) {
  const std::string traces = test::fixture("../traces/slow_stroke.pen.csv");
  const auto r = run_penmime("run '" PENMIME_STUDIO_SET "' --pen '" + traces + "'");
  expect_refused(r, "a motion-set database, not a package: export it first");
  expect_refused(run_penmime("metrics '" PENMIME_STUDIO_SET "'"), "export it first");
}

TEST_F(HostileRun, APenTraceOfZerosIsRefusedWithOneCleanLine) {
  write_text(dir_ / "zeros.pen.csv", std::string(1 << 20, '\0'));
  const auto r =
      run_penmime("run '" PENMIME_STUDIO_PACKAGE "' --pen " + in_quotes(dir_ / "zeros.pen.csv"));
  expect_refused(r, "zeros.pen.csv:1: expected the header");
  EXPECT_EQ(r.err.find('\0'), std::string::npos);
  EXPECT_LE(r.err.size(), 530u);  // 512 characters, "penmime: " and the newline
}

// ---- item 11: non-regular inputs -----------------------------------------

// A FIFO without a writer would block open(); every reader refuses it first.
TEST_F(HostileInput, AFifoIsRefusedWithoutBlocking) {
  const fs::path fifo = dir_ / "fifo.pen.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_refused(run_penmime("run '" PENMIME_STUDIO_PACKAGE "' --pen " + in_quotes(fifo)),
                 "not a regular file");
  const fs::path bvh = dir_ / "fifo.bvh";
  ASSERT_EQ(::mkfifo(bvh.c_str(), 0600), 0);
  expect_refused(run_penmime("inspect " + in_quotes(bvh)), "not a regular file");
  expect_refused(run_penmime("build " + in_quotes(fifo) + " --data " + in_quotes(dir_) + " -o " +
                             in_quotes(dir_ / "x.pmset.sqlite")),
                 "not a regular file");
  expect_refused(run_penmime("run " + in_quotes(fifo) + " --pen '" +
                             test::fixture("../traces/slow_stroke.pen.csv") + "'"),
                 "not a regular file");
  // gestures read its package apart once, and blocked on a FIFO or read /dev/zero for ever.
  for (const std::string package : {fifo.string(), std::string("/dev/zero")})
    expect_refused(run_penmime("gestures " + in_quotes(package)), "not a regular file", package);
}

TEST_F(HostileInput, SynthRefusesAFileAsItsFolder) {
  write_text(dir_ / "file", "x");
  expect_refused(run_penmime("synth -o " + in_quotes(dir_ / "file")), "is not a folder");
  EXPECT_EQ(test::file_contents(dir_ / "file"), "x");
}

// A folder of a clip's name in the output folder once failed its rename
// after the clips before it in the list had been moved in.
TEST_F(HostileInput, SynthIntoAFolderHoldingAFolderOfAClipsNameWritesNothing) {
  fs::create_directories(dir_ / "out" / "walk.bvh");
  write_text(dir_ / "out" / "mine.txt", "x");
  expect_refused(run_penmime("synth -o " + in_quotes(dir_ / "out")),
                 "walk.bvh there is a folder (nothing was written)");
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_ / "out"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"mine.txt", "walk.bvh"}));
  EXPECT_TRUE(fs::is_empty(dir_ / "out" / "walk.bvh"));
  for (const fs::directory_entry& e : fs::directory_iterator(dir_))
    EXPECT_FALSE(e.path().filename().string().starts_with(".penmime-")) << e.path();
}

}  // namespace
}  // namespace penmime
