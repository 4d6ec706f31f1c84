// glTF export (crowd/gltf.h): a recorded crowd written as .glb and .gltf and read back with
// TinyGLTF's loader. The skin's joints, posed by the animation's keys, stand where the
// simulation had the joints; the skinned mannequin follows them and stays on the floor.
#include <tiny_gltf.h>

#include <QTemporaryDir>
#include <QtTest>
#include <map>
#include <memory>

#include "crowd/export.h"
#include "crowd/gltf.h"
#include "crowd/simulation.h"

using namespace synergy;

namespace {

ScenarioAvatar walker(Eigen::Vector2d start, std::vector<Eigen::Vector2d> goals, const std::string& style) {
  ScenarioAvatar a;
  a.start_m = start;
  a.goals_m = std::move(goals);
  a.style = style;
  a.phase_cycles = 0.0;
  return a;
}

// An accessor's floats (tightly packed, as we write them).
std::vector<float> floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<size_t>(a.bufferView)];
  const int per = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  std::vector<float> out(a.count * static_cast<size_t>(per));
  std::memcpy(out.data(), m.buffers[static_cast<size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset,
              out.size() * sizeof(float));
  return out;
}

std::vector<std::uint16_t> shorts(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<size_t>(a.bufferView)];
  std::vector<std::uint16_t> out(a.count * 4);
  std::memcpy(out.data(), m.buffers[static_cast<size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset,
              out.size() * sizeof(std::uint16_t));
  return out;
}

tinygltf::Model load(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  const bool binary = path.size() > 4 && path.substr(path.size() - 4) == ".glb";
  const bool ok = binary ? loader.LoadBinaryFromFile(&m, &err, &warn, path) : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  if (!ok) throw std::runtime_error(path + ": " + err);
  return m;
}

int node_named(const tinygltf::Model& m, const std::string& name) {
  for (size_t i = 0; i < m.nodes.size(); ++i)
    if (m.nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

class TestGltf : public QObject {
  Q_OBJECT
  std::unique_ptr<Model> model_;
  std::unique_ptr<std::vector<PhaseMaps>> maps_;

 private Q_SLOTS:
  void initTestCase() {
    model_ = std::make_unique<Model>(load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json"));
    maps_ = std::make_unique<std::vector<PhaseMaps>>(train_maps(*model_, style_mix(*model_, model_->find_style("normal"))));
  }

  void crowdReimportsWhereTheSimulationWalked() {
    // Two avatars (one at 0.8 scale), 1 s at 30 frames a second: frame 0 the start, then every
    // 4th step at 120 Hz.
    Scenario s;
    s.avatars = {walker({0, 0}, {{10, 0}}, "happy"), walker({0, 3}, {{10, 3}}, "sad")};
    s.avatars[1].scale = 0.8;
    Simulation sim(*model_, s, *maps_);
    CrowdRecorder rec(sim, 30, 100);
    std::vector<std::vector<Pose>> poses;  // per recorded frame, per avatar
    rec.record(sim);
    poses.push_back({sim.pose(0), sim.pose(1)});
    for (int k = 1; k <= 120; ++k) {
      sim.step(1);
      rec.record(sim);
      if (k % 4 == 0) poses.push_back({sim.pose(0), sim.pose(1)});
    }
    QTemporaryDir dir;
    for (const bool binary : {true, false}) {
      rec.write_gltf(sim, dir.path().toStdString() + "/out", binary);
      const tinygltf::Model m = load(dir.path().toStdString() + (binary ? "/out/crowd.glb" : "/out/crowd.gltf"));
      QCOMPARE(m.asset.version, std::string("2.0"));
      QCOMPARE(m.asset.copyright, model_->data_attribution);  // the bundled model's data credit
      QVERIFY(!m.asset.copyright.empty());
      QCOMPARE(m.skins.size(), size_t(2));
      QCOMPARE(m.animations.size(), size_t(1));
      const tinygltf::Animation& anim = m.animations[0];
      const std::vector<float> times = floats(m, anim.samplers[0].input);
      QCOMPARE(times.size(), size_t(31));
      QVERIFY(std::abs(times.back() - 1.0f) < 1e-6f);

      // Every node's local transform at each key (the rest TRS where no channel targets it).
      struct Track { std::vector<float> rotation, translation; };
      std::map<int, Track> tracks;
      for (const tinygltf::AnimationChannel& ch : anim.channels) {
        const std::vector<float> out = floats(m, anim.samplers[static_cast<size_t>(ch.sampler)].output);
        (ch.target_path == "rotation" ? tracks[ch.target_node].rotation : tracks[ch.target_node].translation) = out;
      }
      std::vector<int> parent(m.nodes.size(), -1);
      for (size_t i = 0; i < m.nodes.size(); ++i)
        for (int c : m.nodes[i].children) parent[static_cast<size_t>(c)] = static_cast<int>(i);
      auto world = [&](int node, int f) {
        Eigen::Affine3d t = Eigen::Affine3d::Identity();
        for (int n = node; n >= 0; n = parent[static_cast<size_t>(n)]) {
          const tinygltf::Node& nd = m.nodes[static_cast<size_t>(n)];
          Eigen::Vector3d tr = Eigen::Vector3d::Zero();
          Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
          if (nd.translation.size() == 3) tr = {nd.translation[0], nd.translation[1], nd.translation[2]};
          const auto it = tracks.find(n);
          if (it != tracks.end() && !it->second.translation.empty())
            tr = Eigen::Vector3f(it->second.translation.data() + 3 * f).cast<double>();
          if (it != tracks.end() && !it->second.rotation.empty()) {
            const float* r = it->second.rotation.data() + 4 * f;
            q = Eigen::Quaterniond(r[3], r[0], r[1], r[2]);
          }
          t = Eigen::Translation3d(tr) * q * t;
        }
        return t;
      };

      const int joints = static_cast<int>(model_->skeleton.joints.size());
      Rgb colour[2];
      for (int a = 0; a < 2; ++a) {
        const std::string name = "avatar_" + std::to_string(a);
        QVERIFY(node_named(m, name) >= 0);
        const tinygltf::Skin& skin = m.skins[static_cast<size_t>(a)];
        QCOMPARE(m.nodes[static_cast<size_t>(skin.skeleton)].name, std::string("Hips"));
        // joint_Root left out as in the BVH, Hips the root; one more joint per End Site.
        QVERIFY(static_cast<int>(skin.joints.size()) > joints - 1);
        double worst = 0;
        for (int f = 0; f < 31; ++f)
          for (int j = 1; j < joints; ++j) {
            const Eigen::Vector3d& q = poses[static_cast<size_t>(f)][static_cast<size_t>(a)].positions[static_cast<size_t>(j)];
            const Eigen::Vector3d expected = Eigen::Vector3d(q.z(), q.y(), -q.x()) / 100;  // as the BVH (metres)
            worst = std::max(worst, (world(skin.joints[static_cast<size_t>(j - 1)], f).translation() - expected).norm());
          }
        qInfo("%s (%s): every joint of every key within %.2g m of the simulation's", name.c_str(), binary ? "glb" : "gltf", worst);
        QVERIFY2(worst < 2e-5, qPrintable(QString::number(worst)));  // floats

        // The body: skinned by the joints' transforms times the inverse bind matrices, each
        // vertex by one joint, it stays within a limb's reach of that joint and on the floor.
        const int body = node_named(m, name + " body");
        QVERIFY(body >= 0 && m.nodes[static_cast<size_t>(body)].skin == a);
        QVERIFY(parent[static_cast<size_t>(body)] < 0);
        const tinygltf::Primitive& p = m.meshes[static_cast<size_t>(m.nodes[static_cast<size_t>(body)].mesh)].primitives[0];
        const std::vector<float> xyz = floats(m, p.attributes.at("POSITION")), weights = floats(m, p.attributes.at("WEIGHTS_0"));
        const std::vector<std::uint16_t> js = shorts(m, p.attributes.at("JOINTS_0"));
        const std::vector<float> ibm = floats(m, skin.inverseBindMatrices);
        QVERIFY(xyz.size() > 3 * 500);
        const double k = a == 1 ? 0.8 : 1.0;
        double lowest = 1e9, highest = -1e9, reach = 0;
        for (int f = 0; f < 31; f += 5) {
          double frame_low = 1e9;
          for (size_t v = 0; v < xyz.size() / 3; ++v) {
            QCOMPARE(weights[4 * v], 1.0f);
            const size_t j = js[4 * v];
            QVERIFY(j < skin.joints.size());
            const Eigen::Matrix4d inverse_bind = Eigen::Map<const Eigen::Matrix4f>(ibm.data() + 16 * j).cast<double>();
            const Eigen::Affine3d joint = world(skin.joints[j], f);
            const Eigen::Vector3d at = (joint.matrix() * inverse_bind * Eigen::Vector4d(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2], 1)).head<3>();
            reach = std::max(reach, (at - joint.translation()).norm());
            frame_low = std::min(frame_low, at.y());
            highest = std::max(highest, at.y());
          }
          lowest = std::min(lowest, frame_low);
          QVERIFY2(frame_low < 0.03 * k, qPrintable(QString::number(frame_low)));  // a foot on the floor
        }
        qInfo("%s: body %.3f .. %.3f m high, every vertex within %.2f m of its joint", name.c_str(), lowest, highest, reach);
        QVERIFY2(lowest > -0.02, qPrintable(QString::number(lowest)));
        QVERIFY2(highest > 1.4 * k && highest < 2.0 * k, qPrintable(QString::number(highest)));
        QVERIFY(reach < 0.6 * k);  // the longest bone (the thigh, 0.45 m) with its radius
        const auto& c = m.materials[static_cast<size_t>(p.material)].pbrMetallicRoughness.baseColorFactor;
        QCOMPARE(c.size(), size_t(4));
        const Rgb expected = style_colour(a == 0 ? "happy" : "sad");
        for (int i = 0; i < 3; ++i) {
          const double srgb = c[static_cast<size_t>(i)] <= 0.0031308 ? 12.92 * c[static_cast<size_t>(i)]
                                                                     : 1.055 * std::pow(c[static_cast<size_t>(i)], 1 / 2.4) - 0.055;
          QVERIFY(std::abs(srgb * 255 - expected[static_cast<size_t>(i)]) < 0.5);
          colour[a][static_cast<size_t>(i)] = static_cast<std::uint8_t>(std::lround(srgb * 255));
        }
      }
      QVERIFY(colour[0] != colour[1]);
    }
  }

  void badFiguresAreRefused() {
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, format_gltf({}, true));
    Clip c;
    c.skeleton.joints.resize(1);
    c.frame_time_s = 0.1;
    GltfFigure empty{"x", c, {}, {}};
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, format_gltf({empty}, true));  // no frames
    c.resize(3);
    GltfFigure a{"a", c, {}, {}}, b = a;
    b.clip.resize(4);
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, format_gltf({a, b}, true));  // one animation, one length
    a.limbs = {Limb{0, 5}};
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, format_gltf({a}, true));
    QVERIFY(is_gltf_path("x/Walk.GLB") && is_gltf_path("a.gltf") && !is_gltf_path("a.bvh") && !is_gltf_path("glb"));
    // An unwritable path: the error names it, nothing is left.
    a.limbs.clear();
    QTemporaryDir dir;
    QFile blocker(dir.filePath("file"));  // a directory that is a file
    QVERIFY(blocker.open(QIODevice::WriteOnly));
    blocker.close();
    const std::string path = dir.filePath("file/walk.glb").toStdString();
    try {
      write_gltf({a}, path);
      QFAIL("no error");
    } catch (const std::runtime_error& e) {
      QVERIFY2(std::string(e.what()).find(path) != std::string::npos, e.what());
    }
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden | QDir::NoDotAndDotDot), QStringList{"file"});
  }
};

QTEST_GUILESS_MAIN(TestGltf)
#include "test_gltf.moc"
