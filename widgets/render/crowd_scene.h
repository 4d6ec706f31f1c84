// The 3D crowd scene: a floor with a grid, every avatar as limbs and joints, goals, obstacles
// and optional trails — drawn into a vtkRenderer.
//
// All figures live in ONE vtkPolyData whose points are updated in place every frame (one actor
// per figure is 2-3x slower at a thousand figures on software GL). Positions are in metres with
// Y up; the caller converts from the model's units.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

// VTK stays out of this header (synergy_render links it PRIVATE): the caller's renderer is the
// one VTK type here, by pointer; the scene's VTK objects are in crowd_scene.cpp.
class vtkRenderer;

namespace synergy {

using Rgb = std::array<std::uint8_t, 3>;

struct SceneCircle {
  Eigen::Vector2d centre;  // floor coordinates (x, z), metres
  double radius_m = 0.3;
};

class CrowdScene {
 public:
  explicit CrowdScene(vtkRenderer* renderer);
  ~CrowdScene();
  CrowdScene(const CrowdScene&) = delete;
  CrowdScene& operator=(const CrowdScene&) = delete;

  // The figure's skeleton: parent of each joint (-1 for the root; parents precede children).
  // Resets the figures to `avatars` copies (all at the origin until setFigures).
  void setSkeleton(const std::vector<int>& parents, int avatars);
  int avatars() const { return avatars_; }
  int joints() const { return static_cast<int>(parents_.size()); }

  // Joint positions of every avatar, avatar-major (avatars * joints), metres, Y up; one colour
  // per avatar. Sizes must match setSkeleton (std::invalid_argument otherwise).
  void setFigures(const std::vector<Eigen::Vector3f>& positions, const std::vector<Rgb>& colours);

  void setGoals(const std::vector<Eigen::Vector2d>& goals);
  void setObstacles(const std::vector<SceneCircle>& obstacles);

  // Trails: the last `length` root positions of every avatar (0 = off).
  void setTrailLength(int length);
  int trailLength() const { return trail_length_; }
  // Avatar a's trail, oldest point first (floor positions at the trail's height).
  std::vector<Eigen::Vector3f> trail(int avatar) const;

  // Floor of +-half_size metres around the centre, grid lines every `cell` metres.
  void setFloor(const Eigen::Vector2d& centre, double half_size_m, double cell_m = 1.0);
  Eigen::Vector2d floorCentre() const { return floor_centre_; }
  double floorHalfSize() const { return floor_half_size_; }

  // Where the camera looks by default: a floor circle (the crowd's start), seen obliquely.
  void setHome(const Eigen::Vector2d& centre, double radius_m);
  // Camera back to the home view.
  void resetCamera();
  // A fixed home view instead: camera at `position` looking at `focal` (metres, Y up).
  void setHomeView(const Eigen::Vector3d& position, const Eigen::Vector3d& focal);
  // Follows an avatar: the camera first moves (keeping its direction and distance) so that the
  // avatar's root is at the centre of the view, then keeps that offset as it walks; -1 stops
  // following.
  void setFollowed(int avatar);
  int followed() const { return followed_; }

  // Framing the crowd (on by default): the camera keeps its direction of view (the user may
  // orbit) while its focal point eases to the centre of the avatars' roots (over about 0.3 s)
  // and its distance keeps a sphere around them (their floor spread plus a body's margin, plus
  // the focal point's lag) within 90 % of the narrower view angle: outward at once, inward over
  // a few seconds. The floor grows to stay under the crowd. Following an avatar takes
  // precedence. `dt_s`: the time the scene moved on since the last call (0: straight to the
  // framing).
  void setFramingCrowd(bool on) { framing_ = on; }
  bool framingCrowd() const { return framing_; }
  void updateView(double dt_s);
  // Clears every trail (after the avatars jumped, e.g. a restart of the scene).
  void clearTrails();

  // The avatar whose root projects nearest to display point (x, y) (VTK display coordinates,
  // origin bottom-left), within `max_pixels`; -1 if none.
  int pick(double x, double y, double max_pixels = 40) const;
  // Marks one avatar as selected (drawn brighter and thicker); -1 for none.
  void setSelected(int avatar);
  int selected() const { return selected_; }

  // Root position (joint 0) of an avatar in the last frame.
  Eigen::Vector3f root(int avatar) const;

  void setLineWidth(float width);

 private:
  void rebuildTopology();
  void updateTrails();

  vtkRenderer* renderer_;
  std::vector<int> parents_;
  int avatars_ = 0;
  int selected_ = -1;
  int followed_ = -1;
  Eigen::Vector3f last_followed_{0, 0, 0};
  std::vector<Eigen::Vector3f> roots_;

  struct Pipeline;  // the VTK data, mappers and actors of the figures, floor, markers, trails
  std::unique_ptr<Pipeline> vtk_;

  std::vector<Eigen::Vector2d> goals_;
  std::vector<SceneCircle> obstacles_;

  bool framing_ = true;

  int trail_length_ = 0;
  int trail_head_ = 0;
  int trail_filled_ = 0;
  std::vector<Eigen::Vector3f> trail_;  // avatars * trail_length, ring buffer per avatar

  Eigen::Vector2d home_centre_{0, 0};
  double home_radius_ = 5;
  bool home_view_ = false;
  Eigen::Vector3d home_position_{0, 0, 0}, home_focal_{0, 0, 0};
  Eigen::Vector2d floor_centre_{0, 0};
  double floor_half_size_ = 10;
  double floor_cell_ = 1;
};

}  // namespace synergy
