#include "render/body_bench.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "render/crowd_scene.h"
#include "render/figures.h"

namespace synergy {

namespace {

struct Recorded {
  std::vector<std::vector<Eigen::Vector3f>> positions;
  std::vector<std::vector<int>> stance;
  std::vector<Rgb> colours;
  std::vector<float> scales;
};

// The glyph way: per limb a cylinder instance (x axis along the limb, scaled by length and radius)
// and a sphere instance at each end (scaled by the end's radius).
class Glyphs {
 public:
  explicit Glyphs(vtkRenderer* renderer) {
    // The cylinder: 8 sides along x from 0 to 1, radius 1, open. The sphere: a capsule of no
    // length, radius 1, as the mesh's limbs are made (8 sides, 2 rings a hemisphere).
    {
      vtkNew<vtkPoints> p;
      vtkNew<vtkFloatArray> n;
      n->SetNumberOfComponents(3);
      vtkNew<vtkCellArray> tris;
      for (int k = 0; k < 8; ++k) {
        const double t = 2 * M_PI * k / 8;
        for (double x : {0.0, 1.0}) {
          p->InsertNextPoint(x, std::cos(t), std::sin(t));
          n->InsertNextTuple3(0, std::cos(t), std::sin(t));
        }
      }
      for (vtkIdType k = 0; k < 8; ++k) {
        const vtkIdType a = 2 * k, b = 2 * ((k + 1) % 8);
        const vtkIdType t1[3] = {a, b, b + 1}, t2[3] = {a, b + 1, a + 1};
        tris->InsertNextCell(3, t1);
        tris->InsertNextCell(3, t2);
      }
      cylinder_->SetPoints(p);
      cylinder_->GetPointData()->SetNormals(n);
      cylinder_->SetPolys(tris);
    }
    {
      const CapsuleMesh mesh;
      const Eigen::Vector3f origin(0, 0, 0);
      const Limb unit{0, 0, 1, 1, 0, 0};
      std::vector<float> xyz(3 * static_cast<size_t>(mesh.vertices())), normals(xyz.size());
      mesh.write(unit, &origin, 1, xyz.data(), normals.data());
      vtkNew<vtkPoints> p;
      vtkNew<vtkFloatArray> n;
      n->SetNumberOfComponents(3);
      for (int v = 0; v < mesh.vertices(); ++v) {
        p->InsertNextPoint(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
        n->InsertNextTuple3(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
      }
      vtkNew<vtkCellArray> tris;
      const std::vector<int>& t = mesh.triangles();
      for (size_t k = 0; k < t.size(); k += 3) {
        const vtkIdType ids[3] = {t[k], t[k + 1], t[k + 2]};
        tris->InsertNextCell(3, ids);
      }
      sphere_->SetPoints(p);
      sphere_->GetPointData()->SetNormals(n);
      sphere_->SetPolys(tris);
    }
    for (Set* s : {&limbs_, &ends_}) {
      s->points->SetDataTypeToFloat();
      s->data->SetPoints(s->points);
      s->direction->SetName("direction");
      s->direction->SetNumberOfComponents(3);
      s->scale->SetName("scale");
      s->scale->SetNumberOfComponents(3);
      s->colour->SetName("colour");
      s->colour->SetNumberOfComponents(3);
      s->data->GetPointData()->AddArray(s->direction);
      s->data->GetPointData()->AddArray(s->scale);
      s->data->GetPointData()->SetScalars(s->colour);
      s->mapper->SetInputData(s->data);
      s->mapper->SetOrientationArray("direction");
      s->mapper->SetOrientationModeToDirection();
      s->mapper->SetScaleArray("scale");
      s->mapper->SetScaleModeToScaleByVectorComponents();
      s->mapper->SetColorModeToDirectScalars();
      s->mapper->SetScalarModeToUsePointData();
      s->actor->SetMapper(s->mapper);
      s->actor->GetProperty()->SetAmbient(0.22);
      s->actor->GetProperty()->SetDiffuse(0.8);
      s->actor->GetProperty()->SetSpecular(0.18);
      s->actor->GetProperty()->SetSpecularPower(24);
      renderer->AddActor(s->actor);
    }
    limbs_.mapper->SetSourceData(cylinder_);
    ends_.mapper->SetSourceData(sphere_);
  }

  void set(const std::vector<Limb>& limbs, const std::vector<Eigen::Vector3f>& positions,
           size_t joints, const std::vector<Rgb>& colours, const std::vector<float>& scales) {
    const size_t avatars = colours.size();
    limbs_.resize(avatars * limbs.size());
    ends_.resize(2 * avatars * limbs.size());
    size_t l = 0, e = 0;
    for (size_t a = 0; a < avatars; ++a) {
      const Eigen::Vector3f* pose = positions.data() + a * joints;
      for (const Limb& limb : limbs) {
        Eigen::Vector3f from, to;
        limb_axis(limb, pose, from, to);
        const float r = 0.5f * (limb.radius_a + limb.radius_b) * scales[a];
        limbs_.put(l++, from, to - from, {(to - from).norm(), r, r}, colours[a]);
        ends_.put(e++, from, {1, 0, 0}, Eigen::Vector3f::Constant(limb.radius_a * scales[a]),
                  colours[a]);
        ends_.put(e++, to, {1, 0, 0}, Eigen::Vector3f::Constant(limb.radius_b * scales[a]),
                  colours[a]);
      }
    }
    limbs_.modified();
    ends_.modified();
  }

 private:
  struct Set {
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> direction, scale;
    vtkNew<vtkUnsignedCharArray> colour;
    vtkNew<vtkPolyData> data;
    vtkNew<vtkGlyph3DMapper> mapper;
    vtkNew<vtkActor> actor;
    void resize(size_t n) {
      const auto count = static_cast<vtkIdType>(n);
      if (points->GetNumberOfPoints() == count) return;
      points->SetNumberOfPoints(count);
      direction->SetNumberOfTuples(count);
      scale->SetNumberOfTuples(count);
      colour->SetNumberOfTuples(count);
    }
    void put(size_t i, const Eigen::Vector3f& p, const Eigen::Vector3f& d, const Eigen::Vector3f& s,
             const Rgb& c) {
      const auto id = static_cast<vtkIdType>(i);
      points->SetPoint(id, p.x(), p.y(), p.z());
      direction->SetTuple3(id, d.x(), d.y(), d.z());
      scale->SetTuple3(id, s.x(), s.y(), s.z());
      colour->SetTuple3(id, c[0], c[1], c[2]);
    }
    void modified() {
      points->Modified();
      direction->Modified();
      scale->Modified();
      colour->Modified();
      data->Modified();
    }
  };
  vtkNew<vtkPolyData> cylinder_, sphere_;
  Set limbs_, ends_;
};

enum class Way { mesh, glyphs, scene };
int last_mannequins = 0, last_fine = 0;

// A function per way (a template), so that a profiler tells the three apart:
//   valgrind --tool=callgrind --toggle-collect='*draw<*' synergy-render bench video
//   --compare-bodies
template <Way way>
[[gnu::noinline]] double draw(const ModelData& data, const Simulation& sim, const Recorded& rec,
                              int width, int height, long long* triangles) {
  const bool glyphs = way == Way::glyphs;
  const DisplaySkeleton skeleton = display_skeleton(*data.model);
  const double units_per_m = units_per_metre(*data.model);
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(true);
  window->SetSize(width, height);
  window->SetMultiSamples(0);
  window->AddRenderer(renderer);
  CrowdScene scene(renderer);
  setup_scene(scene, sim, skeleton, units_per_m);
  // The mesh and the glyphs: every figure at the fine resolution (the glyphs' spheres are the
  // fine capsule's; the scene draws lines inside the glyphs); the scene: its own level of detail.
  if (way == Way::mesh) {
    scene.setLodPixels(0);
    scene.setFinePixels(0);
  }
  if (glyphs) scene.setLodPixels(1e9);
  const MannequinBody body = mannequin_body(*data.model, skeleton, units_per_m, sim.pose(0));
  Glyphs instanced(renderer);
  vtkNew<vtkUnsignedCharArray> pixels;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t f = 0; f < rec.positions.size(); ++f) {
    scene.setFigures(rec.positions[f], rec.colours, rec.stance[f], rec.scales);
    if (glyphs)
      instanced.set(body.limbs, rec.positions[f], skeleton.joints.size(), rec.colours, rec.scales);
    scene.updateView(f > 0 ? 1.0 / 30 : 0);
    window->Render();
    window->GetPixelData(0, 0, width - 1, height - 1, 0, pixels);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (triangles) *triangles = scene.bodyTriangles();
  if (way == Way::scene)
    last_mannequins = scene.mannequinsDrawn(), last_fine = scene.fineMannequinsDrawn();
  return s;
}

}  // namespace

BodyDrawingTimes compare_body_drawing(const ModelData& data, const Scenario& scenario, int width,
                                      int height, int frames) {
  if (!data.model || !data.maps) throw std::runtime_error("no model to draw");
  SimulationOptions options;
  options.units_per_m = units_per_metre(*data.model);
  Simulation sim(*data.model, scenario, *data.maps, options);
  const DisplaySkeleton skeleton = display_skeleton(*data.model);
  Recorded rec;
  const int steps = std::max(1, static_cast<int>(std::lround(1.0 / 30 / sim.dt_s())));
  std::vector<Eigen::Vector3f> positions;
  for (int f = 0; f < frames; ++f) {
    if (f > 0)
      for (int k = 0; k < steps; ++k) sim.step(2);
    fill_figures(sim, *data.model, skeleton, options.units_per_m, positions, rec.colours);
    rec.positions.push_back(positions);
    rec.stance.emplace_back();
    fill_contacts(sim, skeleton, rec.stance.back(), rec.scales);
  }
  BodyDrawingTimes t;
  t.frames = frames;
  Simulation start(*data.model, scenario, *data.maps, options);  // the scene is set up at the start
  t.mesh_s = draw<Way::mesh>(data, start, rec, width, height, &t.mesh_triangles);
  t.glyphs_s = draw<Way::glyphs>(data, start, rec, width, height, nullptr);
  t.scene_s = draw<Way::scene>(data, start, rec, width, height, &t.scene_triangles);
  t.scene_mannequins = last_mannequins;
  t.scene_fine = last_fine;
  return t;
}

}  // namespace synergy
