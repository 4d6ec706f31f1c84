#include "render/crowd_scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

namespace synergy {

struct CrowdScene::Pipeline {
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

  vtkNew<vtkPolyData> trails;
  vtkNew<vtkPolyDataMapper> trails_mapper;
  vtkNew<vtkActor> trails_actor;
};

namespace {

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

CrowdScene::CrowdScene(vtkRenderer* renderer)
    : renderer_(renderer), vtk_(std::make_unique<Pipeline>()) {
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

  vtk_->markers_mapper->SetInputData(vtk_->markers);
  vtk_->markers_actor->SetMapper(vtk_->markers_mapper);
  vtk_->markers_actor->GetProperty()->SetLineWidth(2);
  vtk_->markers_actor->GetProperty()->SetLighting(false);
  vtk_->markers_mapper->SetColorModeToDirectScalars();
  vtk_->markers_mapper->SetScalarModeToUseCellData();
  renderer_->AddActor(vtk_->markers_actor);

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

void CrowdScene::setLineWidth(float width) {
  vtk_->figures_actor->GetProperty()->SetLineWidth(width);
}

void CrowdScene::setSkeleton(const std::vector<int>& parents, int avatars) {
  for (size_t j = 0; j < parents.size(); ++j)
    if (parents[j] >= static_cast<int>(j)) throw std::invalid_argument("CrowdScene: parents must precede children");
  parents_ = parents;
  avatars_ = std::max(0, avatars);
  selected_ = selected_ < avatars_ ? selected_ : -1;
  followed_ = followed_ < avatars_ ? followed_ : -1;
  roots_.assign(static_cast<size_t>(avatars_), Eigen::Vector3f::Zero());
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
  vtk_->bones->Reset();
  vtk_->joints->Reset();
  for (vtkIdType a = 0; a < avatars_; ++a) {
    for (vtkIdType j = 0; j < joints; ++j) {
      const vtkIdType id = a * joints + j;
      vtk_->joints->InsertNextCell(1, &id);
      if (parents_[static_cast<size_t>(j)] >= 0) {
        const vtkIdType ids[2] = {a * joints + parents_[static_cast<size_t>(j)], id};
        vtk_->bones->InsertNextCell(2, ids);
      }
    }
  }
  vtk_->points->Modified();
  vtk_->colours->Modified();
  vtk_->figures->Modified();
}

void CrowdScene::setFigures(const std::vector<Eigen::Vector3f>& positions,
                            const std::vector<Rgb>& colours) {
  const size_t joints = parents_.size();
  if (positions.size() != joints * static_cast<size_t>(avatars_) ||
      colours.size() != static_cast<size_t>(avatars_))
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
  }
  vtk_->points->Modified();
  vtk_->colours->Modified();
  vtk_->figures->Modified();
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
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  double spread = 0;
  for (const Eigen::Vector3f& r : roots_)
    if (r.allFinite()) spread = std::max(spread, (Eigen::Vector2d(r.x(), r.z()) - centre).norm());
  // A body's margin around every root: half a metre sideways, from the feet to the head.
  constexpr double kFocusHeight = 0.8;
  const double radius = std::hypot(spread + 0.5, 1.0);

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
  // The narrower of the two view angles must hold the sphere.
  const double half_v = 0.5 * camera->GetViewAngle() * M_PI / 180;
  const double aspect = renderer_->GetTiledAspectRatio();
  const double half = std::min(half_v, std::atan(std::tan(half_v) * (aspect > 0 ? aspect : 1)));
  const Eigen::Vector3d sphere_centre(centre.x(), kFocusHeight, centre.y());
  const auto ease = [dt_s](double tau) { return dt_s <= 0 ? 1.0 : 1 - std::exp(-dt_s / tau); };
  focal += (sphere_centre - focal) * ease(0.3);
  // Seen from the (lagging) focal point the sphere reaches out to radius + the lag; it must fit
  // within 90 % of the view. Outward at once (nobody leaves the picture), inward over seconds.
  const double wanted = 1.1 * (radius + (sphere_centre - focal).norm()) / std::sin(half);
  distance = wanted > distance ? wanted : distance + (wanted - distance) * ease(2.0);
  const Eigen::Vector3d position = focal + back * distance;
  camera->SetFocalPoint(focal.data());
  camera->SetPosition(position.data());
  renderer_->ResetCameraClippingRange();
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
