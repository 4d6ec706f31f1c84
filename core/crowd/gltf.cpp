#include "crowd/gltf.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "synergy_version.h"
#include "util/file_io.h"

namespace synergy {

namespace {

// World positions of a clip's joints in its rest pose (every rotation the identity), the root
// at `root`.
std::vector<Eigen::Vector3d> rest_positions(const Skeleton& skeleton, const Eigen::Vector3d& root) {
  std::vector<Eigen::Vector3d> p(skeleton.joints.size());
  for (size_t j = 0; j < p.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    p[j] = parent < 0 ? root : p[static_cast<size_t>(parent)] + skeleton.joints[j].offset;
  }
  return p;
}

double srgb_to_linear(std::uint8_t c) {
  const double v = c / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

// The joint whose bone a limb covers: a bone's limb (a -> its child b) and a limb beyond a leaf
// move with a; a limb across two siblings (the pelvis across the hips) with their parent.
int limb_joint(const Skeleton& s, const Limb& limb) {
  const int pa = s.joints[static_cast<size_t>(limb.a)].parent, pb = s.joints[static_cast<size_t>(limb.b)].parent;
  if (pb == limb.a || limb.beyond()) return limb.a;
  if (pa == limb.b) return limb.b;
  if (pa == pb && pa >= 0) return pa;
  return limb.a;
}

// Builds the buffer and the accessors into it.
class Writer {
 public:
  explicit Writer(tinygltf::Model& m) : m_(m) { m_.buffers.resize(1); }

  // An accessor over `values` (count elements of `type`, floats).
  int floats(const std::vector<float>& values, int type, int components, int target = 0, bool bounds = false) {
    const size_t count = values.size() / static_cast<size_t>(components);
    const int view = append(values.data(), values.size() * sizeof(float), target);
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = type;
    a.count = count;
    if (bounds) {
      a.minValues.assign(static_cast<size_t>(components), std::numeric_limits<double>::infinity());
      a.maxValues.assign(static_cast<size_t>(components), -std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < count; ++i)
        for (size_t c = 0; c < static_cast<size_t>(components); ++c) {
          const double v = values[i * static_cast<size_t>(components) + c];
          a.minValues[c] = std::min(a.minValues[c], v);
          a.maxValues[c] = std::max(a.maxValues[c], v);
        }
    }
    m_.accessors.push_back(std::move(a));
    return static_cast<int>(m_.accessors.size()) - 1;
  }

  int joints(const std::vector<std::uint16_t>& values) {
    const int view = append(values.data(), values.size() * sizeof(std::uint16_t), TINYGLTF_TARGET_ARRAY_BUFFER);
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    a.type = TINYGLTF_TYPE_VEC4;
    a.count = values.size() / 4;
    m_.accessors.push_back(std::move(a));
    return static_cast<int>(m_.accessors.size()) - 1;
  }

  int indices(const std::vector<std::uint32_t>& values) {
    const int view = append(values.data(), values.size() * sizeof(std::uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = values.size();
    m_.accessors.push_back(std::move(a));
    return static_cast<int>(m_.accessors.size()) - 1;
  }

 private:
  int append(const void* data, size_t bytes, int target) {
    std::vector<unsigned char>& buffer = m_.buffers[0].data;
    buffer.resize((buffer.size() + 3) / 4 * 4, 0);  // every view starts 4-byte aligned
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buffer.size();
    v.byteLength = bytes;
    v.target = target;
    buffer.resize(buffer.size() + bytes);
    std::memcpy(buffer.data() + v.byteOffset, data, bytes);
    m_.bufferViews.push_back(std::move(v));
    return static_cast<int>(m_.bufferViews.size()) - 1;
  }
  tinygltf::Model& m_;
};

void check(const std::vector<GltfFigure>& figures) {
  if (figures.empty()) throw std::invalid_argument("glTF export: no figures to write");
  const Clip& first = figures[0].clip;
  for (const GltfFigure& f : figures) {
    const Clip& c = f.clip;
    if (c.frame_count() < 1 || c.joint_count() < 1)
      throw std::invalid_argument("glTF export: " + f.name + " has no frames or no joints");
    if (c.frame_count() != first.frame_count() || std::abs(c.frame_time_s - first.frame_time_s) > 1e-12)
      throw std::invalid_argument("glTF export: " + f.name + " has " + std::to_string(c.frame_count()) +
                                  " frames at " + std::to_string(c.fps()) + " fps, the first figure " +
                                  std::to_string(first.frame_count()) + " at " + std::to_string(first.fps()));
    for (size_t j = 1; j < c.skeleton.joints.size(); ++j)
      if (c.skeleton.joints[j].has_translation())
        throw std::invalid_argument("glTF export: joint " + c.skeleton.joints[j].name + " of " + f.name +
                                    " has position channels (expected the standard form: on the root only)");
    for (const Limb& l : f.limbs)
      if (l.a < 0 || l.b < 0 || l.a >= c.joint_count() || l.b >= c.joint_count())
        throw std::invalid_argument("glTF export: a limb of " + f.name + " names no joint of its clip");
  }
}

}  // namespace

std::vector<Limb> gltf_limbs(const Clip& clip, const std::string& left_foot, const std::string& right_foot,
                             double hip_m) {
  const std::vector<Eigen::Vector3d> p = rest_positions(clip.skeleton, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3f> rest(p.size());
  std::vector<int> parents(p.size());
  for (size_t j = 0; j < p.size(); ++j) {
    rest[j] = p[j].cast<float>();
    parents[j] = clip.skeleton.joints[j].parent;
  }
  return mannequin_limbs(rest, parents, clip.skeleton.find(left_foot), clip.skeleton.find(right_foot), hip_m).limbs;
}

std::string format_gltf(const std::vector<GltfFigure>& figures, bool binary, const std::string& copyright) {
  check(figures);
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "Synergy Studio " SYNERGY_VERSION;
  m.asset.copyright = copyright;
  Writer w(m);
  const Clip& first = figures[0].clip;
  const int frames = first.frame_count();
  std::vector<float> times(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) times[static_cast<size_t>(f)] = static_cast<float>(f * first.frame_time_s);
  const int input = w.floats(times, TINYGLTF_TYPE_SCALAR, 1, 0, true);  // sampler inputs need bounds
  tinygltf::Animation animation;
  animation.name = "walk";
  tinygltf::Scene scene;
  scene.name = "Synergy Studio";
  const CapsuleMesh capsule;

  for (const GltfFigure& fig : figures) {
    const Clip& c = fig.clip;
    const Skeleton& s = c.skeleton;
    const size_t n = s.joints.size();
    // The bind pose: the T-pose standing on the floor (its lowest joint or End Site at y 0)
    // where the walk starts.
    std::vector<Eigen::Vector3d> bind = rest_positions(s, Eigen::Vector3d::Zero());
    double lowest = 0;
    for (size_t j = 0; j < n; ++j) {
      lowest = std::min(lowest, bind[j].y());
      if (s.joints[j].end_site) lowest = std::min(lowest, (bind[j] + *s.joints[j].end_site).y());
    }
    bind = rest_positions(s, Eigen::Vector3d(c.translation(0, 0).x(), -lowest, c.translation(0, 0).z()));

    const int group = static_cast<int>(m.nodes.size());
    m.nodes.emplace_back();
    m.nodes.back().name = fig.name;
    scene.nodes.push_back(group);
    // Joint nodes, then a node per End Site.
    const int first_joint = static_cast<int>(m.nodes.size());
    tinygltf::Skin skin;
    skin.name = fig.name;
    std::vector<float> inverse_bind;
    auto add_joint = [&](const std::string& name, const Eigen::Vector3d& translation, const Eigen::Vector3d& world) {
      tinygltf::Node node;
      node.name = name;
      node.translation = {translation.x(), translation.y(), translation.z()};
      skin.joints.push_back(static_cast<int>(m.nodes.size()));
      m.nodes.push_back(std::move(node));
      // The inverse of a translation by the joint's bind position (column-major 4x4).
      const float ib[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, static_cast<float>(-world.x()),
                            static_cast<float>(-world.y()), static_cast<float>(-world.z()), 1};
      inverse_bind.insert(inverse_bind.end(), ib, ib + 16);
    };
    for (size_t j = 0; j < n; ++j)
      add_joint(s.joints[j].name, s.joints[j].parent < 0 ? bind[0] : s.joints[j].offset, bind[j]);
    for (size_t j = 0; j < n; ++j) {
      const int parent = s.joints[j].parent;
      if (parent >= 0) m.nodes[static_cast<size_t>(first_joint + parent)].children.push_back(first_joint + static_cast<int>(j));
    }
    for (size_t j = 0; j < n; ++j)
      if (s.joints[j].end_site) {
        m.nodes[static_cast<size_t>(first_joint) + j].children.push_back(static_cast<int>(m.nodes.size()));
        add_joint(s.joints[j].name + "_end", *s.joints[j].end_site, bind[j] + *s.joints[j].end_site);
      }
    m.nodes[static_cast<size_t>(group)].children.push_back(first_joint);
    skin.skeleton = first_joint;
    skin.inverseBindMatrices = w.floats(inverse_bind, TINYGLTF_TYPE_MAT4, 16);

    // The mannequin at the bind pose, each capsule skinned to one joint.
    std::vector<Eigen::Vector3f> at(n);
    for (size_t j = 0; j < n; ++j) at[j] = bind[j].cast<float>();
    const size_t per = static_cast<size_t>(capsule.vertices());
    std::vector<float> xyz(fig.limbs.size() * per * 3), normals(xyz.size()), weights;
    std::vector<std::uint16_t> joint_of;
    std::vector<std::uint32_t> triangles;
    for (size_t l = 0; l < fig.limbs.size(); ++l) {
      capsule.write(fig.limbs[l], at.data(), 1.0f, xyz.data() + l * per * 3, normals.data() + l * per * 3);
      const auto joint = static_cast<std::uint16_t>(limb_joint(s, fig.limbs[l]));
      for (size_t v = 0; v < per; ++v) {
        joint_of.insert(joint_of.end(), {joint, 0, 0, 0});
        weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
      }
      for (int t : capsule.triangles()) triangles.push_back(static_cast<std::uint32_t>(l * per + static_cast<size_t>(t)));
    }
    if (!fig.limbs.empty()) {
      tinygltf::Material material;
      material.name = fig.name;
      material.pbrMetallicRoughness.baseColorFactor = {srgb_to_linear(fig.colour[0]), srgb_to_linear(fig.colour[1]),
                                                       srgb_to_linear(fig.colour[2]), 1.0};
      material.pbrMetallicRoughness.metallicFactor = 0;
      material.pbrMetallicRoughness.roughnessFactor = 0.7;
      m.materials.push_back(std::move(material));
      tinygltf::Primitive primitive;
      primitive.mode = TINYGLTF_MODE_TRIANGLES;
      primitive.material = static_cast<int>(m.materials.size()) - 1;
      primitive.attributes["POSITION"] = w.floats(xyz, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
      primitive.attributes["NORMAL"] = w.floats(normals, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER);
      primitive.attributes["JOINTS_0"] = w.joints(joint_of);
      primitive.attributes["WEIGHTS_0"] = w.floats(weights, TINYGLTF_TYPE_VEC4, 4, TINYGLTF_TARGET_ARRAY_BUFFER);
      primitive.indices = w.indices(triangles);
      tinygltf::Mesh mesh;
      mesh.name = fig.name + " mannequin";
      mesh.primitives.push_back(std::move(primitive));
      m.meshes.push_back(std::move(mesh));
      tinygltf::Node body;
      body.name = fig.name + " body";
      body.mesh = static_cast<int>(m.meshes.size()) - 1;
      body.skin = static_cast<int>(m.skins.size());
      scene.nodes.push_back(static_cast<int>(m.nodes.size()));  // a skinned mesh's node is a root (glTF 2.0, 5.25)
      m.nodes.push_back(std::move(body));
    }
    m.skins.push_back(std::move(skin));

    // The walk: each joint's rotation (continuous in sign, for glTF's slerp between keys) and
    // the root's translation, a key a frame.
    auto channel = [&](int node, const char* path, int output) {
      tinygltf::AnimationSampler sampler;
      sampler.input = input;
      sampler.output = output;
      sampler.interpolation = "LINEAR";
      animation.samplers.push_back(std::move(sampler));
      tinygltf::AnimationChannel ch;
      ch.sampler = static_cast<int>(animation.samplers.size()) - 1;
      ch.target_node = node;
      ch.target_path = path;
      animation.channels.push_back(std::move(ch));
    };
    std::vector<float> keys(static_cast<size_t>(frames) * 4);
    for (size_t j = 0; j < n; ++j) {
      Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
      for (int f = 0; f < frames; ++f) {
        Eigen::Quaterniond q = c.rotation(f, static_cast<int>(j)).normalized();
        if (q.coeffs().dot(previous.coeffs()) < 0) q.coeffs() = -q.coeffs();
        previous = q;
        const Eigen::Vector4f v = q.coeffs().cast<float>().normalized();  // x, y, z, w as glTF
        std::copy(v.data(), v.data() + 4, keys.begin() + static_cast<std::ptrdiff_t>(f) * 4);
      }
      channel(first_joint + static_cast<int>(j), "rotation", w.floats(keys, TINYGLTF_TYPE_VEC4, 4));
    }
    std::vector<float> root(static_cast<size_t>(frames) * 3);
    for (int f = 0; f < frames; ++f)
      for (int k = 0; k < 3; ++k) root[static_cast<size_t>(f) * 3 + static_cast<size_t>(k)] = static_cast<float>(c.translation(f, 0)(k));
    channel(first_joint, "translation", w.floats(root, TINYGLTF_TYPE_VEC3, 3));
  }
  m.animations.push_back(std::move(animation));
  m.scenes.push_back(std::move(scene));
  m.defaultScene = 0;

  std::ostringstream out;
  tinygltf::TinyGLTF gltf;
  if (!gltf.WriteGltfSceneToStream(&m, out, /*prettyPrint=*/!binary, binary))
    throw std::runtime_error("glTF export: TinyGLTF could not serialise the scene");
  return out.str();
}

bool is_gltf_path(const std::string& path) {
  std::string ext = path.size() >= 5 ? path.substr(path.size() - 5) : path;
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext == ".gltf" || (ext.size() == 5 && ext.substr(1) == ".glb");
}

void write_gltf(const std::vector<GltfFigure>& figures, const std::string& path, const std::string& copyright) {
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : path;
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  write_file_atomic(path, format_gltf(figures, ext == ".glb", copyright));
}

}  // namespace synergy
