// capture/ply_io: what is written is read back; bad files are refused with their name.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstring>

#include "capture/atomic_file.hpp"
#include "capture/ply_io.hpp"
#include "test_support.hpp"

using namespace plantrec;

TEST(Ply, CloudRoundTripKeepsPointsNormalsAndColours) {
  test::TempDir dir("ply");
  PointCloud c;
  c.points = {{1, 2, 3}, {4, 5, 6}, {NAN, 0, 0}};
  c.normals = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
  c.colors = {{1, 2, 3}, {250, 251, 252}, {0, 0, 0}};
  writePlyCloud(dir / "c.ply", c);
  const PointCloud back = readPlyCloud(dir / "c.ply");
  ASSERT_EQ(back.size(), 2u) << "NaN points are not written";
  EXPECT_EQ(back.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(back.normals[1], Eigen::Vector3f(1, 0, 0));
  EXPECT_EQ(back.colors[1], (Rgb{250, 251, 252}));
  EXPECT_FALSE(std::filesystem::exists(dir.path().string() + "/c.ply.tmp-" + std::to_string(::getpid())));
}

TEST(Ply, MeshRoundTripKeepsTrianglesAndArea) {
  test::TempDir dir("plymesh");
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  m.computeVertexNormals();
  writePlyMesh(dir / "m.ply", m);
  const TriangleMesh back = readPlyMesh(dir / "m.ply");
  EXPECT_EQ(back.triangles.size(), 2u);
  EXPECT_DOUBLE_EQ(back.area(), 1.0);
  EXPECT_EQ(back.normals[3], Eigen::Vector3f(0, 0, 1));
}

TEST(Ply, AsciiFilesAreRead) {
  test::TempDir dir("plyascii");
  test::writeBytes(dir / "a.ply",
                   "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty double z\n"
                   "end_header\n0.5 1 2\n3 4 5\n");
  const PointCloud c = readPlyCloud(dir / "a.ply");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FLOAT_EQ(c.points[0].x(), 0.5f);
}

namespace {
// Bytes of `v` in big- or little-endian order.
template <typename T>
std::string bytesOf(T v, bool big_endian) {
  std::string b(sizeof(T), '\0');
  std::memcpy(b.data(), &v, sizeof(T));
  if (big_endian) std::reverse(b.begin(), b.end());
  return b;
}
}  // namespace

// Every scalar type PLY names, in both binary byte orders: what other tools write (MeshLab's
// double vertices, int8/uint16/int32 extras, "list uint8 uint32" faces) reads as written.
TEST(Ply, EveryScalarTypeAndByteOrderIsRead) {
  test::TempDir dir("plytypes");
  for (const bool big : {false, true}) {
    std::string ply = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 3\nproperty double x\nproperty float32 y\nproperty int16 z\n"
                      "property char a\nproperty ushort b\nproperty uint c\nproperty uchar red\nproperty uint8 green\n"
                      "property int32 blue\nelement face 1\nproperty list uint8 uint32 vertex_indices\nend_header\n";
    for (int i = 0; i < 3; ++i)
      ply += bytesOf<double>(0.25 + i, big) + bytesOf<float>(-1.5f * float(i), big) + bytesOf<int16_t>(int16_t(-300 + i), big) +
             bytesOf<int8_t>(-5, big) + bytesOf<uint16_t>(60000, big) + bytesOf<uint32_t>(4000000000u, big) +
             bytesOf<uint8_t>(uint8_t(200 + i), big) + bytesOf<uint8_t>(7, big) + bytesOf<int32_t>(100 + i, big);
    ply += bytesOf<uint8_t>(3, big) + bytesOf<uint32_t>(2, big) + bytesOf<uint32_t>(0, big) + bytesOf<uint32_t>(1, big);
    test::writeBytes(dir / "t.ply", ply);
    const TriangleMesh m = readPlyMesh(dir / "t.ply");
    ASSERT_EQ(m.vertices.size(), 3u) << (big ? "big" : "little") << " endian";
    EXPECT_EQ(m.vertices[2], Eigen::Vector3f(2.25f, -3.0f, -298.f));
    ASSERT_EQ(m.colors.size(), 3u);
    EXPECT_EQ(m.colors[1], (Rgb{201, 7, 101}));
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_EQ(m.triangles[0], Eigen::Vector3i(2, 0, 1));
  }
}

TEST(Ply, TruncatedAndMalformedFilesAreRefusedWithTheirName) {
  test::TempDir dir("plybad");
  PointCloud c;
  for (int i = 0; i < 100; ++i) c.points.emplace_back(float(i), 0.f, 0.f);
  writePlyCloud(dir / "c.ply", c);
  const std::string bytes = readFileBytes(dir / "c.ply");
  test::writeBytes(dir / "cut.ply", bytes.substr(0, bytes.size() - 10));
  try {
    readPlyCloud(dir / "cut.ply");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.ply"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
  test::writeBytes(dir / "x.ply", "solid ascii stl\n");
  EXPECT_THROW(readPlyCloud(dir / "x.ply"), std::runtime_error);
  test::writeBytes(dir / "empty.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  EXPECT_THROW(readPlyCloud(dir / "empty.ply"), std::runtime_error);
  EXPECT_THROW(readPlyCloud(dir / "missing.ply"), std::runtime_error);
}

TEST(Ply, TheRealBunnyScanIsRead) {
  const auto data = test::sharedData() / "bunny/bun000.ply";
  if (!std::filesystem::exists(data)) GTEST_SKIP() << "../shared/data/bunny is absent";
  EXPECT_EQ(readPlyCloud(data).size(), 40256u);
}
