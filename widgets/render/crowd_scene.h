// The 3D crowd scene: a floor with a grid, every avatar as a shaded mannequin (a capsule per
// limb, lit by a key and a fill light) or as a line skeleton, a soft shadow under each and a mark
// under its stance foot, goals, obstacles and optional trails — drawn into a vtkRenderer.
//
// All mannequins live in ONE vtkPolyData rewritten in place every frame, as do all line figures
// and all ground marks (one actor per figure is 2-3x slower at a thousand figures on software
// GL). Mannequins smaller on screen than the level-of-detail height are drawn as lines.
// Positions are in metres with Y up; the caller converts from the model's units.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "body/mannequin.h"

// VTK stays out of this header (synergy_render links it PRIVATE): the caller's renderer is the
// one VTK type here, by pointer; the scene's VTK objects are in crowd_scene.cpp.
class vtkRenderer;

namespace synergy {


// How figures are drawn: shaded bodies or lines and dots.
enum class FigureMode { mannequin, skeleton };
const char* figure_mode_name(FigureMode mode);
// "mannequin" or "skeleton"; empty otherwise.
std::optional<FigureMode> parse_figure_mode(const std::string& name);

// A disc drawn on the floor (a shadow, a stance mark), as the scene holds it.
struct GroundMark {
  bool shown = false;               // drawn (not transparent)
  Eigen::Vector3f centre{0, 0, 0};  // metres; y is its height above the floor
  float radius_m = 0;               // its largest extent from the centre
};

struct SceneCircle {
  Eigen::Vector2d centre;  // floor coordinates (x, z), metres
  double radius_m = 0.3;
};

struct SceneSegment {  // a wall's centre line on the floor (x, z), metres
  Eigen::Vector2d from{0, 0}, to{0, 0};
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

  // The mannequin: limbs over the skeleton's joints (mannequin_body in figures.h) and its
  // standing height at body scale 1 (metres, for the level of detail). Without one every bone is
  // a capsule of 4 cm radius. Throws std::invalid_argument for a joint outside the skeleton.
  void setBody(const std::vector<Limb>& limbs, double height_m);
  int limbs() const { return static_cast<int>(limbs_.size()); }

  void setFigureMode(FigureMode mode);
  FigureMode figureMode() const { return mode_; }
  // Level of detail by the height a figure's standing height projects to: mannequins of fewer
  // pixels than lodPixels are drawn as lines (0: never; default 12), of fewer than
  // finePixels with coarse capsules (6 sides, no rings in the caps; default 90), the others
  // with fine ones (8 sides, 2 rings in each cap).
  void setLodPixels(double pixels) { lod_pixels_ = std::max(0.0, pixels); }
  double lodPixels() const { return lod_pixels_; }
  void setFinePixels(double pixels) { fine_pixels_ = std::max(0.0, pixels); }
  double finePixels() const { return fine_pixels_; }
  // At most this many mannequins a frame, the largest on screen (the rest lines): a crowd of
  // thousands costs a bounded number of triangles. Default 250 (0: no limit).
  void setMaxMannequins(int n) { max_mannequins_ = std::max(0, n); }
  int maxMannequins() const { return max_mannequins_; }
  // Figures drawn as mannequins in the last frame (the others as lines), and of those with the
  // fine capsules.
  int mannequinsDrawn() const { return static_cast<int>(layers_[0].slots.size() + layers_[1].slots.size()); }
  int fineMannequinsDrawn() const { return static_cast<int>(layers_[0].slots.size()); }
  // Triangles of all mannequins in the last frame.
  long long bodyTriangles() const;

  // Joint positions of every avatar, avatar-major (avatars * joints), metres, Y up; one colour
  // per avatar. `stance`: per avatar the joint of its stance foot, marked on the floor (-1 or
  // empty: none); `scales`: per avatar its body scale, which scales the limbs' radii (empty: 1).
  // Sizes must match setSkeleton (std::invalid_argument otherwise).
  void setFigures(const std::vector<Eigen::Vector3f>& positions, const std::vector<Rgb>& colours,
                  const std::vector<int>& stance = {}, const std::vector<float>& scales = {});

  // What was drawn for an avatar in the last frame: the vertices of its mannequin (all limbs, or
  // one limb; empty when it is drawn as lines), its shadow and its stance mark.
  std::vector<Eigen::Vector3f> bodyVertices(int avatar) const;
  std::vector<Eigen::Vector3f> limbVertices(int avatar, int limb) const;
  GroundMark shadow(int avatar) const;
  GroundMark stanceMark(int avatar) const;

  void setGoals(const std::vector<Eigen::Vector2d>& goals);
  void setObstacles(const std::vector<SceneCircle>& obstacles);
  // Walls: a shaded block kWallHeightM high and kWallThicknessM thick along every segment.
  static constexpr double kWallHeightM = 1.0, kWallThicknessM = 0.12;
  void setWalls(const std::vector<SceneSegment>& walls);
  const std::vector<SceneSegment>& walls() const { return walls_; }

  // A line of text in the view's top left corner (video overlays: time, scenario, the followed
  // avatar's styles and mu), dark on a light box, sized to the window's height; empty hides it.
  void setCaption(const std::string& text);
  const std::string& caption() const { return caption_; }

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
  // What the framing keeps in view: the whole crowd (-1, the default) or one avatar close up (a
  // follow camera: that avatar's body fills 90 % of the narrower view angle; the floor still
  // grows under everyone). An index out of range frames the crowd.
  void setFramedAvatar(int avatar) { framed_ = avatar; }
  int framedAvatar() const { return framed_ >= 0 && framed_ < avatars_ ? framed_ : -1; }
  // The framing camera turns about the vertical through its focal point at this rate (degrees
  // per second of updateView's time, positive anticlockwise seen from above; 0: it keeps its
  // direction).
  void setOrbit(double deg_per_s) { orbit_deg_s_ = deg_per_s; }
  double orbit() const { return orbit_deg_s_; }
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
  void rebuildLines();
  void rebuildBodies(int layer);
  void updateBodies(const std::vector<Eigen::Vector3f>& positions, const std::vector<Rgb>& colours,
                    const std::vector<float>& scales);
  void updateGround(const std::vector<Eigen::Vector3f>& positions, const std::vector<Rgb>& colours,
                    const std::vector<int>& stance, const std::vector<float>& scales);
  double projectedPixels(const Eigen::Vector3f& root, float scale) const;
  GroundMark groundMark(int avatar, int first, int count) const;
  void updateTrails();

  vtkRenderer* renderer_;
  std::vector<int> parents_;
  int avatars_ = 0;
  int selected_ = -1;
  int followed_ = -1;
  Eigen::Vector3f last_followed_{0, 0, 0};
  std::vector<Eigen::Vector3f> roots_;
  std::vector<float> root_scales_;  // each avatar's body scale, as setFigures had it
  std::string caption_;

  std::vector<Limb> limbs_;
  double body_height_m_ = 1.7;
  FigureMode mode_ = FigureMode::mannequin;
  double lod_pixels_ = 12, fine_pixels_ = 90;
  int max_mannequins_ = 250;
  // The fine and the coarse mannequins: each a mesh of its own capsule's resolution.
  struct BodyLayer {
    CapsuleMesh capsule;
    std::vector<int> slots;  // the avatar drawn by each mannequin of the mesh
    int mesh_slots = -1;     // mannequins the mesh's triangles are laid out for
  };
  BodyLayer layers_[2] = {{CapsuleMesh(8, 2), {}, -1}, {CapsuleMesh(6, 0), {}, -1}};
  std::vector<char> as_lines_;  // per avatar: drawn as lines in the last frame
  bool lines_dirty_ = true;     // the line cells need rebuilding (the mode changed)

  struct Pipeline;  // the VTK data, mappers and actors of the figures, floor, markers, trails
  std::unique_ptr<Pipeline> vtk_;

  std::vector<Eigen::Vector2d> goals_;
  std::vector<SceneCircle> obstacles_;
  std::vector<SceneSegment> walls_;

  bool framing_ = true;
  int framed_ = -1;
  double orbit_deg_s_ = 0;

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
