#include "capture/ply_io.hpp"
#include "capture/input_error.hpp"

#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>

#include "capture/atomic_file.hpp"

namespace plantrec {
namespace {

template <typename T>
void put(std::ostream& out, T v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));  // x86/ARM: little-endian
}

void writeVertices(std::ostream& out, const std::vector<Eigen::Vector3f>& v,
                   const std::vector<Eigen::Vector3f>* n, const std::vector<Rgb>* c) {
  for (size_t i = 0; i < v.size(); ++i) {
    for (int k = 0; k < 3; ++k) put<float>(out, v[i][k]);
    if (n) for (int k = 0; k < 3; ++k) put<float>(out, (*n)[i][k]);
    if (c) put<uint8_t>(out, (*c)[i].r), put<uint8_t>(out, (*c)[i].g), put<uint8_t>(out, (*c)[i].b);
  }
}

std::string vertexHeader(size_t count, bool normals, bool colors) {
  std::ostringstream h;
  h << "element vertex " << count << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) h << "property float nx\nproperty float ny\nproperty float nz\n";
  if (colors) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  return h.str();
}

// ---- reading ----

struct Property {
  std::string name, type, list_count_type;  // list_count_type non-empty for list properties
};
struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> props;
};

size_t typeSize(const std::string& t) {
  static const std::map<std::string, size_t> sizes{
      {"char", 1},  {"uchar", 1},  {"int8", 1},  {"uint8", 1},  {"short", 2},   {"ushort", 2},
      {"int16", 2}, {"uint16", 2}, {"int", 4},   {"uint", 4},   {"int32", 4},   {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  auto it = sizes.find(t);
  return it == sizes.end() ? 0 : it->second;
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
      for (size_t i = 0; i < e.count; ++i) {
        for (size_t k = 0; k < e.props.size(); ++k) {
          const Property& p = e.props[k];
          if (p.list_count_type.empty()) {
            vals[k] = scalar(p.type);
          } else {
            const double cnt = scalar(p.list_count_type);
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
        record += format_ == "ascii" ? 2 : typeSize(p.list_count_type.empty() ? p.type : p.list_count_type);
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
        ls >> format_;
        if (format_ != "ascii" && format_ != "binary_little_endian" && format_ != "binary_big_endian")
          fail("unknown PLY format '" + format_ + "'");
      } else if (word == "element") {
        Element e;
        ls >> e.name >> e.count;
        if (!ls) fail("malformed element line: " + line);
        elements_.push_back(e);
      } else if (word == "property") {
        if (elements_.empty()) fail("property before any element");
        Property p;
        ls >> p.type;
        if (p.type == "list") ls >> p.list_count_type >> p.type;
        ls >> p.name;
        if (!ls || typeSize(p.type) == 0 || (!p.list_count_type.empty() && typeSize(p.list_count_type) == 0))
          fail("malformed property line: " + line);
        elements_.back().props.push_back(p);
      }
    }
    if (format_.empty()) fail("PLY header has no format line");
    pos_ = data_.find('\n', end);
    if (pos_ == std::string::npos) fail("PLY header is cut off");
    ++pos_;
    if (format_ == "ascii") ascii_.str(data_.substr(pos_));
  }

  double scalar(const std::string& t) {
    if (format_ == "ascii") {
      double v;
      if (!(ascii_ >> v)) fail("file is truncated or malformed (ASCII data ends early)");
      return v;
    }
    const size_t sz = typeSize(t);
    if (pos_ + sz > data_.size()) fail("file is truncated (binary data ends early)");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, sz);
    pos_ += sz;
    if (format_ == "binary_big_endian") std::reverse(b, b + sz);
    auto as = [&](auto tag) { decltype(tag) v; std::memcpy(&v, b, sizeof(v)); return double(v); };
    if (t == "char" || t == "int8") return as(int8_t{});
    if (t == "uchar" || t == "uint8") return as(uint8_t{});
    if (t == "short" || t == "int16") return as(int16_t{});
    if (t == "ushort" || t == "uint16") return as(uint16_t{});
    if (t == "int" || t == "int32") return as(int32_t{});
    if (t == "uint" || t == "uint32") return as(uint32_t{});
    if (t == "float" || t == "float32") return as(float{});
    return as(double{});
  }

  std::filesystem::path path_;
  std::string data_;
  std::string format_;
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
    writeVertices(out, c.points, c.hasNormals() ? &c.normals : nullptr, c.hasColors() ? &c.colors : nullptr);
  });
}

void writePlyMesh(const std::filesystem::path& path, const TriangleMesh& m, const std::string& frame) {
  const bool n = m.normals.size() == m.vertices.size() && !m.vertices.empty();
  const bool c = m.colors.size() == m.vertices.size() && !m.vertices.empty();
  writeFileAtomic(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\n" << headerComments(frame)
        << vertexHeader(m.vertices.size(), n, c) << "element face " << m.triangles.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    writeVertices(out, m.vertices, n ? &m.normals : nullptr, c ? &m.colors : nullptr);
    for (const auto& t : m.triangles) {
      put<uint8_t>(out, 3);
      for (int k = 0; k < 3; ++k) put<int32_t>(out, t[k]);
    }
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
