#include "render/crowd_scene.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkLight.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkCoordinate.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

namespace synergy {

struct CrowdScene::Pipeline {
  struct Bodies {
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> normals;
    vtkNew<vtkUnsignedCharArray> colours;
    vtkNew<vtkCellArray> triangles;
    vtkNew<vtkPolyData> data;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
  };
  Bodies bodies[2];  // fine, coarse

  // Shadows and stance marks: per avatar a shadow disc, then a mark (see kShadowPoints).
  vtkNew<vtkPoints> ground_points;
  vtkNew<vtkUnsignedCharArray> ground_colours;  // RGBA: the discs fade out to their rims
  vtkNew<vtkCellArray> ground_triangles;
  vtkNew<vtkPolyData> ground;
  vtkNew<vtkPolyDataMapper> ground_mapper;
  vtkNew<vtkActor> ground_actor;

  vtkNew<vtkLight> key_light, fill_light;

  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> bones;
  vtkNew<vtkCellArray> joints;
  vtkNew<vtkUnsignedCharArray> colours;
  vtkNew<vtkPolyData> figures;
  vtkNew<vtkPolyDataMapper> figures_mapper;
  vtkNew<vtkActor> figures_actor;

  vtkNew<vtkPolyData> floor;
  vtkNew<vtkPolyDataMapper> floor_mapper;
  vtkNew<vtkActor> floor_actor;
  vtkNew<vtkPolyData> grid;
  vtkNew<vtkPolyDataMapper> grid_mapper;
  vtkNew<vtkActor> grid_actor;

  vtkNew<vtkPolyData> markers;  // goals (crosses) and obstacles (circles)
  vtkNew<vtkPolyDataMapper> markers_mapper;
  vtkNew<vtkActor> markers_actor;

  vtkNew<vtkPolyData> walls;  // a box per wall (flat-shaded quads)
  vtkNew<vtkPolyDataMapper> walls_mapper;
  vtkNew<vtkActor> walls_actor;

  vtkNew<vtkPolyData> trails;
  vtkNew<vtkPolyDataMapper> trails_mapper;
  vtkNew<vtkActor> trails_actor;

  vtkNew<vtkTextActor> caption;  // in the renderer once a caption was set
};

namespace {

// Ground marks of one avatar: a shadow (centre, an inner and an outer ring) and a stance mark
// (centre and a ring). Heights above the floor (grid lines at 2 mm): apart enough for a depth
// buffer at a crowd's viewing distance, too little to see.
constexpr int kShadowRing = 16, kMarkRing = 12;
constexpr int kShadowPoints = 1 + 2 * kShadowRing, kMarkPoints = 1 + kMarkRing;
constexpr int kGroundPoints = kShadowPoints + kMarkPoints;
constexpr float kShadowY = 0.006f, kMarkY = 0.012f;

// Limbs of a bare skeleton (no setBody): a capsule of 4 cm along every bone.
std::vector<Limb> default_limbs(const std::vector<int>& parents) {
  std::vector<Limb> limbs;
  for (size_t j = 0; j < parents.size(); ++j)
    if (parents[j] >= 0) limbs.push_back({parents[j], static_cast<int>(j), 0.04f, 0.04f, 0, 0});
  return limbs;
}

void markers_circle(vtkPoints* points, vtkCellArray* lines, const Eigen::Vector2d& c, double r,
                    float y) {
  constexpr int kSegments = 32;
  const vtkIdType first = points->GetNumberOfPoints();
  for (int k = 0; k < kSegments; ++k) {
    const double a = 2 * M_PI * k / kSegments;
    points->InsertNextPoint(c.x() + r * std::cos(a), y, c.y() + r * std::sin(a));
  }
  for (int k = 0; k < kSegments; ++k) {
    const vtkIdType ids[2] = {first + k, first + (k + 1) % kSegments};
    lines->InsertNextCell(2, ids);
  }
}

}  // namespace

const char* figure_mode_name(FigureMode mode) { return mode == FigureMode::skeleton ? "skeleton" : "mannequin"; }

std::optional<FigureMode> parse_figure_mode(const std::string& name) {
  if (name == "mannequin") return FigureMode::mannequin;
  if (name == "skeleton") return FigureMode::skeleton;
  return std::nullopt;
}

CrowdScene::CrowdScene(vtkRenderer* renderer)
    : renderer_(renderer), vtk_(std::make_unique<Pipeline>()) {
  for (Pipeline::Bodies& b : vtk_->bodies) {
    b.points->SetDataTypeToFloat();
    b.normals->SetNumberOfComponents(3);
    b.normals->SetName("normals");
    b.colours->SetNumberOfComponents(3);
    b.colours->SetName("colour");
    b.data->SetPoints(b.points);
    b.data->SetPolys(b.triangles);
    b.data->GetPointData()->SetNormals(b.normals);
    b.data->GetPointData()->SetScalars(b.colours);
    b.mapper->SetInputData(b.data);
    b.mapper->SetColorModeToDirectScalars();
    b.mapper->SetScalarModeToUsePointData();
    b.actor->SetMapper(b.mapper);
    vtkProperty* skin = b.actor->GetProperty();
    skin->SetInterpolationToGouraud();
    skin->SetAmbient(0.22);
    skin->SetDiffuse(0.8);
    skin->SetSpecular(0.18);
    skin->SetSpecularPower(24);
    // Closed capsules wound outward: their far sides never show, culled before rasterising.
    skin->BackfaceCullingOn();
    renderer_->AddActor(b.actor);
  }

  vtk_->ground_points->SetDataTypeToFloat();
  vtk_->ground_colours->SetNumberOfComponents(4);
  vtk_->ground_colours->SetName("colour");
  vtk_->ground->SetPoints(vtk_->ground_points);
  vtk_->ground->SetPolys(vtk_->ground_triangles);
  vtk_->ground->GetPointData()->SetScalars(vtk_->ground_colours);
  vtk_->ground_mapper->SetInputData(vtk_->ground);
  vtk_->ground_mapper->SetColorModeToDirectScalars();
  vtk_->ground_mapper->SetScalarModeToUsePointData();
  // Drawn over the floor, never into it: a nudge towards the camera on top of the height.
  vtk_->ground_mapper->SetResolveCoincidentTopologyToPolygonOffset();
  vtk_->ground_mapper->SetRelativeCoincidentTopologyPolygonOffsetParameters(-2, -4);
  vtk_->ground_actor->SetMapper(vtk_->ground_mapper);
  vtk_->ground_actor->GetProperty()->SetLighting(false);
  // Blended in the opaque pass, after the floor (added below, drawn in that order): VTK 9.1's
  // translucent pass without depth peeling is an order-independent pass of full-frame float
  // buffers, slow on software GL and wrong in colour inside Qt's framebuffer.
  vtk_->ground_actor->ForceOpaqueOn();

  // A key light from above the camera's left shoulder and a fainter fill from its right, both
  // moving with the camera so the bodies read the same from every side.
  renderer_->AutomaticLightCreationOff();
  renderer_->RemoveAllLights();
  vtk_->key_light->SetLightTypeToCameraLight();
  vtk_->key_light->SetPosition(-0.7, 1.0, 1.0);
  vtk_->key_light->SetFocalPoint(0, 0, 0);
  vtk_->key_light->SetIntensity(0.85);
  vtk_->fill_light->SetLightTypeToCameraLight();
  vtk_->fill_light->SetPosition(0.9, 0.1, 0.6);
  vtk_->fill_light->SetFocalPoint(0, 0, 0);
  vtk_->fill_light->SetIntensity(0.4);
  renderer_->AddLight(vtk_->key_light);
  renderer_->AddLight(vtk_->fill_light);

  vtk_->colours->SetNumberOfComponents(3);
  vtk_->colours->SetName("colour");
  vtk_->figures->SetPoints(vtk_->points);
  vtk_->figures->SetLines(vtk_->bones);
  vtk_->figures->SetVerts(vtk_->joints);
  vtk_->figures->GetPointData()->SetScalars(vtk_->colours);
  vtk_->figures_mapper->SetInputData(vtk_->figures);
  vtk_->figures_mapper->SetColorModeToDirectScalars();
  vtk_->figures_mapper->SetScalarModeToUsePointData();
  vtk_->figures_actor->SetMapper(vtk_->figures_mapper);
  vtk_->figures_actor->GetProperty()->SetLineWidth(3);
  vtk_->figures_actor->GetProperty()->SetPointSize(6);
  vtk_->figures_actor->GetProperty()->SetRenderPointsAsSpheres(true);
  vtk_->figures_actor->GetProperty()->SetAmbient(0.3);
  renderer_->AddActor(vtk_->figures_actor);

  vtk_->floor_mapper->SetInputData(vtk_->floor);
  vtk_->floor_actor->SetMapper(vtk_->floor_mapper);
  vtk_->floor_actor->GetProperty()->SetColor(0.86, 0.87, 0.85);
  vtk_->floor_actor->GetProperty()->SetAmbient(0.6);
  vtk_->floor_actor->GetProperty()->SetDiffuse(0.4);
  renderer_->AddActor(vtk_->floor_actor);
  vtk_->grid_mapper->SetInputData(vtk_->grid);
  vtk_->grid_actor->SetMapper(vtk_->grid_mapper);
  vtk_->grid_actor->GetProperty()->SetColor(0.62, 0.64, 0.62);
  vtk_->grid_actor->GetProperty()->SetLighting(false);
  renderer_->AddActor(vtk_->grid_actor);

  renderer_->AddActor(vtk_->ground_actor);

  vtk_->markers_mapper->SetInputData(vtk_->markers);
  vtk_->markers_actor->SetMapper(vtk_->markers_mapper);
  vtk_->markers_actor->GetProperty()->SetLineWidth(2);
  vtk_->markers_actor->GetProperty()->SetLighting(false);
  vtk_->markers_mapper->SetColorModeToDirectScalars();
  vtk_->markers_mapper->SetScalarModeToUseCellData();
  renderer_->AddActor(vtk_->markers_actor);

  vtk_->walls_mapper->SetInputData(vtk_->walls);
  vtk_->walls_actor->SetMapper(vtk_->walls_mapper);
  vtkProperty* stone = vtk_->walls_actor->GetProperty();
  stone->SetColor(0.72, 0.66, 0.58);
  stone->SetAmbient(0.45);
  stone->SetDiffuse(0.75);
  stone->SetInterpolationToFlat();
  renderer_->AddActor(vtk_->walls_actor);

  vtk_->trails_mapper->SetInputData(vtk_->trails);
  vtk_->trails_actor->SetMapper(vtk_->trails_mapper);
  vtk_->trails_actor->GetProperty()->SetColor(0.35, 0.45, 0.6);
  vtk_->trails_actor->GetProperty()->SetOpacity(0.6);
  vtk_->trails_actor->GetProperty()->SetLighting(false);
  vtk_->trails_actor->SetVisibility(false);
  renderer_->AddActor(vtk_->trails_actor);

  renderer_->SetBackground(0.93, 0.95, 0.97);
  renderer_->SetBackground2(0.70, 0.78, 0.86);
  renderer_->GradientBackgroundOn();
  renderer_->SetBackgroundAlpha(1.0);  // grabs are otherwise transparent
  setFloor({0, 0}, 10);
}

CrowdScene::~CrowdScene() = default;

void CrowdScene::setCaption(const std::string& text) {
  caption_ = text;
  vtkTextActor* actor = vtk_->caption;
  if (!renderer_->HasViewProp(actor)) {
    actor->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    actor->GetPositionCoordinate()->SetValue(0.012, 0.975);
    vtkTextProperty* p = actor->GetTextProperty();
    p->SetFontFamilyToArial();
    p->SetColor(0.12, 0.12, 0.14);
    p->SetBackgroundColor(1, 1, 1);
    p->SetBackgroundOpacity(0.65);
    p->SetFrame(false);
    p->SetJustificationToLeft();
    p->SetVerticalJustificationToTop();
    renderer_->AddViewProp(actor);
  }
  int height = 720;
  if (vtkRenderWindow* window = renderer_->GetRenderWindow(); window && window->GetSize()[1] > 0)
    height = window->GetSize()[1];
  actor->GetTextProperty()->SetFontSize(std::max(12, height / 36));  // 20 px at 720
  actor->SetInput(text.c_str());
  actor->SetVisibility(!text.empty());
}

void CrowdScene::setLineWidth(float width) {
  vtk_->figures_actor->GetProperty()->SetLineWidth(width);
}

void CrowdScene::setSkeleton(const std::vector<int>& parents, int avatars) {
  for (size_t j = 0; j < parents.size(); ++j)
    if (parents[j] >= static_cast<int>(j)) throw std::invalid_argument("CrowdScene: parents must precede children");
  parents_ = parents;
  avatars_ = std::max(0, avatars);
  limbs_ = default_limbs(parents_);
  body_height_m_ = 1.7;
  selected_ = selected_ < avatars_ ? selected_ : -1;
  followed_ = followed_ < avatars_ ? followed_ : -1;
  roots_.assign(static_cast<size_t>(avatars_), Eigen::Vector3f::Zero());
  root_scales_.assign(static_cast<size_t>(avatars_), 1.0f);
  rebuildTopology();
  trail_.assign(static_cast<size_t>(avatars_) * static_cast<size_t>(trail_length_), Eigen::Vector3f::Zero());
  trail_filled_ = 0;
  trail_head_ = 0;
}

void CrowdScene::rebuildTopology() {
  const vtkIdType joints = static_cast<vtkIdType>(parents_.size());
  vtk_->points->SetDataTypeToFloat();
  vtk_->points->SetNumberOfPoints(joints * avatars_);
  for (vtkIdType p = 0; p < vtk_->points->GetNumberOfPoints(); ++p)
    vtk_->points->SetPoint(p, 0, 0, 0);
  vtk_->colours->SetNumberOfTuples(joints * avatars_);
  vtk_->colours->Fill(128);
  vtk_->points->Modified();
  vtk_->colours->Modified();
  as_lines_.assign(static_cast<size_t>(avatars_), 1);
  rebuildLines();

  // Ground marks: the same triangles for every avatar, the points moved each frame.
  vtk_->ground_points->SetNumberOfPoints(static_cast<vtkIdType>(avatars_) * kGroundPoints);
  for (vtkIdType p = 0; p < vtk_->ground_points->GetNumberOfPoints(); ++p) vtk_->ground_points->SetPoint(p, 0, 0, 0);
  vtk_->ground_colours->SetNumberOfTuples(static_cast<vtkIdType>(avatars_) * kGroundPoints);
  vtk_->ground_colours->Fill(0);
  vtk_->ground_triangles->Reset();
  for (vtkIdType a = 0; a < avatars_; ++a) {
    const vtkIdType base = a * kGroundPoints;
    auto fan = [&](vtkIdType centre, vtkIdType ring, int n) {
      for (int k = 0; k < n; ++k) {
        const vtkIdType ids[3] = {centre, ring + (k + 1) % n, ring + k};  // facing up
        vtk_->ground_triangles->InsertNextCell(3, ids);
      }
    };
    fan(base, base + 1, kShadowRing);
    for (int k = 0; k < kShadowRing; ++k) {  // the band between the inner and the outer ring
      const vtkIdType i0 = base + 1 + k, i1 = base + 1 + (k + 1) % kShadowRing;
      const vtkIdType o0 = i0 + kShadowRing, o1 = i1 + kShadowRing;
      const vtkIdType t1[3] = {i0, i1, o1}, t2[3] = {i0, o1, o0};
      vtk_->ground_triangles->InsertNextCell(3, t1);
      vtk_->ground_triangles->InsertNextCell(3, t2);
    }
    fan(base + kShadowPoints, base + kShadowPoints + 1, kMarkRing);
  }
  vtk_->ground_points->Modified();
  vtk_->ground_colours->Modified();
  vtk_->ground->Modified();

  for (int layer = 0; layer < 2; ++layer) {
    layers_[layer].slots.clear();
    layers_[layer].mesh_slots = -1;
    rebuildBodies(layer);
  }
}

// Line cells for the avatars drawn as lines; dots at the joints in skeleton mode only (far
// mannequins are lines alone: a dot per joint of thousands of small figures costs more than the
// lines and shows nothing at their size).
void CrowdScene::rebuildLines() {
  lines_dirty_ = false;
  const bool dots = mode_ == FigureMode::skeleton;
  const vtkIdType joints = static_cast<vtkIdType>(parents_.size());
  vtk_->bones->Reset();
  vtk_->joints->Reset();
  for (vtkIdType a = 0; a < avatars_; ++a) {
    if (!as_lines_[static_cast<size_t>(a)]) continue;
    for (vtkIdType j = 0; j < joints; ++j) {
      const vtkIdType id = a * joints + j;
      if (dots) vtk_->joints->InsertNextCell(1, &id);
      if (parents_[static_cast<size_t>(j)] >= 0) {
        const vtkIdType ids[2] = {a * joints + parents_[static_cast<size_t>(j)], id};
        vtk_->bones->InsertNextCell(2, ids);
      }
    }
  }
  vtk_->bones->Modified();
  vtk_->joints->Modified();
  vtk_->figures->Modified();
}

// A layer's triangles for its slots' mannequins (the same capsule triangles for every limb of
// every figure, offset), and its arrays sized for them.
void CrowdScene::rebuildBodies(int layer) {
  BodyLayer& l = layers_[layer];
  Pipeline::Bodies& b = vtk_->bodies[layer];
  const int slots = static_cast<int>(l.slots.size());
  const vtkIdType per_limb = l.capsule.vertices();
  const vtkIdType per_figure = per_limb * static_cast<vtkIdType>(limbs_.size());
  b.points->SetNumberOfPoints(per_figure * slots);
  b.normals->SetNumberOfTuples(per_figure * slots);
  b.colours->SetNumberOfTuples(per_figure * slots);
  if (slots != l.mesh_slots) {
    const std::vector<int>& tri = l.capsule.triangles();
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfValues(static_cast<vtkIdType>(tri.size()) * static_cast<vtkIdType>(limbs_.size()) * slots);
    vtkIdType next = 0;
    for (vtkIdType limb = 0; limb < static_cast<vtkIdType>(limbs_.size()) * slots; ++limb)
      for (int v : tri) connectivity->SetValue(next++, limb * per_limb + v);
    b.triangles->SetData(3, connectivity);
    l.mesh_slots = slots;
  }
  b.points->Modified();
  b.data->Modified();
}

long long CrowdScene::bodyTriangles() const {
  long long n = 0;
  for (const BodyLayer& l : layers_)
    n += static_cast<long long>(l.slots.size()) * static_cast<long long>(limbs_.size()) *
         static_cast<long long>(l.capsule.triangles().size() / 3);
  return n;
}

void CrowdScene::setBody(const std::vector<Limb>& limbs, double height_m) {
  const int joints = static_cast<int>(parents_.size());
  for (const Limb& l : limbs)
    if (l.a < 0 || l.a >= joints || l.b < 0 || l.b >= joints)
      throw std::invalid_argument("CrowdScene::setBody: a limb names a joint outside the skeleton");
  limbs_ = limbs;
  body_height_m_ = height_m > 0 ? height_m : 1.7;
  for (int layer = 0; layer < 2; ++layer) {
    layers_[layer].mesh_slots = -1;
    rebuildBodies(layer);
  }
}

void CrowdScene::setFigureMode(FigureMode mode) {
  if (mode != mode_) lines_dirty_ = true;
  mode_ = mode;
}

// The height in pixels a standing figure at `root` would have on screen (infinite without a
// window to measure in, or beside the eye; 0 behind it).
double CrowdScene::projectedPixels(const Eigen::Vector3f& root, float scale) const {
  constexpr double kNear = 1e300;
  const int* size = renderer_->GetSize();
  if (!size || size[1] <= 0) return kNear;
  vtkCamera* camera = renderer_->GetActiveCamera();
  double p[3], f[3];
  camera->GetPosition(p);
  camera->GetFocalPoint(f);
  const Eigen::Vector3d eye(p[0], p[1], p[2]);
  const Eigen::Vector3d ahead = (Eigen::Vector3d(f[0], f[1], f[2]) - eye).normalized();
  const double depth = (root.cast<double>() - eye).dot(ahead);
  if (depth <= 0.1) return depth > -0.5 ? kNear : 0;  // beside the eye (in part on screen), or behind it
  const double half = std::tan(0.5 * camera->GetViewAngle() * M_PI / 180);
  return body_height_m_ * scale / (2 * depth * half) * size[1];
}

void CrowdScene::setFigures(const std::vector<Eigen::Vector3f>& positions, const std::vector<Rgb>& colours,
                            const std::vector<int>& stance, const std::vector<float>& scales) {
  const size_t joints = parents_.size();
  if (positions.size() != joints * static_cast<size_t>(avatars_) ||
      colours.size() != static_cast<size_t>(avatars_) || (!stance.empty() && stance.size() != colours.size()) ||
      (!scales.empty() && scales.size() != colours.size()))
    throw std::invalid_argument("CrowdScene::setFigures: sizes do not match the skeleton");
  auto* xyz = static_cast<float*>(vtk_->points->GetVoidPointer(0));
  unsigned char* rgb = vtk_->colours->GetPointer(0);
  for (size_t a = 0; a < static_cast<size_t>(avatars_); ++a) {
    Rgb c = colours[a];
    if (static_cast<int>(a) == selected_) {
      for (auto& v : c) v = static_cast<std::uint8_t>(std::min(255, v / 2 + 128));
    }
    for (size_t j = 0; j < joints; ++j) {
      const size_t p = a * joints + j;
      xyz[3 * p + 0] = positions[p].x();
      xyz[3 * p + 1] = positions[p].y();
      xyz[3 * p + 2] = positions[p].z();
      rgb[3 * p + 0] = c[0];
      rgb[3 * p + 1] = c[1];
      rgb[3 * p + 2] = c[2];
    }
    roots_[a] = joints ? positions[a * joints] : Eigen::Vector3f::Zero();
    root_scales_[a] = scales.empty() || !(scales[a] > 0) || !std::isfinite(scales[a]) ? 1.0f : scales[a];
  }
  vtk_->points->Modified();
  vtk_->colours->Modified();
  vtk_->figures->Modified();
  updateBodies(positions, colours, scales);
  updateGround(positions, colours, stance, scales);
  if (trail_length_ > 0) updateTrails();

  if (followed_ >= 0 && followed_ < avatars_) {
    const Eigen::Vector3f now = roots_[static_cast<size_t>(followed_)];
    const Eigen::Vector3f shift = now - last_followed_;
    vtkCamera* camera = renderer_->GetActiveCamera();
    double p[3], f[3];
    camera->GetPosition(p);
    camera->GetFocalPoint(f);
    camera->SetPosition(p[0] + shift.x(), p[1], p[2] + shift.z());
    camera->SetFocalPoint(f[0] + shift.x(), f[1], f[2] + shift.z());
    last_followed_ = now;
  }
}

void CrowdScene::setFollowed(int avatar) {
  followed_ = (avatar >= 0 && avatar < avatars_) ? avatar : -1;
  if (followed_ < 0) return;
  // Bring the avatar into the centre of the view at once: it may be off screen.
  const Eigen::Vector3f now = roots_[static_cast<size_t>(followed_)];
  vtkCamera* camera = renderer_->GetActiveCamera();
  double p[3], f[3];
  camera->GetPosition(p);
  camera->GetFocalPoint(f);
  const double dx = now.x() - f[0], dz = now.z() - f[2];
  camera->SetPosition(p[0] + dx, p[1], p[2] + dz);
  camera->SetFocalPoint(f[0] + dx, f[1], f[2] + dz);
  renderer_->ResetCameraClippingRange();
  last_followed_ = now;
}

void CrowdScene::updateView(double dt_s) {
  if (!framing_ || followed_ >= 0 || avatars_ == 0) return;
  // The roots' spread on the floor (non-finite roots are not drawn either).
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Eigen::Vector3f& r : roots_) {
    if (!r.allFinite()) continue;
    lo = lo.cwiseMin(Eigen::Vector2d(r.x(), r.z()));
    hi = hi.cwiseMax(Eigen::Vector2d(r.x(), r.z()));
  }
  if (lo.x() > hi.x()) return;
  // What to keep in view: the crowd, or the framed avatar alone; the camera looks at its middle.
  Eigen::Vector2d centre = 0.5 * (lo + hi);
  int one = framedAvatar();  // -1: the crowd (also when the framed avatar has no finite root)
  if (one >= 0 && !roots_[static_cast<size_t>(one)].allFinite()) one = -1;
  if (one >= 0) {
    const Eigen::Vector3f& r = roots_[static_cast<size_t>(one)];
    centre = Eigen::Vector2d(r.x(), r.z());
  }
  constexpr double kFocusHeight = 0.8;  // a standing figure's middle

  // Floor under the crowd: grown (never shrunk) when someone comes within 2 m of its edge.
  const double reach = (hi - floor_centre_).cwiseMax(floor_centre_ - lo).maxCoeff();
  if (reach > floor_half_size_ - 2) {
    const Eigen::Vector2d flo = lo.cwiseMin(floor_centre_ - Eigen::Vector2d::Constant(floor_half_size_));
    const Eigen::Vector2d fhi = hi.cwiseMax(floor_centre_ + Eigen::Vector2d::Constant(floor_half_size_));
    const double half = std::ceil(0.5 * (fhi - flo).maxCoeff() + 6);
    // About 40 grid lines from the centre to an edge, as setup_scene lays a large floor.
    setFloor(0.5 * (flo + fhi), half, std::max(floor_cell_, std::round(half / 40)));
  }

  vtkCamera* camera = renderer_->GetActiveCamera();
  double p[3], f[3];
  camera->GetPosition(p);
  camera->GetFocalPoint(f);
  Eigen::Vector3d focal(f[0], f[1], f[2]), back(p[0] - f[0], p[1] - f[1], p[2] - f[2]);
  double distance = back.norm();
  if (!(distance > 0)) return;
  back /= distance;
  if (orbit_deg_s_ != 0 && dt_s > 0) {
    // About the vertical (scene Y): anticlockwise seen from above.
    const double a = orbit_deg_s_ * M_PI / 180 * dt_s, c = std::cos(a), sn = std::sin(a);
    back = Eigen::Vector3d(c * back.x() + sn * back.z(), back.y(), -sn * back.x() + c * back.z());
  }
  const double tan_v = std::tan(0.5 * camera->GetViewAngle() * M_PI / 180);
  const double aspect = renderer_->GetTiledAspectRatio();
  const double tan_h = tan_v * (aspect > 0 ? aspect : 1);
  const Eigen::Vector3d target(centre.x(), kFocusHeight, centre.y());
  const auto ease = [dt_s](double tau) { return dt_s <= 0 ? 1.0 : 1 - std::exp(-dt_s / tau); };
  focal += (target - focal) * ease(0.3);
  // The camera's axes for this direction (the view up stays the scene's Y).
  const Eigen::Vector3d forward = -back;
  Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitY());
  if (right.norm() < 1e-9) right = Eigen::Vector3d::UnitX();
  right.normalize();
  const Eigen::Vector3d up = right.cross(forward);
  // Every framed figure, its feet and its head (half a metre aside either way), must project
  // within 90 % of the view from the (lagging) focal point: a point q (from the focal point) at
  // distance d is in view while |q.right| <= 0.9 tan_h (d + q.forward), and so for up. Outward
  // at once (nobody leaves the picture), inward over seconds.
  double wanted = 0;
  auto hold = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p - focal;
    const double depth = q.dot(forward);
    wanted = std::max(wanted, (std::abs(q.dot(right)) + 0.5) / (0.9 * tan_h) - depth);
    wanted = std::max(wanted, std::abs(q.dot(up)) / (0.9 * tan_v) - depth);
  };
  double tallest = 0;
  for (size_t a = 0; a < roots_.size(); ++a) {
    const Eigen::Vector3f& r = roots_[a];
    if (!r.allFinite() || (one >= 0 && static_cast<int>(a) != one)) continue;
    const double head = body_height_m_ * root_scales_[a];  // the figure's standing height
    tallest = std::max(tallest, head);
    hold(Eigen::Vector3d(r.x(), 0, r.z()));
    hold(Eigen::Vector3d(r.x(), head + 0.1, r.z()));
  }
  // Not closer than a lone figure's sphere (its feet to its head, half a metre around) fills.
  wanted = std::max(wanted, 1.1 * std::hypot(0.5, 0.5 * std::max(tallest, 1.0) + 0.1) / std::sin(std::atan(std::min(tan_v, tan_h))));
  distance = wanted > distance ? wanted : distance + (wanted - distance) * ease(2.0);
  const Eigen::Vector3d position = focal + back * distance;
  camera->SetFocalPoint(focal.data());
  camera->SetPosition(position.data());
  renderer_->ResetCameraClippingRange();
}

void CrowdScene::updateBodies(const std::vector<Eigen::Vector3f>& positions, const std::vector<Rgb>& colours,
                              const std::vector<float>& scales) {
  const size_t joints = parents_.size();
  // Level of detail: which avatars are fine or coarse mannequins this frame, which lines.
  std::vector<double> pixels(static_cast<size_t>(avatars_), -1);  // < 0: drawn as lines
  std::vector<int> bodies;
  for (size_t a = 0; a < static_cast<size_t>(avatars_); ++a) {
    if (mode_ != FigureMode::mannequin || joints == 0 || !roots_[a].allFinite()) continue;
    pixels[a] = projectedPixels(roots_[a], scales.empty() ? 1.0f : scales[a]);
    if (lod_pixels_ > 0 && pixels[a] < lod_pixels_) pixels[a] = -1;
    else bodies.push_back(static_cast<int>(a));
  }
  if (max_mannequins_ > 0 && bodies.size() > static_cast<size_t>(max_mannequins_)) {
    // The largest on screen keep their bodies.
    std::nth_element(bodies.begin(), bodies.begin() + max_mannequins_, bodies.end(),
                     [&](int x, int y) { return pixels[static_cast<size_t>(x)] > pixels[static_cast<size_t>(y)]; });
    for (size_t k = static_cast<size_t>(max_mannequins_); k < bodies.size(); ++k) pixels[static_cast<size_t>(bodies[k])] = -1;
  }
  std::vector<int> slots[2];
  bool lines_changed = false;
  for (size_t a = 0; a < static_cast<size_t>(avatars_); ++a) {
    const int layer = pixels[a] < 0 ? -1 : pixels[a] >= fine_pixels_ ? 0 : 1;
    if (layer >= 0) slots[layer].push_back(static_cast<int>(a));
    if (static_cast<char>(layer < 0) != as_lines_[a]) {
      as_lines_[a] = layer < 0;
      lines_changed = true;
    }
  }
  if (lines_changed || lines_dirty_) rebuildLines();

  for (int layer = 0; layer < 2; ++layer) {
    BodyLayer& l = layers_[layer];
    Pipeline::Bodies& b = vtk_->bodies[layer];
    l.slots = std::move(slots[layer]);
    if (static_cast<int>(l.slots.size()) != l.mesh_slots) rebuildBodies(layer);
    const size_t per_limb = static_cast<size_t>(l.capsule.vertices());
    const size_t per_figure = per_limb * limbs_.size();
    auto* xyz = static_cast<float*>(b.points->GetVoidPointer(0));
    float* normals = b.normals->GetPointer(0);
    unsigned char* rgb = b.colours->GetPointer(0);
    for (size_t slot = 0; slot < l.slots.size(); ++slot) {
      const size_t a = static_cast<size_t>(l.slots[slot]);
      const float scale = scales.empty() ? 1.0f : scales[a];
      const Eigen::Vector3f* pose = positions.data() + a * joints;
      for (size_t k = 0; k < limbs_.size(); ++k) {
        const size_t first = slot * per_figure + k * per_limb;
        l.capsule.write(limbs_[k], pose, scale, xyz + 3 * first, normals + 3 * first);
      }
      Rgb c = colours[a];
      if (static_cast<int>(a) == selected_)
        for (auto& v : c) v = static_cast<std::uint8_t>(std::min(255, v / 2 + 128));
      unsigned char* out = rgb + 3 * slot * per_figure;
      for (size_t v = 0; v < per_figure; ++v) {
        out[3 * v + 0] = c[0];
        out[3 * v + 1] = c[1];
        out[3 * v + 2] = c[2];
      }
    }
    b.points->Modified();
    b.normals->Modified();
    b.colours->Modified();
    b.data->Modified();
  }
}

void CrowdScene::updateGround(const std::vector<Eigen::Vector3f>& positions, const std::vector<Rgb>& colours,
                              const std::vector<int>& stance, const std::vector<float>& scales) {
  const size_t joints = parents_.size();
  auto* xyz = static_cast<float*>(vtk_->ground_points->GetVoidPointer(0));
  unsigned char* rgba = vtk_->ground_colours->GetPointer(0);
  auto put = [&](size_t p, float x, float y, float z, const Rgb& c, unsigned char alpha) {
    xyz[3 * p + 0] = x;
    xyz[3 * p + 1] = y;
    xyz[3 * p + 2] = z;
    rgba[4 * p + 0] = c[0];
    rgba[4 * p + 1] = c[1];
    rgba[4 * p + 2] = c[2];
    rgba[4 * p + 3] = alpha;
  };
  const Rgb shade{20, 22, 30};
  for (size_t a = 0; a < static_cast<size_t>(avatars_); ++a) {
    const size_t base = a * kGroundPoints;
    const float scale = scales.empty() ? 1.0f : scales[a];
    // The shadow: under the mean of the joints (the body's middle), darkest there, fading out
    // from half its radius to nothing at the rim.
    Eigen::Vector2f mid(0, 0);
    int finite = 0;
    for (size_t j = 0; j < joints; ++j) {
      const Eigen::Vector3f& p = positions[a * joints + j];
      if (!p.allFinite()) continue;
      mid += Eigen::Vector2f(p.x(), p.z());
      ++finite;
    }
    const bool seen = finite > 0;
    if (seen) mid /= static_cast<float>(finite);
    const float r = 0.19f * static_cast<float>(body_height_m_) * scale;
    put(base, mid.x(), kShadowY, mid.y(), shade, seen ? 120 : 0);
    for (int k = 0; k < kShadowRing; ++k) {
      const float t = static_cast<float>(2 * M_PI * k / kShadowRing), c = std::cos(t), s = std::sin(t);
      put(base + 1 + static_cast<size_t>(k), mid.x() + 0.5f * r * c, kShadowY, mid.y() + 0.5f * r * s, shade, seen ? 85 : 0);
      put(base + 1 + kShadowRing + static_cast<size_t>(k), mid.x() + r * c, kShadowY, mid.y() + r * s, shade, 0);
    }
    // The stance mark: an ellipse under the stance foot from its joint to its child (the toes);
    // hidden (transparent, collapsed) while no foot is in stance.
    const size_t mark = base + kShadowPoints;
    const int foot = stance.empty() ? -1 : stance[a];
    Eigen::Vector3f heel(mid.x(), 0, mid.y()), toe = heel;
    bool shown = foot >= 0 && static_cast<size_t>(foot) < joints;
    if (shown) {
      heel = positions[a * joints + static_cast<size_t>(foot)];
      toe = heel;
      for (size_t j = 0; j < joints; ++j)
        if (parents_[j] == foot) {
          toe = positions[a * joints + j];
          break;
        }
      shown = heel.allFinite() && toe.allFinite();
    }
    Eigen::Vector2f along(toe.x() - heel.x(), toe.z() - heel.z());
    const float length = along.norm();
    along = length > 1e-4f ? Eigen::Vector2f(along / length) : Eigen::Vector2f(1, 0);
    const Eigen::Vector2f across(-along.y(), along.x());
    const Eigen::Vector2f centre = 0.5f * (Eigen::Vector2f(heel.x(), heel.z()) + Eigen::Vector2f(toe.x(), toe.z()));
    const float major = shown ? 0.5f * length + 0.08f * scale : 0, minor = shown ? 0.07f * scale : 0;
    // In the avatar's own colour: it reads against both the grey floor and the dark shadow.
    const Rgb& own = colours[a];
    put(mark, centre.x(), kMarkY, centre.y(), own, shown ? 210 : 0);
    for (int k = 0; k < kMarkRing; ++k) {
      const float t = static_cast<float>(2 * M_PI * k / kMarkRing);
      const Eigen::Vector2f q = centre + major * std::cos(t) * along + minor * std::sin(t) * across;
      put(mark + 1 + static_cast<size_t>(k), q.x(), kMarkY, q.y(), own, shown ? 120 : 0);
    }
  }
  vtk_->ground_points->Modified();
  vtk_->ground_colours->Modified();
  vtk_->ground->Modified();
}

GroundMark CrowdScene::groundMark(int avatar, int first, int count) const {
  GroundMark m;
  if (avatar < 0 || avatar >= avatars_) return m;
  const vtkIdType base = static_cast<vtkIdType>(avatar) * kGroundPoints + first;
  double c[3];
  vtk_->ground_points->GetPoint(base, c);
  m.centre = Eigen::Vector3f(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
  m.shown = vtk_->ground_colours->GetTypedComponent(base, 3) > 0;
  for (int k = 1; k < count; ++k) {
    double p[3];
    vtk_->ground_points->GetPoint(base + k, p);
    m.radius_m = std::max(m.radius_m, static_cast<float>(std::hypot(p[0] - c[0], p[2] - c[2])));
  }
  return m;
}

GroundMark CrowdScene::shadow(int avatar) const { return groundMark(avatar, 0, kShadowPoints); }
GroundMark CrowdScene::stanceMark(int avatar) const { return groundMark(avatar, kShadowPoints, kMarkPoints); }

std::vector<Eigen::Vector3f> CrowdScene::limbVertices(int avatar, int limb) const {
  std::vector<Eigen::Vector3f> out;
  if (limb < 0 || limb >= static_cast<int>(limbs_.size())) return out;
  for (int layer = 0; layer < 2; ++layer) {
    const BodyLayer& l = layers_[layer];
    const auto slot = std::find(l.slots.begin(), l.slots.end(), avatar);
    if (slot == l.slots.end()) continue;
    const vtkIdType per_limb = l.capsule.vertices();
    const vtkIdType first =
        (static_cast<vtkIdType>(slot - l.slots.begin()) * static_cast<vtkIdType>(limbs_.size()) + limb) * per_limb;
    for (vtkIdType v = 0; v < per_limb; ++v) {
      double p[3];
      vtk_->bodies[layer].points->GetPoint(first + v, p);
      out.emplace_back(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]));
    }
  }
  return out;
}

std::vector<Eigen::Vector3f> CrowdScene::bodyVertices(int avatar) const {
  std::vector<Eigen::Vector3f> out;
  for (int l = 0; l < static_cast<int>(limbs_.size()); ++l) {
    const std::vector<Eigen::Vector3f> v = limbVertices(avatar, l);
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

std::vector<Eigen::Vector3f> CrowdScene::trail(int avatar) const {
  std::vector<Eigen::Vector3f> out;
  if (avatar < 0 || avatar >= avatars_ || trail_length_ == 0) return out;
  const size_t len = static_cast<size_t>(trail_length_);
  for (int k = 0; k < trail_filled_; ++k) {
    const int slot = (trail_head_ - trail_filled_ + k + 2 * trail_length_) % trail_length_;
    out.push_back(trail_[static_cast<size_t>(avatar) * len + static_cast<size_t>(slot)]);
  }
  return out;
}

void CrowdScene::clearTrails() {
  std::fill(trail_.begin(), trail_.end(), Eigen::Vector3f::Zero());
  trail_head_ = 0;
  trail_filled_ = 0;
  vtk_->trails->Initialize();
  vtk_->trails->Modified();
}

void CrowdScene::setSelected(int avatar) {
  selected_ = (avatar >= 0 && avatar < avatars_) ? avatar : -1;
  if (followed_ >= 0 && selected_ >= 0) setFollowed(selected_);  // following moves to the new one
}

Eigen::Vector3f CrowdScene::root(int avatar) const {
  if (avatar < 0 || avatar >= avatars_) return Eigen::Vector3f::Zero();
  return roots_[static_cast<size_t>(avatar)];
}

int CrowdScene::pick(double x, double y, double max_pixels) const {
  int best = -1;
  double best_d2 = max_pixels * max_pixels;
  for (int a = 0; a < avatars_; ++a) {
    double world[4] = {roots_[static_cast<size_t>(a)].x(), roots_[static_cast<size_t>(a)].y(),
                       roots_[static_cast<size_t>(a)].z(), 1.0};
    renderer_->SetWorldPoint(world);
    renderer_->WorldToDisplay();
    double d[3];
    renderer_->GetDisplayPoint(d);
    const double d2 = (d[0] - x) * (d[0] - x) + (d[1] - y) * (d[1] - y);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = a;
    }
  }
  return best;
}

void CrowdScene::setGoals(const std::vector<Eigen::Vector2d>& goals) {
  goals_ = goals;
  setObstacles(obstacles_);
}

void CrowdScene::setObstacles(const std::vector<SceneCircle>& obstacles) {
  obstacles_ = obstacles;
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  for (const SceneCircle& o : obstacles_) {
    const vtkIdType before = lines->GetNumberOfCells();
    markers_circle(points, lines, o.centre, o.radius_m, 0.01f);
    for (vtkIdType k = before; k < lines->GetNumberOfCells(); ++k) colours->InsertNextTuple3(150, 60, 40);
  }
  for (const Eigen::Vector2d& g : goals_) {
    constexpr double s = 0.25;
    const vtkIdType first = points->GetNumberOfPoints();
    points->InsertNextPoint(g.x() - s, 0.01, g.y() - s);
    points->InsertNextPoint(g.x() + s, 0.01, g.y() + s);
    points->InsertNextPoint(g.x() - s, 0.01, g.y() + s);
    points->InsertNextPoint(g.x() + s, 0.01, g.y() - s);
    const vtkIdType l1[2] = {first, first + 1}, l2[2] = {first + 2, first + 3};
    lines->InsertNextCell(2, l1);
    lines->InsertNextCell(2, l2);
    colours->InsertNextTuple3(30, 130, 60);
    colours->InsertNextTuple3(30, 130, 60);
  }
  vtk_->markers->SetPoints(points);
  vtk_->markers->SetLines(lines);
  vtk_->markers->GetCellData()->SetScalars(colours);
  vtk_->markers->Modified();
}

void CrowdScene::setWalls(const std::vector<SceneSegment>& walls) {
  walls_ = walls;
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> quads;
  constexpr double h = kWallHeightM, t = kWallThicknessM / 2;
  for (const SceneSegment& w : walls_) {
    Eigen::Vector2d along = w.to - w.from;
    const double length = along.norm();
    along = length > 1e-9 ? Eigen::Vector2d(along / length) : Eigen::Vector2d(1, 0);
    // The block reaches t past each end, so walls meeting at a corner close it.
    const Eigen::Vector2d side(-along.y() * t, along.x() * t), a = w.from - along * t, b = w.to + along * t;
    const Eigen::Vector2d corners[4] = {a - side, b - side, b + side, a + side};
    const vtkIdType first = points->GetNumberOfPoints();
    for (double y : {0.0, h})
      for (const Eigen::Vector2d& c : corners) points->InsertNextPoint(c.x(), y, c.y());
    // Bottom 0-3, top 4-7; faces wound outward (counter-clockwise seen from outside).
    const vtkIdType faces[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 4, 5, 1}, {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 4, 0}};
    for (const auto& f : faces) {
      const vtkIdType ids[4] = {first + f[0], first + f[1], first + f[2], first + f[3]};
      quads->InsertNextCell(4, ids);
    }
  }
  vtk_->walls->SetPoints(points);
  vtk_->walls->SetPolys(quads);
  vtk_->walls->Modified();
}

void CrowdScene::setFloor(const Eigen::Vector2d& centre, double half_size_m, double cell_m) {
  floor_centre_ = centre;
  floor_half_size_ = half_size_m;
  floor_cell_ = cell_m;
  const double x0 = centre.x() - half_size_m, x1 = centre.x() + half_size_m;
  const double z0 = centre.y() - half_size_m, z1 = centre.y() + half_size_m;
  vtkNew<vtkPoints> quad;
  quad->InsertNextPoint(x0, 0, z0);
  quad->InsertNextPoint(x1, 0, z0);
  quad->InsertNextPoint(x1, 0, z1);
  quad->InsertNextPoint(x0, 0, z1);
  vtkNew<vtkCellArray> polys;
  const vtkIdType ids[4] = {0, 3, 2, 1};  // normal up (+Y)
  polys->InsertNextCell(4, ids);
  vtk_->floor->SetPoints(quad);
  vtk_->floor->SetPolys(polys);
  vtk_->floor->Modified();

  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  const int n = static_cast<int>(std::floor(2 * half_size_m / cell_m));
  for (int k = 0; k <= n; ++k) {
    const double x = x0 + k * cell_m;
    const vtkIdType a = points->InsertNextPoint(x, 0.002, z0);
    const vtkIdType b = points->InsertNextPoint(x, 0.002, z1);
    const vtkIdType c = points->InsertNextPoint(x0, 0.002, z0 + k * cell_m);
    const vtkIdType d = points->InsertNextPoint(x1, 0.002, z0 + k * cell_m);
    const vtkIdType l1[2] = {a, b}, l2[2] = {c, d};
    lines->InsertNextCell(2, l1);
    lines->InsertNextCell(2, l2);
  }
  vtk_->grid->SetPoints(points);
  vtk_->grid->SetLines(lines);
  vtk_->grid->Modified();
}

void CrowdScene::setHome(const Eigen::Vector2d& centre, double radius_m) {
  home_view_ = false;
  home_centre_ = centre;
  home_radius_ = std::max(2.0, radius_m);
}

void CrowdScene::setHomeView(const Eigen::Vector3d& position, const Eigen::Vector3d& focal) {
  home_view_ = true;
  home_position_ = position;
  home_focal_ = focal;
}

void CrowdScene::resetCamera() {
  vtkCamera* camera = renderer_->GetActiveCamera();
  if (home_view_) {
    camera->SetFocalPoint(home_focal_.data());
    camera->SetPosition(home_position_.data());
    camera->SetViewUp(0, 1, 0);
    camera->SetViewAngle(35);
    renderer_->ResetCameraClippingRange();
    return;
  }
  // A 35 degree view angle sees a circle of radius r whole from about 2.2 r away.
  const double d = 2.2 * home_radius_ + 2;
  camera->SetFocalPoint(home_centre_.x(), 0.8, home_centre_.y());
  camera->SetPosition(home_centre_.x() + 0.45 * d, 0.55 * d, home_centre_.y() + 0.7 * d);
  camera->SetViewUp(0, 1, 0);
  camera->SetViewAngle(35);
  renderer_->ResetCameraClippingRange();
  if (followed_ >= 0) last_followed_ = roots_[static_cast<size_t>(followed_)];
}

void CrowdScene::setTrailLength(int length) {
  trail_length_ = std::max(0, length);
  trail_.assign(static_cast<size_t>(avatars_) * static_cast<size_t>(trail_length_), Eigen::Vector3f::Zero());
  trail_head_ = 0;
  trail_filled_ = 0;
  vtk_->trails_actor->SetVisibility(trail_length_ > 0);
  if (trail_length_ == 0) {
    vtk_->trails->Initialize();
    vtk_->trails->Modified();
  }
}

void CrowdScene::updateTrails() {
  const size_t len = static_cast<size_t>(trail_length_);
  for (size_t a = 0; a < static_cast<size_t>(avatars_); ++a) {
    Eigen::Vector3f r = roots_[a];
    r.y() = 0.02f;
    trail_[a * len + static_cast<size_t>(trail_head_)] = r;
  }
  trail_head_ = (trail_head_ + 1) % trail_length_;
  trail_filled_ = std::min(trail_filled_ + 1, trail_length_);

  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(avatars_) * trail_filled_);
  vtkNew<vtkCellArray> lines;
  vtkIdType next = 0;
  std::vector<vtkIdType> ids(static_cast<size_t>(trail_filled_));
  for (size_t a = 0; a < static_cast<size_t>(avatars_); ++a) {
    for (int k = 0; k < trail_filled_; ++k) {
      // oldest first
      const int slot = (trail_head_ - trail_filled_ + k + 2 * trail_length_) % trail_length_;
      const Eigen::Vector3f& p = trail_[a * len + static_cast<size_t>(slot)];
      points->SetPoint(next, p.x(), p.y(), p.z());
      ids[static_cast<size_t>(k)] = next++;
    }
    if (trail_filled_ >= 2) lines->InsertNextCell(trail_filled_, ids.data());
  }
  vtk_->trails->SetPoints(points);
  vtk_->trails->SetLines(lines);
  vtk_->trails->Modified();
}

}  // namespace synergy
