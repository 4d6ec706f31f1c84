// The figures as bodies: a limb's capsule spans its joints, a mannequin's extent is its pose's
// within the limbs' reach, one soft shadow per figure lies on the floor, a stance mark lies under
// the stance foot only, the display mode and the level of detail switch between bodies and
// lines, and a rendered close-up shows a shaded body with a shadow darker than the floor.
// The default camera keeps every avatar of every bundled scenario in frame, as large as that
// allows. Rendered frames match the baselines in tests/data/baselines/ (regenerate them with
// SYNERGY_BASELINE_UPDATE=1, in a commit of their own, after looking at them).
// The render needs an X display (xvfb-run); the images are kept in test_bodies_images/.
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QImage>
#include <QTest>
#include <map>
#include <set>

#include "control_panel.h"
#include "crowd/scenario.h"
#include "crowd/simulation.h"
#include "drive/phase_map.h"
#include "mocap/analysis.h"
#include "model/model.h"
#include "render/comparison.h"
#include "render/crowd_scene.h"
#include "render/figures.h"
#include "body/mannequin.h"
#include "scene_driver.h"
#include "synthesis/synthesis.h"
#include "test_support.h"

using namespace synergy;

namespace {

// Distance of p from the segment a-b, and where along it (0..1) the nearest point is.
float segment_distance(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                       float* t_out = nullptr) {
  const Eigen::Vector3f d = b - a;
  const float t =
      d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0f, 1.0f) : 0.0f;
  if (t_out) *t_out = t;
  return (p - (a + t * d)).norm();
}

struct View {
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  View(int w, int h) {
    window->SetOffScreenRendering(true);
    window->SetSize(w, h);
    window->SetMultiSamples(0);
    window->AddRenderer(renderer);
  }
};

// One frame of a running scenario, in the scene's terms.
struct Frame {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Rgb> colours;
  std::vector<int> stance;
  std::vector<float> scales;
  void fill(const Simulation& sim, const Model& model, const DisplaySkeleton& skeleton,
            double units_per_m) {
    fill_figures(sim, model, skeleton, units_per_m, positions, colours);
    fill_contacts(sim, skeleton, stance, scales);
  }
};

QString keep_image(const QImage& image, const QString& name) {
  QDir dir = QDir::current();
  dir.mkpath(QStringLiteral("test_bodies_images"));
  const QString path = dir.absoluteFilePath(QStringLiteral("test_bodies_images/") + name);
  image.save(path);
  return path;
}

// The window's pixels as an image (VTK's rows run bottom up).
QImage grab(View& v, int w, int h) {
  vtkNew<vtkUnsignedCharArray> pixels;
  v.window->GetPixelData(0, 0, w - 1, h - 1, 0, pixels);
  QImage image(w, h, QImage::Format_RGB888);
  const unsigned char* src = pixels->GetPointer(0);
  for (int y = 0; y < h; ++y) memcpy(image.scanLine(h - 1 - y), src + static_cast<size_t>(y) * w * 3, static_cast<size_t>(w) * 3);
  return image;
}

// How far a render is from its baseline, as F3D compares its renders: each image smoothed by a
// 3x3 box (an edge that moves by a pixel between rasterisers is not a difference), then the
// share of pixels whose largest channel differs by more than 32 of 255, and the mean difference.
struct ImageDifference {
  double differing = 1;  // share of pixels, 0..1
  double mean = 255;
  QImage map;            // the difference times 4, for a person to look at
};
ImageDifference compare_images(const QImage& actual, const QImage& baseline) {
  ImageDifference d;
  if (actual.size() != baseline.size()) return d;
  const int w = actual.width(), h = actual.height();
  auto smooth = [&](const QImage& in) {
    const QImage rgb = in.convertToFormat(QImage::Format_RGB888);
    std::vector<float> out(static_cast<size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) {
          float sum = 0;
          int n = 0;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int xx = x + dx, yy = y + dy;
              if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
              sum += rgb.constScanLine(yy)[3 * xx + c];
              ++n;
            }
          out[(static_cast<size_t>(y) * w + x) * 3 + c] = sum / static_cast<float>(n);
        }
    return out;
  };
  const std::vector<float> a = smooth(actual), b = smooth(baseline);
  d.map = QImage(w, h, QImage::Format_RGB888);
  long differing = 0;
  double total = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float worst = 0;
      for (int c = 0; c < 3; ++c) {
        const size_t i = (static_cast<size_t>(y) * w + x) * 3 + c;
        const float diff = std::abs(a[i] - b[i]);
        worst = std::max(worst, diff);
        d.map.scanLine(y)[3 * x + c] = static_cast<uchar>(std::min(255.0f, 4 * diff));
      }
      total += worst;
      if (worst > 32) ++differing;
    }
  d.differing = static_cast<double>(differing) / (static_cast<double>(w) * h);
  d.mean = total / (static_cast<double>(w) * h);
  return d;
}

}  // namespace

class TestBodies : public QObject {
  Q_OBJECT

  std::shared_ptr<const Model> model_;
  std::shared_ptr<const std::vector<PhaseMaps>> maps_;
  double units_per_m_ = 100;

  std::unique_ptr<Simulation> meeting(int steps) {
    const Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    SimulationOptions o;
    o.units_per_m = units_per_m_;
    auto sim = std::make_unique<Simulation>(*model_, s, *maps_, o);
    for (int k = 0; k < steps; ++k) sim->step(2);
    return sim;
  }

 private Q_SLOTS:
  void initTestCase() {
    model_ =
        std::make_shared<Model>(load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json"));
    maps_ = std::make_shared<std::vector<PhaseMaps>>(
        train_maps(*model_, style_mix(*model_, model_->find_style("normal"))));
    units_per_m_ = 1.0 / guess_metres_per_unit(model_->hip_height);
  }

  // The side-by-side of a clip (synergy render --compare, the Data tab): the capture left and
  // the model's fit right, 1.2 m apart, each on the floor, close to each other where the fit is
  // good, moving over the cycle and looping at the captured period; drawn, both show.
  void comparisonWalksTheClipBesideItsFit() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const ClipComparison c = compare_clip(*model_, synergy::test::bandai_dir() + "/dataset-1_walk_happy_001.bvh");
    QVERIFY2(c.fit.vaf > 0.9, qPrintable(QString::number(c.fit.vaf)));
    ComparisonFigures figures(*model_, c);
    std::vector<Eigen::Vector3f> a, b, later;
    std::vector<Rgb> colours;
    figures.pose(0.3, a, colours);
    const size_t joints = display_skeleton(*model_).joints.size();
    QCOMPARE(a.size(), 2 * joints);
    QCOMPARE(colours.size(), size_t{2});
    double apart = 0, worst = 0, low0 = 1e9, low1 = 1e9;
    for (size_t j = 0; j < joints; ++j) {
      apart += (a[joints + j].x() - a[j].x()) / joints;
      const Eigen::Vector3f d = a[joints + j] - a[j] - Eigen::Vector3f(1.2f, 0, 0);
      worst = std::max(worst, static_cast<double>(d.norm()));
      low0 = std::min(low0, static_cast<double>(a[j].y()));
      low1 = std::min(low1, static_cast<double>(a[joints + j].y()));
    }
    qInfo("figures %.3f m apart; the fit's joints within %.3f m of the capture's", apart, worst);
    QVERIFY(std::abs(apart - 1.2) < 0.05);
    QVERIFY2(worst < 0.08, qPrintable(QString::number(worst)));
    QCOMPARE(low0, 0.0);
    QCOMPARE(low1, 0.0);
    figures.pose(0.3 + c.cycle.period_s, b, colours);  // a period later: the same pose
    figures.pose(0.3 + c.cycle.period_s / 2, later, colours);  // half a cycle: the feet swapped
    double same = 0, moved = 0;
    for (size_t j = 0; j < a.size(); ++j) {
      same = std::max(same, static_cast<double>((a[j] - b[j]).norm()));
      moved = std::max(moved, static_cast<double>((a[j] - later[j]).norm()));
    }
    QVERIFY2(same < 1e-3, qPrintable(QString::number(same)));
    QVERIFY2(moved > 0.2, qPrintable(QString::number(moved)));
    // Drawn: the grey capture in the left half of the frame, the coloured fit in the right.
    View v(480, 270);
    CrowdScene scene(v.renderer);
    figures.setup(scene);
    scene.setFigures(a, colours);
    v.window->Render();
    const QImage image = grab(v, 480, 270);
    keep_image(image, "comparison.png");
    int grey_left = 0, grey_right = 0, colour_left = 0, colour_right = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        const QColor p = image.pixelColor(x, y);
        const bool grey = std::abs(p.red() - p.green()) < 8 && std::abs(p.green() - p.blue()) < 8 && p.value() < 110;
        const bool coloured = p.saturation() > 120;
        (x < image.width() / 2 ? grey_left : grey_right) += grey;
        (x < image.width() / 2 ? colour_left : colour_right) += coloured;
      }
    qInfo("grey pixels left %d right %d; coloured left %d right %d", grey_left, grey_right, colour_left, colour_right);
    QVERIFY(grey_left > 500 && grey_left > 5 * grey_right);
    QVERIFY(colour_right > 500 && colour_right > 5 * colour_left);
  }

  // The video overlay: its line names the scenario, the time and the followed avatar's styles
  // and mu; drawn, it darkens the top left corner and nothing else, and an empty caption hides it.
  void videoOverlayNamesTheScenarioAndTheFollowedAvatar() {
    auto sim = meeting(240);  // 2 s at 120 Hz
    QCOMPARE(QString::fromStdString(video_caption(*sim, -1)), QString("meeting-emotions   t = 2.0 s"));
    const QString followed = QString::fromStdString(video_caption(*sim, 0));
    QCOMPARE(followed, QString("meeting-emotions   t = 2.0 s   avatar 0: %1 to %2, mu %3")
                           .arg(QString::fromStdString(sim->style_from(0)), QString::fromStdString(sim->style_to(0)))
                           .arg(sim->emotion(0), 0, 'f', 2));
    View v(640, 360);
    CrowdScene scene(v.renderer);
    const DisplaySkeleton skeleton = display_skeleton(*model_);
    setup_scene(scene, *sim, skeleton, units_per_m_);
    Frame f;
    f.fill(*sim, *model_, skeleton, units_per_m_);
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    scene.updateView(0);
    // Pixels of `r` that differ from the frame without a caption (a channel by more than 40).
    v.window->Render();
    const QImage plain = grab(v, 640, 360);
    const auto changed_in = [&plain](const QImage& image, const QRect& r) {
      int n = 0;
      for (int y = r.top(); y <= r.bottom(); ++y)
        for (int x = r.left(); x <= r.right(); ++x) {
          const QColor a = image.pixelColor(x, y), b = plain.pixelColor(x, y);
          n += std::max({std::abs(a.red() - b.red()), std::abs(a.green() - b.green()), std::abs(a.blue() - b.blue())}) > 40;
        }
      return n;
    };
    scene.setCaption(followed.toStdString());
    QCOMPARE(QString::fromStdString(scene.caption()), followed);
    v.window->Render();
    const QImage captioned = grab(v, 640, 360);
    keep_image(captioned, "overlay.png");
    const QRect corner(0, 0, 400, 30), below(0, 40, 640, 320);
    qInfo("pixels changed by the caption: %d in the top left corner, %d below it", changed_in(captioned, corner),
          changed_in(captioned, below));
    QVERIFY(changed_in(captioned, corner) > 300);
    QCOMPARE(changed_in(captioned, below), 0);
    scene.setCaption("");
    v.window->Render();
    QCOMPARE(changed_in(grab(v, 640, 360), corner), 0);
  }

  // A scenario's walls stand along their segments: the scene keeps them in its floor
  // coordinates, and a rendered frame shows a wall's face where there was floor without it.
  void wallsStandAlongTheirSegments() {
    const Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/corridor.json");
    Simulation sim(*model_, s, *maps_);
    View v(480, 360);
    CrowdScene scene(v.renderer);
    const DisplaySkeleton skeleton = display_skeleton(*model_);
    setup_scene(scene, sim, skeleton, sim.units_per_m());
    scene.setFramingCrowd(false);
    QCOMPARE(scene.walls().size(), s.walls.size());
    for (size_t k = 0; k < s.walls.size(); ++k) {
      QVERIFY((scene.walls()[k].from - floor_to_scene(s.walls[k].from_m, model_->up_axis)).norm() < 1e-9);
      QVERIFY((scene.walls()[k].to - floor_to_scene(s.walls[k].to_m, model_->up_axis)).norm() < 1e-9);
    }
    // From the corridor's middle, looking at the first wall's face half a wall high.
    const Eigen::Vector2d mid = 0.5 * (scene.walls()[0].from + scene.walls()[0].to);
    const Eigen::Vector2d centre = 0.5 * (mid + 0.5 * (scene.walls()[1].from + scene.walls()[1].to));
    vtkCamera* camera = v.renderer->GetActiveCamera();
    camera->SetFocalPoint(mid.x(), 0.5, mid.y());
    camera->SetPosition(centre.x() + 0.5, 1.6, centre.y());
    v.renderer->ResetCameraClippingRange();
    auto grab = [&] {
      v.window->Render();
      vtkNew<vtkUnsignedCharArray> pixels;
      v.window->GetPixelData(0, 0, 479, 359, 0, pixels);
      QImage image(480, 360, QImage::Format_RGB888);
      for (int y = 0; y < 360; ++y)
        memcpy(image.scanLine(359 - y), pixels->GetPointer(0) + static_cast<size_t>(y) * 480 * 3, 480 * 3);
      return image;
    };
    const QImage with = grab();
    const QString kept = keep_image(with, "walls.png");
    const std::vector<SceneSegment> walls = scene.walls();
    scene.setWalls({});
    const QImage without = grab();
    // The face's middle is the image's centre (the focal point): stone there, floor without.
    const QColor a = with.pixelColor(240, 180), b = without.pixelColor(240, 180);
    qInfo("wall face %s, floor there without it %s", qPrintable(a.name()), qPrintable(b.name()));
    QVERIFY2(std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) + std::abs(a.blue() - b.blue()) > 40,
             qPrintable(QString("the wall's face looks like the floor; image %1").arg(kept)));
    QVERIFY2(a.hslSaturation() < 90, qPrintable(QString("the wall is not stone-grey; image %1").arg(kept)));
    scene.setWalls(walls);
  }

  // A tapered capsule: every vertex within its end's radius of the axis, the poles one radius
  // past each joint, the normals of unit length pointing away from the axis.
  void capsuleSpansItsJoints() {
    const CapsuleMesh mesh(8, 2);
    const std::vector<Eigen::Vector3f> joints = {{0.2f, 0.9f, -0.1f}, {0.5f, 0.5f, 0.1f}};
    const Limb limb{0, 1, 0.08f, 0.05f, 0, 0};
    std::vector<float> xyz(3 * static_cast<size_t>(mesh.vertices())), normals(xyz.size());
    mesh.write(limb, joints.data(), 1.5f, xyz.data(), normals.data());
    const float ra = 0.12f, rb = 0.075f;  // radii times the scale 1.5
    const Eigen::Vector3f axis = (joints[1] - joints[0]).normalized();
    float lowest = 1e9f, highest = -1e9f;
    for (int v = 0; v < mesh.vertices(); ++v) {
      const Eigen::Vector3f p(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
      const Eigen::Vector3f n(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
      float t = 0;
      const float d = segment_distance(p, joints[0], joints[1], &t);
      // 1e-5 m: float rounding of points a metre from the origin.
      QVERIFY2(d <= std::max(ra, rb) + 1e-5f,
               qPrintable(QString("vertex %1 is %2 m off the axis").arg(v).arg(d)));
      QVERIFY(std::abs(n.norm() - 1) < 1e-5f);
      QVERIFY(n.dot(p - (joints[0] + t * (joints[1] - joints[0]))) >= -1e-5f);  // outward
      const float along = (p - joints[0]).dot(axis);
      lowest = std::min(lowest, along);
      highest = std::max(highest, along);
    }
    const float length = (joints[1] - joints[0]).norm();
    QVERIFY(std::abs(lowest + ra) < 1e-5f);              // the pole one radius before joint a
    QVERIFY(std::abs(highest - (length + rb)) < 1e-5f);  // and one radius past joint b
    // Triangles index the capsule's own vertices, three at a time, and close it (each edge twice).
    const std::vector<int>& tri = mesh.triangles();
    QCOMPARE(tri.size() % 3, size_t(0));
    std::map<std::pair<int, int>, int> edges;
    for (size_t k = 0; k < tri.size(); k += 3)
      for (int e = 0; e < 3; ++e) {
        const int a = tri[k + e], b = tri[k + (e + 1) % 3];
        QVERIFY(a >= 0 && a < mesh.vertices());
        ++edges[{std::min(a, b), std::max(a, b)}];
      }
    for (const auto& [edge, count] : edges) QCOMPARE(count, 2);
  }

  // The mannequin of the bundled model: a bone's limb spans its two joints and every vertex is
  // within the limb's radius of them; the figure's box is the pose's within the largest reach of
  // a limb past its joints (radius, and the head's and hands' extension).
  void bodyFollowsThePose() {
    auto sim = meeting(30);
    View v(640, 360);
    CrowdScene scene(v.renderer);
    const DisplaySkeleton skeleton = display_skeleton(*model_);
    setup_scene(scene, *sim, skeleton, units_per_m_);
    const MannequinBody body = mannequin_body(*model_, skeleton, units_per_m_, sim->pose(0));
    // Every bone (the hips' offsets inside the pelvis's limb), the pelvis, head and hands.
    QVERIFY(body.limbs.size() >= skeleton.joints.size());
    scene.setLodPixels(0);
    Frame f;
    f.fill(*sim, *model_, skeleton, units_per_m_);
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    QCOMPARE(scene.mannequinsDrawn(), sim->size());
    const size_t joints = skeleton.joints.size();
    for (int a = 0; a < sim->size(); ++a) {
      const Eigen::Vector3f* pose = f.positions.data() + static_cast<size_t>(a) * joints;
      const float scale = f.scales[static_cast<size_t>(a)];
      float reach = 0;
      for (int l = 0; l < scene.limbs(); ++l) {
        const Limb& limb = body.limbs[static_cast<size_t>(l)];
        const float r = std::max(limb.radius_a, limb.radius_b) * scale;
        reach = std::max(reach, limb.beyond() ? limb.beyond_to_m + r : r);
        const std::vector<Eigen::Vector3f> vertices = scene.limbVertices(a, l);
        QVERIFY(!vertices.empty());
        Eigen::Vector3f from, to;
        limb_axis(limb, pose, from, to);
        float near_a = 1e9f, near_b = 1e9f;
        for (const Eigen::Vector3f& p : vertices) {
          QVERIFY(segment_distance(p, from, to) <= r + 1e-4f);  // 0.1 mm: float rounding
          near_a = std::min(near_a, (p - from).norm());
          near_b = std::min(near_b, (p - to).norm());
        }
        if (!limb.beyond()) {  // a bone's capsule reaches its joints: its ends lie at their radii
          QVERIFY(std::abs(near_a - limb.radius_a * scale) < 1e-4f);
          QVERIFY(std::abs(near_b - limb.radius_b * scale) < 1e-4f);
          QVERIFY((from - pose[limb.a]).norm() < 1e-6f && (to - pose[limb.b]).norm() < 1e-6f);
        }
      }
      Eigen::AlignedBox3f pose_box, body_box;
      for (size_t j = 0; j < joints; ++j) pose_box.extend(pose[j]);
      for (const Eigen::Vector3f& p : scene.bodyVertices(a)) body_box.extend(p);
      const Eigen::Vector3f lo = body_box.min() - pose_box.min(),
                            hi = body_box.max() - pose_box.max();
      // The body holds every joint and reaches no further past one than a limb's reach.
      for (int k = 0; k < 3; ++k) {
        QVERIFY2(lo[k] <= 1e-4f && lo[k] >= -reach - 1e-4f,
                 qPrintable(QString("axis %1 low by %2").arg(k).arg(lo[k])));
        QVERIFY2(hi[k] >= -1e-4f && hi[k] <= reach + 1e-4f,
                 qPrintable(QString("axis %1 high by %2").arg(k).arg(hi[k])));
      }
    }
  }

  // One shadow per figure, on the floor under its middle; a stance mark only while a foot is in
  // stance, under that foot (between its joint and its toes).
  void shadowsAndStanceMarks() {
    auto sim = meeting(0);
    View v(640, 360);
    CrowdScene scene(v.renderer);
    const DisplaySkeleton skeleton = display_skeleton(*model_);
    setup_scene(scene, *sim, skeleton, units_per_m_);
    const size_t joints = skeleton.joints.size();
    Frame f;
    int marks = 0, checked = 0;
    for (int frame = 0; frame < 40; ++frame) {
      if (frame > 0)
        for (int k = 0; k < 4; ++k) sim->step(2);
      f.fill(*sim, *model_, skeleton, units_per_m_);
      if (frame == 20) f.stance[0] = -1;  // no foot in stance: no mark
      scene.setFigures(f.positions, f.colours, f.stance, f.scales);
      for (int a = 0; a < sim->size(); ++a) {
        const GroundMark s = scene.shadow(a);
        QVERIFY(s.shown);
        // On the floor: above it (no depth fighting with the floor at 0 and the grid at 2 mm)
        // by less than a foot's clearance.
        QVERIFY(s.centre.y() > 0.002f && s.centre.y() < 0.02f);
        const Eigen::Vector3f root = scene.root(a);
        QVERIFY2(std::hypot(s.centre.x() - root.x(), s.centre.z() - root.z()) < 0.5f,
                 "shadow away from the figure");
        QVERIFY(s.radius_m > 0.2f && s.radius_m < 0.6f);
        const GroundMark m = scene.stanceMark(a);
        const int foot = f.stance[static_cast<size_t>(a)];
        QCOMPARE(m.shown, foot >= 0);
        if (foot < 0) continue;
        ++marks;
        const Eigen::Vector3f heel =
            f.positions[static_cast<size_t>(a) * joints + static_cast<size_t>(foot)];
        Eigen::Vector3f toe = heel;
        for (size_t j = 0; j < joints; ++j)
          if (skeleton.parents[j] == foot) toe = f.positions[static_cast<size_t>(a) * joints + j];
        QVERIFY(m.centre.y() > s.centre.y() && m.centre.y() < 0.02f);
        float t = 0;
        const Eigen::Vector3f flat(m.centre.x(), heel.y() + (toe.y() - heel.y()) * 0.5f,
                                   m.centre.z());
        QVERIFY2(segment_distance(flat, heel, toe, &t) < 0.05f,
                 "stance mark not under the stance foot");  // 5 cm: the heights differ
        // Nearer the stance foot than the other one.
        const int other_model = model_->feet.left == skeleton.joints[static_cast<size_t>(foot)]
                                    ? model_->feet.right
                                    : model_->feet.left;
        for (size_t j = 0; j < joints; ++j)
          if (skeleton.joints[j] == other_model) {
            const Eigen::Vector3f o = f.positions[static_cast<size_t>(a) * joints + j];
            const float to_other = std::hypot(m.centre.x() - o.x(), m.centre.z() - o.z());
            const float to_stance = std::hypot(m.centre.x() - 0.5f * (heel.x() + toe.x()),
                                               m.centre.z() - 0.5f * (heel.z() + toe.z()));
            QVERIFY(to_stance <= to_other + 1e-4f);
            ++checked;
          }
      }
    }
    QVERIFY(marks > 100);  // 4 walkers over 40 frames: mostly in stance
    QCOMPARE(checked, marks);
  }

  // Skeleton mode draws no bodies; mannequin mode draws every near figure; the level of detail
  // turns small figures into lines. The Controls' "Figures" box switches the driver's scene.
  void displayModeAndLevelOfDetail() {
    auto sim = meeting(5);
    View v(640, 360);
    CrowdScene scene(v.renderer);
    const DisplaySkeleton skeleton = display_skeleton(*model_);
    setup_scene(scene, *sim, skeleton, units_per_m_);
    Frame f;
    f.fill(*sim, *model_, skeleton, units_per_m_);
    scene.setLodPixels(0);
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    QCOMPARE(scene.mannequinsDrawn(), sim->size());
    scene.setFigureMode(FigureMode::skeleton);
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    QCOMPARE(scene.mannequinsDrawn(), 0);
    QVERIFY(scene.bodyVertices(0).empty());
    QVERIFY(scene.shadow(0).shown);  // ground contact shows in both modes
    scene.setFigureMode(FigureMode::mannequin);
    scene.setLodPixels(1e6);  // nobody is a million pixels tall
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    QCOMPARE(scene.mannequinsDrawn(), 0);
    // Near the camera the first avatar is a body, the far ones lines.
    scene.setLodPixels(100);
    scene.setFollowed(-1);
    vtkCamera* camera = v.renderer->GetActiveCamera();
    const Eigen::Vector3f r0 = scene.root(0);
    camera->SetFocalPoint(r0.x(), 0.9, r0.z());
    camera->SetPosition(r0.x() + 2.5, 1.5,
                        r0.z() + 2.5);  // 3.5 m: about 170 px for 1.7 m at 360 px
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    QVERIFY(!scene.bodyVertices(0).empty());
    QVERIFY(scene.mannequinsDrawn() < sim->size());  // the others are 10 m or more away
    // A budget of one mannequin: the largest on screen (body scale over depth) keeps its body.
    scene.setLodPixels(0);
    scene.setMaxMannequins(1);
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    QCOMPARE(scene.mannequinsDrawn(), 1);
    double p[3], fp[3];
    camera->GetPosition(p);
    camera->GetFocalPoint(fp);
    const Eigen::Vector3d eye(p[0], p[1], p[2]),
        ahead = (Eigen::Vector3d(fp[0], fp[1], fp[2]) - eye).normalized();
    int largest = -1;
    double best = 0;
    for (int a = 0; a < sim->size(); ++a) {
      const double size =
          f.scales[static_cast<size_t>(a)] / (scene.root(a).cast<double>() - eye).dot(ahead);
      if (largest < 0 || size > best) best = size, largest = a;
    }
    QVERIFY(!scene.bodyVertices(largest).empty());
    scene.setMaxMannequins(0);
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    QCOMPARE(scene.mannequinsDrawn(), sim->size());

    QCOMPARE(parse_figure_mode("skeleton").value_or(FigureMode::mannequin), FigureMode::skeleton);
    QVERIFY(!parse_figure_mode("wire"));

    SceneDriver driver;
    View v2(320, 240);
    CrowdScene driven(v2.renderer);
    driver.setScene(&driven);
    driver.start({model_, maps_},
                 load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json"));
    driven.setLodPixels(0);
    ControlPanel panel(&driver);
    QComboBox* box = panel.figureMode();
    box->setCurrentIndex(box->findData(QStringLiteral("skeleton")));
    QCOMPARE(driver.figureMode(), FigureMode::skeleton);
    QCOMPARE(driven.mannequinsDrawn(), 0);
    box->setCurrentIndex(box->findData(QStringLiteral("mannequin")));
    QCOMPARE(driven.figureMode(), FigureMode::mannequin);
    QCOMPARE(driven.mannequinsDrawn(), driver.simulation()->size());
  }

  // Two fixed frames of meeting-emotions (fixed steps, size, camera, no anti-aliasing): the
  // overview the scene sets up and a close-up of avatar 0 as mannequins with their shadows.
  QImage render_frame(bool close_up, int steps) {
    auto sim = meeting(steps);
    View v(320, 240);
    CrowdScene scene(v.renderer);
    const DisplaySkeleton skeleton = display_skeleton(*model_);
    setup_scene(scene, *sim, skeleton, units_per_m_);
    scene.setFramingCrowd(false);
    Frame f;
    f.fill(*sim, *model_, skeleton, units_per_m_);
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    if (close_up) {
      const Eigen::Vector3f r0 = scene.root(0);
      vtkCamera* camera = v.renderer->GetActiveCamera();
      camera->SetFocalPoint(r0.x(), 0.8, r0.z());
      camera->SetPosition(r0.x() + 1.6, 1.9, r0.z() + 2.4);
      v.renderer->ResetCameraClippingRange();
      scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    }
    v.window->Render();
    return grab(v, 320, 240);
  }

  void overviewFramesTheCrowdClosely() {
    // The default camera at 1280x720 in meeting-emotions: every figure, feet to head, inside the
    // frame at every frame of 6 s (30 frames a second, the camera easing as in the studio), and
    // as large as that allows: each figure's height in pixels at 1 s and at 6 s is printed.
    const Scenario sc = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    SimulationOptions o;
    o.units_per_m = units_per_m_;
    Simulation sim(*model_, sc, *maps_, o);
    View v(1280, 720);
    CrowdScene scene(v.renderer);
    const DisplaySkeleton skeleton = display_skeleton(*model_);
    setup_scene(scene, sim, skeleton, units_per_m_);
    Frame f;
    auto project = [&](const Eigen::Vector3f& p) {
      double world[4] = {p.x(), p.y(), p.z(), 1};
      v.renderer->SetWorldPoint(world);
      v.renderer->WorldToDisplay();
      double d[3];
      v.renderer->GetDisplayPoint(d);
      return Eigen::Vector2d(d[0], d[1]);
    };
    const QRectF frame(0, 0, 1280, 720);
    double smallest[2] = {1e9, 1e9}, largest[2] = {0, 0};
    for (int k = 0; k <= 180; ++k) {
      if (k > 0)
        for (int s = 0; s < 4; ++s) sim.step(2);
      f.fill(sim, *model_, skeleton, units_per_m_);
      scene.setFigures(f.positions, f.colours, f.stance, f.scales);
      scene.updateView(k == 0 ? 0 : 1.0 / 30);
      for (int a = 0; a < sim.size(); ++a) {
        const Eigen::Vector3f r = scene.root(a);
        const Eigen::Vector2d feet = project({r.x(), 0, r.z()}), head = project({r.x(), 1.75f, r.z()});
        QVERIFY2(frame.contains(feet.x(), feet.y()) && frame.contains(head.x(), head.y()),
                 qPrintable(QString("avatar %1 out of the frame at %2 s").arg(a).arg(k / 30.0)));
        const int at = k == 30 ? 0 : k == 180 ? 1 : -1;
        if (at < 0) continue;
        smallest[at] = std::min(smallest[at], (head - feet).norm());
        largest[at] = std::max(largest[at], (head - feet).norm());
      }
    }
    qInfo("figures %.0f .. %.0f px tall at 1 s, %.0f .. %.0f px at 6 s (1280x720, all in frame)", smallest[0],
          largest[0], smallest[1], largest[1]);
    // The framing uses the frame: the nearest figure is not lost in the floor.
    QVERIFY2(largest[0] > 60 && largest[1] > 90, qPrintable(QString("%1 %2").arg(largest[0]).arg(largest[1])));
  }

  void everyBundledScenarioStaysInFrame() {
    // Each bundled scenario for its whole duration under the default camera (640x360, ten
    // frames a second, easing as in the studio): every avatar's feet and head in the frame.
    const QStringList names = QDir(SYNERGY_RESOURCES_DIR "/scenarios").entryList({"*.json"}, QDir::Files, QDir::Name);
    QVERIFY(names.size() >= 9);
    for (const QString& name : names) {
      const Scenario sc = load_scenario((SYNERGY_RESOURCES_DIR "/scenarios/" + name).toStdString());
      SimulationOptions o;
      o.units_per_m = units_per_m_;
      Simulation sim(*model_, sc, *maps_, o);
      View v(640, 360);
      CrowdScene scene(v.renderer);
      const DisplaySkeleton skeleton = display_skeleton(*model_);
      setup_scene(scene, sim, skeleton, units_per_m_);
      Frame f;
      const int steps_per_frame = static_cast<int>(std::lround(0.1 / sim.dt_s()));
      const int frames = static_cast<int>(std::lround(sc.duration_s * 10));
      int worst_frame = -1, out = 0;
      for (int k = 0; k <= frames; ++k) {
        if (k > 0)
          for (int s = 0; s < steps_per_frame; ++s) sim.step(2);
        f.fill(sim, *model_, skeleton, units_per_m_);
        scene.setFigures(f.positions, f.colours, f.stance, f.scales);
        scene.updateView(k == 0 ? 0 : 0.1);
        for (int a = 0; a < sim.size(); ++a) {
          const Eigen::Vector3f r = scene.root(a);
          for (const float y : {0.0f, 1.75f}) {
            double world[4] = {r.x(), y, r.z(), 1}, d[3];
            v.renderer->SetWorldPoint(world);
            v.renderer->WorldToDisplay();
            v.renderer->GetDisplayPoint(d);
            if (d[0] < 0 || d[0] > 640 || d[1] < 0 || d[1] > 360) {
              ++out;
              if (worst_frame < 0) worst_frame = k;
            }
          }
        }
      }
      qInfo("%s: %d avatars, %.0f s, %d frames: %d points out of the frame", qPrintable(name), sim.size(),
            sc.duration_s, frames + 1, out);
      QVERIFY2(out == 0, qPrintable(QString("%1: an avatar leaves the frame at %2 s").arg(name).arg(worst_frame / 10.0)));
    }
  }

  void rendersMatchTheBaselines() {
    const bool update = qEnvironmentVariableIsSet("SYNERGY_BASELINE_UPDATE");
    const QString dir = QStringLiteral(SYNERGY_TEST_DATA_DIR "/baselines/");
    for (const bool close_up : {false, true}) {
      const QString name = close_up ? QStringLiteral("meeting-emotions-close-up.png") : QStringLiteral("meeting-emotions-overview.png");
      const QImage actual = render_frame(close_up, 240);
      if (update) {
        QVERIFY(actual.save(dir + name));
        qInfo("wrote %s", qPrintable(dir + name));
        continue;
      }
      const QImage baseline(dir + name);
      QVERIFY2(!baseline.isNull(), qPrintable(dir + name + ": no baseline (SYNERGY_BASELINE_UPDATE=1 writes it)"));
      const ImageDifference d = compare_images(actual, baseline);
      qInfo("%s: %.3f %% of the pixels differ, mean difference %.2f of 255", qPrintable(name), 100 * d.differing, d.mean);
      if (d.differing > 0.005) {
        const QString a = keep_image(actual, "actual-" + name), m = keep_image(d.map, "difference-" + name);
        QFAIL(qPrintable(QString("%1 differs from its baseline in %2 % of the pixels (at most 0.5 %); the render: %3, "
                                 "the difference: %4")
                             .arg(name)
                             .arg(100 * d.differing, 0, 'f', 2)
                             .arg(a, m)));
      }
      // The measure sees a real change: the same view a second later (the figures 1.2 m on).
      if (!close_up) {
        const ImageDifference later = compare_images(render_frame(false, 360), baseline);
        qInfo("a second later: %.3f %% differ", 100 * later.differing);
        QVERIFY2(later.differing > 0.005, qPrintable(QString::number(later.differing)));
      }
    }
  }

  // A close-up drawn by VTK: the body is smoothly shaded (many shades of its colour), the floor
  // under it darker than the floor beside it (the shadow).
  void closeUpRender() {
    auto sim = meeting(40);
    View v(640, 480);
    CrowdScene scene(v.renderer);
    const DisplaySkeleton skeleton = display_skeleton(*model_);
    setup_scene(scene, *sim, skeleton, units_per_m_);
    scene.setFramingCrowd(false);
    Frame f;
    f.fill(*sim, *model_, skeleton, units_per_m_);
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    const Eigen::Vector3f r0 = scene.root(0);
    vtkCamera* camera = v.renderer->GetActiveCamera();
    camera->SetFocalPoint(r0.x(), 0.8, r0.z());
    camera->SetPosition(r0.x() + 1.6, 1.9, r0.z() + 2.4);
    v.renderer->ResetCameraClippingRange();
    scene.setFigures(f.positions, f.colours, f.stance, f.scales);
    v.window->Render();
    vtkNew<vtkUnsignedCharArray> pixels;
    QVERIFY(v.window->GetPixelData(0, 0, 639, 479, 0, pixels));
    QImage image(640, 480, QImage::Format_RGB888);
    const unsigned char* src = pixels->GetPointer(0);
    for (int y = 0; y < 480; ++y)
      memcpy(image.scanLine(479 - y), src + static_cast<size_t>(y) * 640 * 3, 640 * 3);
    const QString kept = keep_image(image, "close_up.png");

    auto to_pixel = [&](const Eigen::Vector3f& p) {
      double world[4] = {p.x(), p.y(), p.z(), 1.0};
      v.renderer->SetWorldPoint(world);
      v.renderer->WorldToDisplay();
      double d[3];
      v.renderer->GetDisplayPoint(d);
      return QPoint(static_cast<int>(d[0]), 479 - static_cast<int>(d[1]));
    };
    const Rgb want = f.colours[0];
    std::set<QRgb> shades;
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x) {
        const QColor c = image.pixelColor(x, y);
        const QColor w(want[0], want[1], want[2]);
        if (std::abs(c.hslHue() - w.hslHue()) < 12 && c.hslSaturation() > 60)
          shades.insert(c.rgb());
      }
    // Smooth shading under two lights gives dozens of shades; a flat colour one or two.
    QVERIFY2(shades.size() > 40,
             qPrintable(
                 QString("%1 shades of the body's colour; image %2").arg(shades.size()).arg(kept)));
    // The floor at 0.6 of the shadow's radius around its centre against the floor at twice the
    // radius: grey samples only (the body and the stance mark are coloured).
    const GroundMark s = scene.shadow(0);
    auto floor_lightness = [&](float at, int& count) {
      double sum = 0;
      count = 0;
      for (int k = 0; k < 12; ++k) {
        const float t = static_cast<float>(2 * M_PI * k / 12);
        const QPoint q =
            to_pixel(s.centre + at * s.radius_m * Eigen::Vector3f(std::cos(t), 0, std::sin(t)));
        if (!image.rect().contains(q)) continue;
        const QColor c = image.pixelColor(q);
        if (c.hslSaturation() > 40) continue;
        sum += c.lightness();
        ++count;
      }
      return count ? sum / count : 0.0;
    };
    int n_in = 0, n_out = 0;
    const double lit_in = floor_lightness(0.6f, n_in), lit_out = floor_lightness(2.0f, n_out);
    QVERIFY2(n_in >= 3 && n_out >= 6,
             qPrintable(QString("floor samples %1, %2; image %3").arg(n_in).arg(n_out).arg(kept)));
    // 8 of 255: the shadow is plainly darker, not a rounding of the floor's shading.
    QVERIFY2(
        lit_in + 8 < lit_out,
        qPrintable(QString("shadow %1 vs floor %2; image %3").arg(lit_in).arg(lit_out).arg(kept)));
  }
};

QTEST_MAIN(TestBodies)
#include "test_bodies.moc"
