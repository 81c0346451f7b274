#pragma once
// Walls are geometry plus a motion law (style G6): they report the contact geometry with a
// sphere and the wall velocity at a point; the contact law is the particles' own.
// Geometries: infinite plane (one-sided), finite rectangular plate (two-sided, with its edges),
// inner surface of a cylinder (container), thin conical shell (funnel); beyond its axial extent a
// cylinder or cone is touched at its rim circle (the bottom of a lifted tube, a funnel outlet).
// Motions: fixed, constant velocity, sinusoidal vibration, servo (holds a target normal stress on
// the bed), plus an optional rotation about an axis (constant or oscillating, for the rheometer
// plate).
#include <optional>
#include <string>
#include <variant>

#include "dem/core/types.h"

namespace dem {

struct PlaneGeometry {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  ///< unit, pointing into the particle side
};
struct RectangleGeometry {
  Vec3 centre = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  Vec3 axis_u = Vec3::UnitX();  ///< in-plane axis (unit, normal to `normal`)
  real half_u = 1, half_v = 1;  ///< half side lengths along axis_u and normal x axis_u [m]
};
struct CylinderGeometry {  ///< particles inside; beyond the axial extent, the rim edges
  Vec3 point = Vec3::Zero();   ///< a point on the axis
  Vec3 axis = Vec3::UnitZ();   ///< unit axis
  real radius = 1;             ///< [m]
  real axial_min = -1e30, axial_max = 1e30;  ///< extent along the axis from `point` [m]
  bool rim = true;  ///< touched at the rim circles beyond the extent (false: the shell just ends)
};
struct ConeGeometry {  ///< a thin conical shell (a funnel: axis points to the wide end); grains touch it from either side
  Vec3 apex = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  real half_angle = 0.5;               ///< [rad]
  real axial_min = 0, axial_max = 1;   ///< extent along the axis from the apex [m]
  bool rim = true;  ///< touched at the outlet and top rims beyond the extent (false: the shell just ends)
};
using WallGeometry = std::variant<PlaneGeometry, RectangleGeometry, CylinderGeometry, ConeGeometry>;

struct WallMotion {
  enum class Kind { fixed, constant_velocity, sinusoidal, servo };
  Kind kind = Kind::fixed;
  Vec3 velocity = Vec3::Zero();   ///< constant_velocity [m/s]
  Vec3 axis = Vec3::UnitZ();      ///< sinusoidal and servo direction (unit)
  real amplitude = 0;             ///< sinusoidal amplitude [m]
  real frequency = 0;             ///< sinusoidal frequency [Hz]
  real phase = 0;                 ///< sinusoidal phase [rad]
  // Servo: v = clamp(gain (sigma_target - sigma), +-max_speed) along `axis` (which points into
  // the bed), sigma = (force from the particles on the wall, against `axis`) / area.
  real target_stress = 0;  ///< [Pa]
  real servo_gain = 0;     ///< [m/(s Pa)]
  real max_speed = 0.1;    ///< [m/s]
  real area = 1;           ///< loaded area [m^2]
  // Optional integral action (PI servo): v = clamp(gain e + I, +-max_speed) with
  // dI/dt = gain e / servo_integral_time, I clamped to +-max_speed (anti-windup). A pure
  // proportional servo (servo_integral_time = 0) leaves a steady error on a bed that keeps
  // compacting (rearrangement, creep): the integral supplies the creep speed. See
  // docs/dem-numerics.md (servo) and dem/walls/servo.h for the gain of a granular bed.
  real servo_integral_time = 0;  ///< tau_i [s]; 0: proportional only
  real servo_integral = 0;       ///< state: the integral term I [m/s] (reset by a new motion)
  // Reset of the integral when the error turns against it (e I < 0, a Clegg-type integrator).
  // true (the default): the speed stored while a loose bed compacts does not drive the plunger
  // past the target once the bed jams (the windup overshoot). false: a plain PI; use it where
  // the stress ripples about the target (a periodic load such as the DSR plate's oscillation):
  // the reset would clear the integral every half period and leave nearly the proportional
  // servo's steady error on a bed that creeps.
  bool servo_reset_integral_on_overshoot = true;
  // Rotation about rotation_axis through rotation_centre: angle(t) = rotation_rate t +
  // rotation_amplitude sin(2 pi rotation_frequency t).
  Vec3 rotation_axis = Vec3::UnitZ();
  Vec3 rotation_centre = Vec3::Zero();
  real rotation_rate = 0;        ///< [rad/s]
  real rotation_amplitude = 0;   ///< [rad]
  real rotation_frequency = 0;   ///< [Hz]
};

struct WallContact {
  Vec3 normal;  ///< from the wall to the sphere centre (unit)
  real overlap; ///< [m], > 0
  Vec3 point;   ///< contact point on the wall surface
};

class Wall {
 public:
  Wall(std::string name, WallGeometry geometry, std::uint16_t material, WallMotion motion = {});

  /// Contact with a sphere of centre x and radius r (nullopt if none) at the current pose.
  /// `margin` > 0 widens the test (neighbour candidates): overlap > -margin counts.
  std::optional<WallContact> contact(const Vec3& x, real r, real margin = 0) const;
  /// Velocity of the wall material at a point (translation + rotation).
  Vec3 velocity_at(const Vec3& point) const;
  const Vec3& angular_velocity() const { return angular_velocity_; }

  /// Moves the wall to time t + dt (servo uses the force accumulated in the last step).
  void advance(real time, real dt);
  /// Sets the state directly (restart).
  void set_state(const Vec3& displacement, real angle, const Vec3& velocity, real time);

  const std::string& name() const { return name_; }
  std::uint16_t material() const { return material_; }
  const WallMotion& motion() const { return motion_; }
  WallMotion& motion() { return motion_; }
  const WallGeometry& reference_geometry() const { return reference_; }
  const WallGeometry& geometry() const { return current_; }
  const Vec3& displacement() const { return displacement_; }
  real angle() const { return angle_; }
  const Vec3& velocity() const { return velocity_; }

  // Force and torque (about rotation_centre + displacement) exerted by the particles on the
  // wall, accumulated over one force evaluation.
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  /// Normal stress on the wall along the servo/vibration axis [Pa] (force . (-axis) / area).
  real normal_stress() const;
  /// Reference point for the torque (moves with the wall).
  Vec3 torque_centre() const { return motion_.rotation_centre + displacement_; }

 private:
  void update_pose();
  std::string name_;
  WallGeometry reference_, current_;
  std::uint16_t material_;
  WallMotion motion_;
  Vec3 displacement_ = Vec3::Zero();
  Vec3 velocity_ = Vec3::Zero();
  real angle_ = 0;
  Vec3 angular_velocity_ = Vec3::Zero();
};

/// Validates the geometry (unit normals, positive sizes) and throws InputError naming the wall.
void validate_wall(const Wall& wall);

}  // namespace dem
