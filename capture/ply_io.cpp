#include "capture/ply_io.hpp"
#include "capture/input_error.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "capture/atomic_file.hpp"

namespace plantrec {
namespace {

// A binary body built in memory and written at once: one ostream::write per value (9 per
// vertex, 4 per face) was most of writing a 1 M-triangle mesh.
class BinaryBody {
 public:
  explicit BinaryBody(size_t bytes) { data_.reserve(bytes); }
  template <typename T>
  void put(T v) {
    data_.append(reinterpret_cast<const char*>(&v), sizeof(T));  // x86/ARM: little-endian
  }
  void writeTo(std::ostream& out) const { out.write(data_.data(), std::streamsize(data_.size())); }

 private:
  std::string data_;
};

constexpr size_t kVertexBytes = 3 * sizeof(float), kNormalBytes = 3 * sizeof(float), kColourBytes = 3;
constexpr size_t kFaceBytes = 1 + 3 * sizeof(int32_t);

void writeVertices(BinaryBody& out, const std::vector<Eigen::Vector3f>& v, const std::vector<Eigen::Vector3f>* n,
                   const std::vector<Rgb>* c) {
  for (size_t i = 0; i < v.size(); ++i) {
    for (int k = 0; k < 3; ++k) out.put<float>(v[i][k]);
    if (n) for (int k = 0; k < 3; ++k) out.put<float>((*n)[i][k]);
    if (c) out.put<uint8_t>((*c)[i].r), out.put<uint8_t>((*c)[i].g), out.put<uint8_t>((*c)[i].b);
  }
}

size_t vertexBytes(size_t count, bool normals, bool colours) {
  return count * (kVertexBytes + (normals ? kNormalBytes : 0) + (colours ? kColourBytes : 0));
}

std::string vertexHeader(size_t count, bool normals, bool colors) {
  std::ostringstream h;
  h << "element vertex " << count << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) h << "property float nx\nproperty float ny\nproperty float nz\n";
  if (colors) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  return h.str();
}

// ---- reading ----

// A property's scalar type and the file's format, decoded once from the header's words.
enum class ScalarType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct Property {
  std::string name;
  ScalarType type = ScalarType::Float32;
  std::optional<ScalarType> list_count_type;  // for list properties
};
struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> props;
};

std::optional<ScalarType> scalarType(const std::string& t) {
  static const std::map<std::string, ScalarType> types{
      {"char", ScalarType::Int8},     {"int8", ScalarType::Int8},       {"uchar", ScalarType::UInt8},
      {"uint8", ScalarType::UInt8},   {"short", ScalarType::Int16},     {"int16", ScalarType::Int16},
      {"ushort", ScalarType::UInt16}, {"uint16", ScalarType::UInt16},   {"int", ScalarType::Int32},
      {"int32", ScalarType::Int32},   {"uint", ScalarType::UInt32},     {"uint32", ScalarType::UInt32},
      {"float", ScalarType::Float32}, {"float32", ScalarType::Float32}, {"double", ScalarType::Float64},
      {"float64", ScalarType::Float64}};
  const auto it = types.find(t);
  return it == types.end() ? std::nullopt : std::optional(it->second);
}

size_t typeSize(ScalarType t) {
  switch (t) {
    case ScalarType::Int8: case ScalarType::UInt8: return 1;
    case ScalarType::Int16: case ScalarType::UInt16: return 2;
    case ScalarType::Int32: case ScalarType::UInt32: case ScalarType::Float32: return 4;
    case ScalarType::Float64: return 8;
  }
  return 8;
}

class PlyParser {
 public:
  explicit PlyParser(const std::filesystem::path& path) : path_(path), data_(readFileBytes(path)) {}

  void parse(std::vector<Eigen::Vector3f>& v, std::vector<Eigen::Vector3f>& n, std::vector<Rgb>& c,
             std::vector<Eigen::Vector3i>* faces) {
    readHeader();
    checkElementCounts();
    for (const auto& e : elements_) {
      if (e.props.empty()) continue;  // records of nothing: no data to read, however many
      const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
      std::map<std::string, int> idx;
      for (size_t k = 0; k < e.props.size(); ++k) idx[e.props[k].name] = int(k);
      auto col = [&](std::initializer_list<const char*> names) {
        for (auto nm : names) if (idx.count(nm)) return idx[nm];
        return -1;
      };
      const int x = col({"x"}), y = col({"y"}), z = col({"z"});
      const int nx = col({"nx", "normal_x"}), ny = col({"ny", "normal_y"}), nz = col({"nz", "normal_z"});
      const int r = col({"red", "r"}), g = col({"green", "g"}), b = col({"blue", "b"});
      if (is_vertex && (x < 0 || y < 0 || z < 0)) fail("vertex element has no x, y, z properties");
      const bool has_n = nx >= 0 && ny >= 0 && nz >= 0, has_c = r >= 0 && g >= 0 && b >= 0;
      std::vector<double> vals(e.props.size());
      std::vector<int> list;
      if (is_vertex) {  // counts were checked against the file's size (checkElementCounts)
        v.reserve(v.size() + e.count);
        if (has_n) n.reserve(n.size() + e.count);
        if (has_c) c.reserve(c.size() + e.count);
      } else if (is_face && faces) {
        faces->reserve(faces->size() + e.count);
      }
      for (size_t i = 0; i < e.count; ++i) {
        for (size_t k = 0; k < e.props.size(); ++k) {
          const Property& p = e.props[k];
          if (!p.list_count_type) {
            vals[k] = scalar(p.type);
          } else {
            const double cnt = scalar(*p.list_count_type);
            if (cnt < 0 || cnt > 1000) fail("face list has an impossible length");
            list.clear();
            for (int j = 0; j < int(cnt); ++j) list.push_back(int(scalar(p.type)));
          }
        }
        if (is_vertex) {
          v.emplace_back(float(vals[x]), float(vals[y]), float(vals[z]));
          if (has_n) n.emplace_back(float(vals[nx]), float(vals[ny]), float(vals[nz]));
          if (has_c) c.push_back({uint8_t(vals[r]), uint8_t(vals[g]), uint8_t(vals[b])});
        } else if (is_face && faces) {
          for (size_t j = 2; j < list.size(); ++j) faces->emplace_back(list[0], list[j - 1], list[j]);  // fan
        }
      }
    }
    if (faces)
      for (const auto& f : *faces)
        if (f.minCoeff() < 0 || size_t(f.maxCoeff()) >= v.size()) fail("face refers to a vertex that does not exist");
  }

 private:
  [[noreturn]] void fail(const std::string& why) const { throw InputError(path_.string() + ": " + why); }

  // Every record takes at least its scalars' bytes (binary) or two characters per value
  // (ASCII: a digit and a separator), list counts included: an element whose count cannot fit
  // in the rest of the file is refused before anything is read (overflow-safe: by division).
  void checkElementCounts() const {
    size_t remaining = data_.size() - pos_;
    for (const auto& e : elements_) {
      size_t record = 0;
      for (const auto& p : e.props)
        record += format_ == PlyFormat::Ascii ? 2 : typeSize(p.list_count_type.value_or(p.type));
      if (record == 0 || e.count == 0) continue;
      if (e.count > remaining / record)
        fail("element '" + e.name + "' claims " + std::to_string(e.count) + " records, more than the file can hold (truncated?)");
      remaining -= e.count * record;
    }
  }

  void readHeader() {
    if (data_.compare(0, 3, "ply") != 0) fail("not a PLY file (no 'ply' magic)");
    const size_t end = data_.find("end_header");
    if (end == std::string::npos) fail("PLY header has no end_header");
    std::istringstream h(data_.substr(0, end));
    std::string line;
    while (std::getline(h, line)) {
      std::istringstream ls(line);
      std::string word;
      ls >> word;
      if (word == "format") {
        std::string name;
        ls >> name;
        if (name == "ascii") format_ = PlyFormat::Ascii;
        else if (name == "binary_little_endian") format_ = PlyFormat::BinaryLittleEndian;
        else if (name == "binary_big_endian") format_ = PlyFormat::BinaryBigEndian;
        else fail("unknown PLY format '" + name + "'");
      } else if (word == "element") {
        Element e;
        ls >> e.name >> e.count;
        if (!ls) fail("malformed element line: " + line);
        elements_.push_back(e);
      } else if (word == "property") {
        if (elements_.empty()) fail("property before any element");
        std::string type, count_type;
        ls >> type;
        if (type == "list") ls >> count_type >> type;
        Property p;
        ls >> p.name;
        const std::optional<ScalarType> t = scalarType(type), c = scalarType(count_type);
        if (!ls || !t || (!count_type.empty() && !c)) fail("malformed property line: " + line);
        p.type = *t;
        p.list_count_type = c;
        elements_.back().props.push_back(p);
      }
    }
    if (!format_) fail("PLY header has no format line");
    pos_ = data_.find('\n', end);
    if (pos_ == std::string::npos) fail("PLY header is cut off");
    ++pos_;
    if (format_ == PlyFormat::Ascii) ascii_.str(data_.substr(pos_));
  }

  double scalar(ScalarType t) {
    if (format_ == PlyFormat::Ascii) {
      double v;
      if (!(ascii_ >> v)) fail("file is truncated or malformed (ASCII data ends early)");
      return v;
    }
    const size_t sz = typeSize(t);
    if (pos_ + sz > data_.size()) fail("file is truncated (binary data ends early)");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, sz);
    pos_ += sz;
    if (format_ == PlyFormat::BinaryBigEndian) std::reverse(b, b + sz);
    auto as = [&](auto tag) { decltype(tag) v; std::memcpy(&v, b, sizeof(v)); return double(v); };
    switch (t) {
      case ScalarType::Int8: return as(int8_t{});
      case ScalarType::UInt8: return as(uint8_t{});
      case ScalarType::Int16: return as(int16_t{});
      case ScalarType::UInt16: return as(uint16_t{});
      case ScalarType::Int32: return as(int32_t{});
      case ScalarType::UInt32: return as(uint32_t{});
      case ScalarType::Float32: return as(float{});
      case ScalarType::Float64: return as(double{});
    }
    return as(double{});
  }

  std::filesystem::path path_;
  std::string data_;
  std::optional<PlyFormat> format_;
  std::vector<Element> elements_;
  size_t pos_ = 0;
  std::istringstream ascii_;
};

}  // namespace

namespace {
std::string headerComments(const std::string& frame) {
  std::string s = "comment written by plantrec\ncomment units: metres\n";
  if (!frame.empty()) s += "comment frame: " + frame + "\n";
  return s;
}
}  // namespace

void writePlyCloud(const std::filesystem::path& path, const PointCloud& cloud, const std::string& frame) {
  const PointCloud c = cloud.finitePoints();
  writeFileAtomic(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\n" << headerComments(frame)
        << vertexHeader(c.size(), c.hasNormals(), c.hasColors()) << "end_header\n";
    BinaryBody body(vertexBytes(c.size(), c.hasNormals(), c.hasColors()));
    writeVertices(body, c.points, c.hasNormals() ? &c.normals : nullptr, c.hasColors() ? &c.colors : nullptr);
    body.writeTo(out);
  });
}

void writePlyMesh(const std::filesystem::path& path, const TriangleMesh& m, const std::string& frame) {
  const bool n = m.normals.size() == m.vertices.size() && !m.vertices.empty();
  const bool c = m.colors.size() == m.vertices.size() && !m.vertices.empty();
  writeFileAtomic(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\n" << headerComments(frame)
        << vertexHeader(m.vertices.size(), n, c) << "element face " << m.triangles.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    BinaryBody body(vertexBytes(m.vertices.size(), n, c) + m.triangles.size() * kFaceBytes);
    writeVertices(body, m.vertices, n ? &m.normals : nullptr, c ? &m.colors : nullptr);
    for (const auto& t : m.triangles) {
      body.put<uint8_t>(3);
      for (int k = 0; k < 3; ++k) body.put<int32_t>(t[k]);
    }
    body.writeTo(out);
  });
}

PointCloud readPlyCloud(const std::filesystem::path& path) {
  PointCloud cloud;
  PlyParser(path).parse(cloud.points, cloud.normals, cloud.colors, nullptr);
  if (cloud.empty()) throw InputError(path.string() + ": PLY file has no vertices");
  return cloud;
}

TriangleMesh readPlyMesh(const std::filesystem::path& path) {
  TriangleMesh mesh;
  PlyParser(path).parse(mesh.vertices, mesh.normals, mesh.colors, &mesh.triangles);
  if (mesh.triangles.empty()) throw InputError(path.string() + ": PLY file has no faces");
  return mesh;
}

}  // namespace plantrec
