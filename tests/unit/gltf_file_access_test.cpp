// What a glTF may read besides itself (DESIGN §3): only its buffers' files,
// inside its own folder, never through `..`, percent-encoding, links, absolute
// paths or other schemes, never images; and refusals say nothing of the file.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fcntl.h>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <vector>

#include "penmime/pipeline/gltf.h"
#include "penmime/pipeline/import_error.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

// Two key times and two root translations: 32 bytes.
std::string motion_bytes(float x1) {
  const float values[8] = {0, 1, 0, 0, 0, x1, 2, 3};
  return std::string(reinterpret_cast<const char*>(values), sizeof values);
}
// Bytes that, read as the root's translation, would show in `fk --raw`.
const std::string kSecret = "SECRETTOKEN-0123456789abcdefghij";

// A one-joint skin whose root translation comes from buffer 0 at `buffer_uri`;
// `extra` goes into the top-level object (e.g. an images array).
std::string gltf_json(const std::string& buffer_uri, const std::string& extra = "") {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
  "nodes":[{"name":"Root"}],"skins":[{"joints":[0]}],
  "animations":[{"name":"move","channels":[{"sampler":0,"target":{"node":0,"path":"translation"}}],
    "samplers":[{"input":0,"output":1}]}],
  "accessors":[{"bufferView":0,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1]},
    {"bufferView":1,"componentType":5126,"count":2,"type":"VEC3"}],
  "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":8},{"buffer":0,"byteOffset":8,"byteLength":24}],
  "buffers":[{"byteLength":32,"uri":")" +
         buffer_uri + "\"}]" + extra + "}";
}

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

// <dir>/model/ holds the glTF, <dir>/outside/ a file it must never read.
struct Layout {
  fs::path dir = test::fresh_test_dir("gltf-access");
  fs::path model = dir / "model";
  fs::path secret = dir / "outside" / "secret.bin";
  Layout() {
    write(secret, kSecret);
    write(model / "data.bin", motion_bytes(5));
    fs::create_directories(model / "sub");
  }
  std::string gltf(const std::string& uri, const std::string& extra = "") {
    const fs::path path = model / "m.gltf";
    write(path, gltf_json(uri, extra));
    return path.string();
  }
};

std::string refusal(const std::string& path) {
  try {
    read_gltf(path);
  } catch (const ImportError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(GltfFileAccess, ReadsABufferFileInsideItsFolder) {
  Layout l;
  for (const std::string uri : {"data.bin", "./data.bin", "sub/../data.bin", "%64ata.bin"}) {
    const Asset asset = read_gltf(l.gltf(uri));
    ASSERT_EQ(asset.clips.size(), 1u) << uri;
    EXPECT_FLOAT_EQ(asset.clips[0].translation(asset.clips[0].frame_count - 1, 0).x(), 5) << uri;
  }
}

TEST(GltfFileAccess, RefusesPathsThatLeaveTheFolder) {
  Layout l;
  const std::string outside = "points outside the model's folder";
  for (const std::string uri : {"../outside/secret.bin", "%2e%2e/outside/secret.bin",
                                "%2E%2E%2Foutside%2Fsecret.bin", "sub/../../outside/secret.bin"}) {
    const std::string path = l.gltf(uri);
    EXPECT_EQ(refusal(path), path + ": buffer 0: uri '" + uri + "' " + outside) << uri;
  }
}

TEST(GltfFileAccess, RefusesAbsolutePathsAndOtherSchemes) {
  Layout l;
  for (const std::string absolute : {std::string("/etc/passwd"), l.secret.string()}) {
    const std::string path = l.gltf(absolute);
    const std::string message = refusal(path);
    EXPECT_EQ(message.substr(0, path.size() + 17), path + ": buffer 0: uri '") << message;
    EXPECT_TRUE(
        message.ends_with("' is an absolute path; a glTF reads only files inside its own folder"))
        << message;
  }
  std::string path;
  for (const std::string uri : {"file:///etc/passwd", "http://example.invalid/a.bin", "C:x.bin"}) {
    path = l.gltf(uri);
    EXPECT_EQ(refusal(path), path + ": buffer 0: uri '" + uri +
                                 "' names another scheme; a glTF reads only files inside its own "
                                 "folder")
        << uri;
  }
}

// A NUL would cut "data.bin%00.evil" to data.bin for the file system (G2).
TEST(GltfFileAccess, RefusesAUriHoldingANul) {
  Layout l;
  for (const std::string uri : {"data.bin%00.evil", "data.bin\\u0000.evil"}) {
    const std::string message = refusal(l.gltf(uri));
    EXPECT_TRUE(message.ends_with(" holds a NUL character")) << message;
  }
}

TEST(GltfFileAccess, RefusesALinkThatLeadsOutOfTheFolder) {
  Layout l;
  fs::create_symlink(l.secret, l.model / "link.bin");
  const std::string path = l.gltf("link.bin");
  EXPECT_EQ(refusal(path), path + ": buffer 0: uri 'link.bin' points outside the model's folder");
}

// A refusal reads nothing: its message is the same whether the file outside
// exists, and never shows its bytes or its size.
TEST(GltfFileAccess, RefusalsRevealNothingOfTheFile) {
  Layout l;
  // /etc/passwd exists on every test machine; nothing.bin nowhere.
  for (const std::string uri :
       {"../outside/secret.bin", "../outside/nothing.bin", "../../../../../../../../etc/passwd"}) {
    const std::string path = l.gltf(uri);
    EXPECT_EQ(refusal(path),
              path + ": buffer 0: uri '" + uri + "' points outside the model's folder");
  }
}

// tinygltf also looks in the working directory: that is not the model's folder.
TEST(GltfFileAccess, NeverReadsFromTheWorkingDirectory) {
  Layout l;
  write(l.dir / "cwd.bin", motion_bytes(7));
  const std::string path = l.gltf("cwd.bin");
  const fs::path before = fs::current_path();
  fs::current_path(l.dir);
  const std::string message = refusal(path);
  fs::current_path(before);
  EXPECT_NE(message.find("not found"), std::string::npos) << message;
}

// An image is never opened: here it is a FIFO without a writer, which would
// block whoever opened it. The watchdog writes to it if the import hangs.
TEST(GltfFileAccess, NeverOpensImages) {
  Layout l;
  const fs::path fifo = l.model / "texture.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const std::string path = l.gltf("data.bin", R"(,"images":[{"uri":"texture.png"}])");
  auto import = std::async(std::launch::async, [&] { return read_gltf(path).clips.size(); });
  if (import.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
    FAIL() << "the importer opened the image";
  }
  EXPECT_EQ(import.get(), 1u);
}

TEST(GltfFileAccess, RefusesABufferFileOfTheWrongSize) {
  Layout l;
  write(l.model / "short.bin", "12345678");
  const std::string message = refusal(l.gltf("short.bin"));
  EXPECT_NE(message.find("byteLength"), std::string::npos) << message;
}

// Each buffer file is read whole, and many buffers may name one file: a
// 2 GB file named once took 2.3 GB and 70 s, five times would take 10 GB.
// Together they are held to the limit of any file read whole (1 GiB).
TEST(GltfFileAccess, RefusesExternalBuffersOverTheInputLimitTogether) {
  Layout l;
  std::string json = gltf_json("data.bin");
  const std::string one = R"({"byteLength":600000000,"uri":"data.bin"})";
  const size_t end = json.find("}]", json.find("\"buffers\""));
  ASSERT_NE(end, std::string::npos);
  json.insert(end + 1, "," + one + "," + one);
  const fs::path path = l.model / "many.gltf";
  write(path, json);
  EXPECT_EQ(refusal(path.string()), path.string() +
                                        ": buffers: the external buffers up to buffer 2 hold "
                                        "1200000032 bytes, more than the limit of 1073741824 "
                                        "(1 GiB)");
}

TEST(GltfFileAccess, RefusesDeeplyNestedJson) {
  Layout l;
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string path = l.gltf("data.bin", ",\"extras\":" + deep);
  EXPECT_EQ(refusal(path), path + ": the JSON nests deeper than 64 levels");
  // The same inside a GLB's JSON chunk (padded to 4 bytes, as GLB requires).
  std::string json = gltf_json("data.bin", ",\"extras\":" + deep);
  json.resize((json.size() + 3) / 4 * 4, ' ');
  std::string glb = "glTF";
  const auto u32 = [&glb](uint32_t v) { glb.append(reinterpret_cast<const char*>(&v), 4); };
  u32(2);
  u32(uint32_t(12 + 8 + json.size()));
  u32(uint32_t(json.size()));
  u32(0x4E4F534A);  // "JSON"
  glb += json;
  const fs::path glb_path = l.model / "deep.glb";
  write(glb_path, glb);
  EXPECT_EQ(refusal(glb_path.string()),
            glb_path.string() + ": the JSON nests deeper than 64 levels");
}

}  // namespace
}  // namespace penmime
