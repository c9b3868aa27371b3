// glTF 2.0 reading and writing through tinygltf, and the dispatch by file extension.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "capture/input_error.hpp"
#include "capture/atomic_file.hpp"
#include "capture/color_space.hpp"
#include "capture/ply_io.hpp"
#include "capture/surface_model.hpp"

namespace plantrec {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& p, const std::string& why) { throw InputError(p.string() + ": " + why); }

// ---------- reading ----------

// Reads element i, component k of an accessor as float (normalised integers mapped to [0, 1]).
class AccessorView {
 public:
  AccessorView(const tinygltf::Model& m, int index, const fs::path& file) {
    if (index < 0 || size_t(index) >= m.accessors.size()) fail(file, "accessor index out of range");
    acc_ = &m.accessors[size_t(index)];
    if (acc_->bufferView < 0 || size_t(acc_->bufferView) >= m.bufferViews.size())
      fail(file, "accessor without a buffer view (sparse accessors are not supported)");
    const auto& view = m.bufferViews[size_t(acc_->bufferView)];
    if (view.buffer < 0 || size_t(view.buffer) >= m.buffers.size()) fail(file, "buffer view refers to a missing buffer");
    const auto& buf = m.buffers[size_t(view.buffer)];
    comps_ = tinygltf::GetNumComponentsInType(uint32_t(acc_->type));
    csize_ = tinygltf::GetComponentSizeInBytes(uint32_t(acc_->componentType));
    if (comps_ <= 0 || csize_ <= 0) fail(file, "accessor of unknown type");
    const int stride = acc_->ByteStride(view);
    if (stride <= 0) fail(file, "accessor with an invalid byte stride");
    stride_ = size_t(stride);
    // Every offset and count checked by subtraction and division, never by a sum that can wrap.
    const size_t size = buf.data.size(), elem = size_t(comps_) * size_t(csize_);
    if (view.byteOffset > size || view.byteLength > size - view.byteOffset)
      fail(file, "buffer view reaches past the end of its buffer (truncated?)");
    if (acc_->byteOffset > view.byteLength || elem > view.byteLength - acc_->byteOffset)
      fail(file, "accessor starts past the end of its buffer view");
    if (acc_->count > 0 && acc_->count - 1 > (view.byteLength - acc_->byteOffset - elem) / stride_)
      fail(file, "accessor reaches past the end of its buffer view (truncated?)");
    data_ = buf.data.data() + view.byteOffset + acc_->byteOffset;
  }
  size_t count() const { return acc_->count; }
  int components() const { return comps_; }
  double get(size_t i, int k) const {
    const unsigned char* p = data_ + i * stride_ + size_t(k * csize_);
    const bool norm = acc_->normalized;
    switch (acc_->componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return norm ? p[0] / 255.0 : p[0];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return norm ? v / 65535.0 : v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_BYTE: return norm ? std::max(int8_t(p[0]) / 127.0, -1.0) : int8_t(p[0]);
      case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return norm ? std::max(v / 32767.0, -1.0) : v; }
      default: return 0;
    }
  }

 private:
  const tinygltf::Accessor* acc_;
  const unsigned char* data_;
  size_t stride_;
  int comps_, csize_;
};

// glTF 2.0 is +Y up (§3.4, metres, right-handed); plantrec is +Z up. Reading turns the file's
// y-up world into ours, R_x(+90°): (x, y, z) -> (x, −z, y); writing puts our z-up data under one
// root node with the inverse, R_x(−90°), so viewers (Blender, three.js) show the plant upright.
Eigen::Matrix4d yUpToZUp() {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.block<3, 3>(0, 0) = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return M;
}

Eigen::Matrix4d nodeMatrix(const tinygltf::Node& n) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int i = 0; i < 16; ++i) M(i % 4, i / 4) = n.matrix[size_t(i)];  // column-major
    return M;
  }
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3) T.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) T.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]).normalized());
  if (n.scale.size() == 3) T.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return T.matrix();
}

// Base-colour texture sampled (nearest texel, repeat) at uv.
Eigen::Vector3f sampleTexture(const tinygltf::Image& img, double u, double v) {
  if (img.width <= 0 || img.height <= 0 || img.image.empty() || img.bits != 8) return Eigen::Vector3f::Ones();
  u -= std::floor(u);
  v -= std::floor(v);
  const int x = std::min(img.width - 1, int(u * img.width)), y = std::min(img.height - 1, int(v * img.height));
  const unsigned char* p = &img.image[(size_t(y) * img.width + x) * size_t(img.component)];
  if (img.component < 3) return Eigen::Vector3f::Constant(srgbToLinear(p[0]));
  return {srgbToLinear(p[0]), srgbToLinear(p[1]), srgbToLinear(p[2])};
}

void addPrimitive(const tinygltf::Model& m, const tinygltf::Primitive& prim, const Eigen::Matrix4d& M,
                  const std::string& name, SurfaceModel& out, const fs::path& file) {
  if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) return;  // points and lines: nothing to render
  auto pos_it = prim.attributes.find("POSITION");
  if (pos_it == prim.attributes.end()) fail(file, "primitive of '" + name + "' has no POSITION");
  const AccessorView pos(m, pos_it->second, file);
  TriangleMesh part;
  const Eigen::Matrix3d N = M.topLeftCorner<3, 3>().inverse().transpose();
  for (size_t i = 0; i < pos.count(); ++i) {
    const Eigen::Vector4d p(pos.get(i, 0), pos.get(i, 1), pos.get(i, 2), 1.0);
    part.vertices.push_back((M * p).head<3>().cast<float>());
  }
  if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
    const AccessorView nv(m, it->second, file);
    for (size_t i = 0; i < nv.count() && i < pos.count(); ++i)
      part.normals.push_back((N * Eigen::Vector3d(nv.get(i, 0), nv.get(i, 1), nv.get(i, 2))).normalized().cast<float>());
  }
  SurfaceMaterial mat;
  mat.base_color = Eigen::Vector3f::Ones();  // glTF's default material is white
  const tinygltf::Image* texture = nullptr;
  int texcoord = 0;
  if (prim.material >= 0 && size_t(prim.material) < m.materials.size()) {
    const auto& gm = m.materials[size_t(prim.material)];
    const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
    if (f.size() >= 3) mat.base_color = Eigen::Vector3f(float(f[0]), float(f[1]), float(f[2]));
    if (gm.extras.Has("ir_reflectivity")) mat.ir_reflectivity = float(gm.extras.Get("ir_reflectivity").GetNumberAsDouble());
    const int tex = gm.pbrMetallicRoughness.baseColorTexture.index;
    texcoord = gm.pbrMetallicRoughness.baseColorTexture.texCoord;
    if (tex >= 0 && size_t(tex) < m.textures.size() && m.textures[size_t(tex)].source >= 0 &&
        size_t(m.textures[size_t(tex)].source) < m.images.size())
      texture = &m.images[size_t(m.textures[size_t(tex)].source)];
  }
  std::vector<Eigen::Vector3f> colors(pos.count(), mat.base_color);
  bool has_colors = false;
  if (auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end()) {
    const AccessorView cv(m, it->second, file);
    for (size_t i = 0; i < cv.count() && i < pos.count(); ++i)
      colors[i] = colors[i].cwiseProduct(Eigen::Vector3f(float(cv.get(i, 0)), float(cv.get(i, 1)), float(cv.get(i, 2))));
    has_colors = true;
  }
  if (auto it = prim.attributes.find("TEXCOORD_" + std::to_string(texcoord)); texture && it != prim.attributes.end()) {
    const AccessorView uv(m, it->second, file);
    for (size_t i = 0; i < uv.count() && i < pos.count(); ++i)
      colors[i] = colors[i].cwiseProduct(sampleTexture(*texture, uv.get(i, 0), uv.get(i, 1)));
    has_colors = true;
  }
  if (has_colors)
    for (const auto& c : colors) part.colors.push_back({linearToSrgb(c.x()), linearToSrgb(c.y()), linearToSrgb(c.z())});
  std::vector<uint32_t> idx;
  if (prim.indices >= 0) {
    const AccessorView iv(m, prim.indices, file);
    for (size_t i = 0; i < iv.count(); ++i) idx.push_back(uint32_t(iv.get(i, 0)));
  } else {
    for (size_t i = 0; i < pos.count(); ++i) idx.push_back(uint32_t(i));
  }
  const bool flip = M.topLeftCorner<3, 3>().determinant() < 0;  // mirroring transforms flip winding
  for (size_t t = 0; t + 2 < idx.size(); t += 3) {
    Eigen::Vector3i tri(int(idx[t]), int(idx[t + 1]), int(idx[t + 2]));
    if (size_t(tri.maxCoeff()) >= pos.count()) fail(file, "index refers to a vertex that does not exist");
    if (flip) std::swap(tri[1], tri[2]);
    part.triangles.push_back(tri);
  }
  if (part.triangles.empty()) return;
  out.addPart(name, std::move(part), mat);
}

// glTF nodes form trees (glTF 2.0 §3.5.3: a node has at most one parent): a node reached twice
// is refused, which also bounds the walk by the node count (a DAG would be walked exponentially).
void addNode(const tinygltf::Model& m, int index, const Eigen::Matrix4d& parent, SurfaceModel& out,
             const fs::path& file, int depth, std::vector<char>& visited) {
  if (index < 0 || size_t(index) >= m.nodes.size() || depth > 64) fail(file, "node hierarchy is broken");
  if (visited[size_t(index)]) fail(file, "node " + std::to_string(index) + " has more than one parent (glTF nodes form trees)");
  visited[size_t(index)] = 1;
  const auto& node = m.nodes[size_t(index)];
  const Eigen::Matrix4d M = parent * nodeMatrix(node);
  if (node.mesh >= 0 && size_t(node.mesh) < m.meshes.size()) {
    const auto& mesh = m.meshes[size_t(node.mesh)];
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      std::string name = !node.name.empty() ? node.name : !mesh.name.empty() ? mesh.name : "mesh_" + std::to_string(node.mesh);
      if (mesh.primitives.size() > 1) name += "_" + std::to_string(p);
      addPrimitive(m, mesh.primitives[p], M, name, out, file);
    }
  }
  for (int c : node.children) addNode(m, c, M, out, file, depth + 1, visited);
}

SurfaceModel loadGltf(const fs::path& file) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&m, &err, &warn, file.string())
                                : loader.LoadASCIIFromFile(&m, &err, &warn, file.string());
  if (!ok) fail(file, "cannot read glTF: " + (err.empty() ? std::string("unknown error") : err));
  SurfaceModel out;
  const int scene = m.defaultScene >= 0 ? m.defaultScene : 0;
  std::vector<char> visited(m.nodes.size(), 0);
  if (!m.scenes.empty() && size_t(scene) < m.scenes.size()) {
    for (int n : m.scenes[size_t(scene)].nodes) addNode(m, n, yUpToZUp(), out, file, 0, visited);
  } else {  // no scene: every root (a node nobody lists as a child)
    std::vector<char> child(m.nodes.size(), 0);
    for (const auto& node : m.nodes)
      for (int c : node.children)
        if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = 1;
    for (size_t n = 0; n < m.nodes.size(); ++n)
      if (!child[n]) addNode(m, int(n), yUpToZUp(), out, file, 0, visited);
  }
  return out;
}

SurfaceModel loadObj(const fs::path& file) {
  std::ifstream in(file);
  if (!in) fail(file, "cannot open");
  TriangleMesh mesh;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      Eigen::Vector3f v;
      if (!(ls >> v.x() >> v.y() >> v.z())) fail(file, "line " + std::to_string(line_no) + ": malformed vertex");
      mesh.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> ids;
      std::string tok;
      while (ls >> tok) {
        const int i = std::atoi(tok.c_str());  // "i", "i/t", "i/t/n", "i//n"
        const int resolved = i < 0 ? int(mesh.vertices.size()) + i : i - 1;
        if (i == 0 || resolved < 0 || size_t(resolved) >= mesh.vertices.size())
          fail(file, "line " + std::to_string(line_no) + ": face refers to a vertex that does not exist");
        ids.push_back(resolved);
      }
      for (size_t k = 2; k < ids.size(); ++k) mesh.triangles.emplace_back(ids[0], ids[k - 1], ids[k]);
    }
  }
  SurfaceModel out;
  if (!mesh.triangles.empty()) out.addPart(file.stem().string(), std::move(mesh), {});
  return out;
}

// ---------- writing ----------

struct GlbBuilder {
  tinygltf::Model model;
  std::vector<unsigned char>& data() { return model.buffers[0].data; }

  GlbBuilder() {
    model.buffers.emplace_back();
    model.asset.version = "2.0";
    model.asset.generator = "plantrec";
  }

  // The buffer grows by whole views; `reserve` it for them all first (growing a 30 MB buffer
  // view by view copied it over and over).
  template <typename T>
  int view(const std::vector<T>& values, int target) {
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = data().size();
    v.byteLength = values.size() * sizeof(T);
    v.target = target;
    const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
    data().insert(data().end(), bytes, bytes + v.byteLength);
    while (data().size() % 4) data().push_back(0);
    model.bufferViews.push_back(v);
    return int(model.bufferViews.size() - 1);
  }

  int vec3Accessor(const std::vector<Eigen::Vector3f>& v, bool with_bounds) {
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "three packed floats, as glTF's VEC3");
    tinygltf::Accessor a;
    a.bufferView = view(v, TINYGLTF_TARGET_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    a.count = v.size();
    if (with_bounds) {  // required for POSITION
      Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
      for (const auto& x : v) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
      a.minValues = {lo.x(), lo.y(), lo.z()};
      a.maxValues = {hi.x(), hi.y(), hi.z()};
    }
    model.accessors.push_back(a);
    return int(model.accessors.size() - 1);
  }

  int indexAccessor(const std::vector<uint32_t>& idx) {
    tinygltf::Accessor a;
    a.bufferView = view(idx, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = idx.size();
    model.accessors.push_back(a);
    return int(model.accessors.size() - 1);
  }
};

}  // namespace

SurfaceModel loadSurfaceModel(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "mesh file does not exist");
  if (!fs::is_regular_file(path, ec)) fail(path, "is a folder or a device, not a mesh file");
  if (fs::file_size(path, ec) == 0) fail(path, "mesh file is empty");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  SurfaceModel model;
  if (ext == ".glb" || ext == ".gltf") model = loadGltf(path);
  else if (ext == ".obj") model = loadObj(path);
  else if (ext == ".ply") model.addPart(path.stem().string(), readPlyMesh(path), {});
  else fail(path, "unsupported mesh format (use .glb, .gltf, .ply or .obj)");
  if (model.mesh.triangles.empty()) fail(path, "mesh has no triangles");
  for (const auto& v : model.mesh.vertices)
    if (!v.allFinite()) fail(path, "mesh has non-finite vertex coordinates");
  return model;
}

void writeGlb(const fs::path& path, const SurfaceModel& model) {
  const TriangleMesh& mesh = model.mesh;
  if (mesh.triangles.empty()) fail(path, "refusing to write a mesh without triangles");
  GlbBuilder b;
  // Every vertex with position, normal and colour (12 bytes each), 3 indices of 4 bytes per
  // triangle, and up to 3 bytes of padding after each of a part's 4 views (more only where
  // parts share vertices: the buffer then grows).
  b.data().reserve(mesh.vertices.size() * 36 + mesh.triangles.size() * 12 + 16 * std::max<size_t>(1, model.part_names.size()));
  tinygltf::Scene scene;
  std::vector<int> root_children;
  const bool has_colors = mesh.colors.size() == mesh.vertices.size();
  const bool has_normals = mesh.normals.size() == mesh.vertices.size();
  const size_t parts = std::max<size_t>(1, model.part_names.size());
  for (size_t part = 0; part < parts; ++part) {
    // Gather this part's triangles with their vertices renumbered.
    std::vector<int> remap(mesh.vertices.size(), -1);
    std::vector<Eigen::Vector3f> pos, nrm, col;
    std::vector<uint32_t> idx;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const int id = mesh.object_ids.size() == mesh.triangles.size() ? mesh.object_ids[t] : 0;
      if (size_t(id) != part && !(model.part_names.empty() && part == 0)) continue;
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles[t][k];
        if (remap[size_t(v)] < 0) {
          remap[size_t(v)] = int(pos.size());
          pos.push_back(mesh.vertices[size_t(v)]);
          if (has_normals) nrm.push_back(mesh.normals[size_t(v)]);
          if (has_colors) {
            const Rgb c = mesh.colors[size_t(v)];
            col.emplace_back(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b));
          }
        }
        idx.push_back(uint32_t(remap[size_t(v)]));
      }
    }
    if (idx.empty()) continue;
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = b.vec3Accessor(pos, true);
    if (has_normals) prim.attributes["NORMAL"] = b.vec3Accessor(nrm, false);
    if (has_colors) prim.attributes["COLOR_0"] = b.vec3Accessor(col, false);
    prim.indices = b.indexAccessor(idx);
    const SurfaceMaterial mat = part < model.materials.size() ? model.materials[part] : SurfaceMaterial{};
    tinygltf::Material gm;
    const std::string name = part < model.part_names.size() ? model.part_names[part] : "mesh";
    gm.name = name;
    gm.doubleSided = true;  // leaves are open surfaces seen from both sides
    gm.pbrMetallicRoughness.baseColorFactor = {mat.base_color.x(), mat.base_color.y(), mat.base_color.z(), 1.0};
    gm.pbrMetallicRoughness.metallicFactor = 0.0;
    gm.pbrMetallicRoughness.roughnessFactor = 0.9;
    tinygltf::Value::Object extras;
    extras["ir_reflectivity"] = tinygltf::Value(double(mat.ir_reflectivity));
    gm.extras = tinygltf::Value(extras);
    b.model.materials.push_back(gm);
    prim.material = int(b.model.materials.size() - 1);
    tinygltf::Mesh gmesh;
    gmesh.name = name;
    gmesh.primitives.push_back(prim);
    b.model.meshes.push_back(gmesh);
    tinygltf::Node node;
    node.name = name;
    node.mesh = int(b.model.meshes.size() - 1);
    b.model.nodes.push_back(node);
    root_children.push_back(int(b.model.nodes.size() - 1));
  }
  tinygltf::Node root;  // z up (ours) -> y up (glTF): R_x(−90°) as a quaternion (x, y, z, w)
  root.name = "plantrec_z_up";
  root.rotation = {-std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)};
  root.children = root_children;
  b.model.nodes.push_back(root);
  scene.nodes.push_back(int(b.model.nodes.size() - 1));
  b.model.scenes.push_back(scene);
  b.model.defaultScene = 0;
  tinygltf::TinyGLTF writer;
  writeFileAtomic(path, [&](std::ostream& out) {
    if (!writer.WriteGltfSceneToStream(&b.model, out, false, true)) fail(path, "tinygltf could not write the model");
  });
}

}  // namespace plantrec
