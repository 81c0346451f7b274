#include "dem/walls/wall.h"

#include <algorithm>
#include <cmath>

#include "dem/core/error.h"

namespace dem {

namespace {
template <class... Ts>
struct overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
overloaded(Ts...) -> overloaded<Ts...>;

std::optional<WallContact> plane_contact(const PlaneGeometry& g, const Vec3& x, real r,
                                         real margin) {
  const real s = (x - g.point).dot(g.normal);
  const real overlap = r - s;
  if (overlap <= -margin) return std::nullopt;
  return WallContact{g.normal, overlap, x - s * g.normal};
}

std::optional<WallContact> rectangle_contact(const RectangleGeometry& g, const Vec3& x, real r,
                                             real margin) {
  const Vec3 axis_v = g.normal.cross(g.axis_u);
  const Vec3 d = x - g.centre;
  const real u = std::clamp(d.dot(g.axis_u), -g.half_u, g.half_u);
  const real v = std::clamp(d.dot(axis_v), -g.half_v, g.half_v);
  const Vec3 closest = g.centre + u * g.axis_u + v * axis_v;
  const Vec3 w = x - closest;
  const real distance = w.norm();
  const real overlap = r - distance;
  if (overlap <= -margin) return std::nullopt;
  const Vec3 n = distance > 1e-14 * r ? Vec3(w / distance)
                                      : Vec3(d.dot(g.normal) >= 0 ? g.normal : -g.normal);
  return WallContact{n, overlap, closest};
}

// Beyond the extent of a tube or a funnel, a sphere can still touch its rim: the circle
// `centre` + `radius` e (e the unit radial direction of the sphere centre `x`, any radial
// direction when x is on the axis, where every rim point is as far). The nearest point of a
// circle to x is the rim point in x's meridian plane, and the overlap r - |x - that point| is a
// function of x alone, so the edge force is conservative and joins the surface's continuously
// where x crosses the end plane. (Without it a grain leaning on a lifted cylinder or sitting on
// a funnel outlet loses its support at once when its centre passes the end.)
std::optional<WallContact> rim_contact(const Vec3& centre, const Vec3& axis, const Vec3& radial,
                                       real radius, const Vec3& x, real r, real margin) {
  const real rho = radial.norm();
  const Vec3 e = rho > 1e-14 * radius ? Vec3(radial / rho) : Vec3(axis.unitOrthogonal());
  const Vec3 rim = centre + radius * e;
  const Vec3 w = x - rim;
  const real distance = w.norm();
  const real overlap = r - distance;
  if (overlap <= -margin || distance < 1e-14 * radius) return std::nullopt;
  return WallContact{w / distance, overlap, rim};
}

std::optional<WallContact> cylinder_contact(const CylinderGeometry& g, const Vec3& x, real r,
                                            real margin) {
  const Vec3 d = x - g.point;
  const real a = d.dot(g.axis);
  const Vec3 radial = d - a * g.axis;
  if (a < g.axial_min || a > g.axial_max) {
    if (!g.rim) return std::nullopt;
    const real end = a < g.axial_min ? g.axial_min : g.axial_max;
    return rim_contact(g.point + end * g.axis, g.axis, radial, g.radius, x, r, margin);
  }
  const real rho = radial.norm();
  const real overlap = rho + r - g.radius;
  if (overlap <= -margin || rho < 1e-14 * g.radius) return std::nullopt;
  const Vec3 outward = radial / rho;
  return WallContact{-outward, overlap, g.point + a * g.axis + g.radius * outward};
}

std::optional<WallContact> cone_contact(const ConeGeometry& g, const Vec3& x, real r,
                                        real margin) {
  const Vec3 d = x - g.apex;
  const real s = d.dot(g.axis);
  const Vec3 radial = d - s * g.axis;
  const real rho = radial.norm();
  const Vec3 e = rho > 1e-14 ? Vec3(radial / rho) : Vec3(g.axis.unitOrthogonal());
  const real c = std::cos(g.half_angle), sn = std::sin(g.half_angle);
  // (s, rho) half-plane: the cone wall is the line through the apex with direction (c, sn).
  const real distance = rho * c - s * sn;  // > 0 beyond the wall
  const real along = s * c + rho * sn;     // foot point, distance from the apex
  if (along < g.axial_min / c || along > g.axial_max / c) {
    // Beyond an end of the shell, the outlet or the top rim is the nearest point.
    if (!g.rim) return std::nullopt;
    const real end = along < g.axial_min / c ? g.axial_min : g.axial_max;
    return rim_contact(g.apex + end * g.axis, g.axis, radial, end * sn / c, x, r, margin);
  }
  // A funnel is a thin shell: a grain touches it from the inside or, once outside (fallen past
  // the outlet, thrown sideways), from the outside, and is pushed away from the shell either way.
  // (Treating it as solid outwards would shoot an outside grain back in through the wall.)
  const real overlap = r - std::abs(distance);
  if (overlap <= -margin) return std::nullopt;
  const Vec3 inward = sn * g.axis - c * e;
  return WallContact{distance <= 0 ? inward : Vec3(-inward), overlap,
                     g.apex + along * (c * g.axis + sn * e)};
}

void check_unit(const std::string& wall, const char* what, const Vec3& v) {
  if (!v.allFinite() || std::abs(v.norm() - 1) > 1e-9)
    throw InputError(cat("wall '", wall, "': ", what, " must be a unit vector (|v| = ", v.norm(),
                         ")"));
}
}  // namespace

Wall::Wall(std::string name, WallGeometry geometry, std::uint16_t material, WallMotion motion)
    : name_(std::move(name)),
      reference_(geometry),
      current_(geometry),
      material_(material),
      motion_(motion) {
  advance(0, 0);  // pose and velocity at t = 0
}

std::optional<WallContact> Wall::contact(const Vec3& x, real r, real margin) const {
  return std::visit(overloaded{
                        [&](const PlaneGeometry& g) { return plane_contact(g, x, r, margin); },
                        [&](const RectangleGeometry& g) { return rectangle_contact(g, x, r, margin); },
                        [&](const CylinderGeometry& g) { return cylinder_contact(g, x, r, margin); },
                        [&](const ConeGeometry& g) { return cone_contact(g, x, r, margin); },
                    },
                    current_);
}

Vec3 Wall::velocity_at(const Vec3& point) const {
  return velocity_ + angular_velocity_.cross(point - torque_centre());
}

real Wall::normal_stress() const { return -force.dot(motion_.axis) / motion_.area; }

void Wall::advance(real time, real dt) {
  const real t = time + dt;
  const WallMotion& m = motion_;
  switch (m.kind) {
    case WallMotion::Kind::fixed:
      velocity_ = Vec3::Zero();
      break;
    case WallMotion::Kind::constant_velocity:
      velocity_ = m.velocity;
      displacement_ = m.velocity * t;
      break;
    case WallMotion::Kind::sinusoidal: {
      const real w = 2 * pi * m.frequency;
      displacement_ = m.amplitude * std::sin(w * t + m.phase) * m.axis;
      velocity_ = m.amplitude * w * std::cos(w * t + m.phase) * m.axis;
      break;
    }
    case WallMotion::Kind::servo: {
      const real error = m.target_stress - normal_stress();
      real integral = m.servo_integral;
      if (m.servo_integral_time > 0) {
        // Reset (a Clegg-type integrator, unless switched off): the integral restarts from zero
        // when the error turns against it, so the speed stored while a loose bed was compacting
        // does not drive the plunger past the target once the bed jams (the windup overshoot).
        if (m.servo_reset_integral_on_overshoot && error * integral < 0) integral = 0;
        integral = std::clamp(integral + m.servo_gain * error * dt / m.servo_integral_time,
                              -m.max_speed, m.max_speed);
        motion_.servo_integral = integral;
      }
      const real speed = std::clamp(m.servo_gain * error + integral, -m.max_speed, m.max_speed);
      velocity_ = speed * m.axis;
      displacement_ += velocity_ * dt;
      break;
    }
  }
  const real w = 2 * pi * m.rotation_frequency;
  angle_ = m.rotation_rate * t + m.rotation_amplitude * std::sin(w * t);
  angular_velocity_ = (m.rotation_rate + m.rotation_amplitude * w * std::cos(w * t)) *
                      m.rotation_axis;
  update_pose();
}

void Wall::set_state(const Vec3& displacement, real angle, const Vec3& velocity, real time) {
  const real integral = motion_.servo_integral;
  advance(0, time);  // angular state and analytic motions at `time`
  motion_.servo_integral = integral;  // (the servo's integral is not advanced by the restart)
  displacement_ = displacement;
  velocity_ = velocity;
  angle_ = angle;
  update_pose();
}

void Wall::update_pose() {
  const Eigen::AngleAxisd rot(angle_, motion_.rotation_axis);
  const Vec3 c = motion_.rotation_centre;
  auto move = [&](const Vec3& p) { return Vec3(c + rot * (p - c) + displacement_); };
  current_ = std::visit(
      overloaded{
          [&](const PlaneGeometry& g) -> WallGeometry {
            return PlaneGeometry{move(g.point), rot * g.normal};
          },
          [&](const RectangleGeometry& g) -> WallGeometry {
            return RectangleGeometry{move(g.centre), rot * g.normal, rot * g.axis_u, g.half_u,
                                     g.half_v};
          },
          [&](const CylinderGeometry& g) -> WallGeometry {
            return CylinderGeometry{move(g.point), rot * g.axis, g.radius, g.axial_min,
                                    g.axial_max, g.rim};
          },
          [&](const ConeGeometry& g) -> WallGeometry {
            return ConeGeometry{move(g.apex), rot * g.axis, g.half_angle, g.axial_min,
                                g.axial_max, g.rim};
          },
      },
      reference_);
}

void validate_wall(const Wall& wall) {
  const std::string& n = wall.name();
  std::visit(overloaded{
                 [&](const PlaneGeometry& g) { check_unit(n, "normal", g.normal); },
                 [&](const RectangleGeometry& g) {
                   check_unit(n, "normal", g.normal);
                   check_unit(n, "axis_u", g.axis_u);
                   if (std::abs(g.normal.dot(g.axis_u)) > 1e-9)
                     throw InputError(cat("wall '", n, "': axis_u must be normal to the normal"));
                   if (!(g.half_u > 0 && g.half_v > 0))
                     throw InputError(cat("wall '", n, "': plate sides must be > 0"));
                 },
                 [&](const CylinderGeometry& g) {
                   check_unit(n, "axis", g.axis);
                   if (!(g.radius > 0))
                     throw InputError(cat("wall '", n, "': radius = ", g.radius, " must be > 0"));
                   if (!(g.axial_max > g.axial_min))
                     throw InputError(cat("wall '", n, "': empty axial extent"));
                 },
                 [&](const ConeGeometry& g) {
                   check_unit(n, "axis", g.axis);
                   if (!(g.half_angle > 0 && g.half_angle < 0.5 * pi))
                     throw InputError(cat("wall '", n, "': half_angle = ", g.half_angle,
                                          " rad must be in (0, pi/2)"));
                   if (!(g.axial_max > g.axial_min && g.axial_min >= 0))
                     throw InputError(cat("wall '", n, "': axial extent must satisfy 0 <= min < max"));
                 },
             },
             wall.reference_geometry());
  const WallMotion& m = wall.motion();
  if (m.kind == WallMotion::Kind::sinusoidal || m.kind == WallMotion::Kind::servo)
    check_unit(n, "motion axis", m.axis);
  if (m.kind == WallMotion::Kind::servo && !(m.area > 0))
    throw InputError(cat("wall '", n, "': servo area must be > 0"));
  if (m.rotation_rate != 0 || m.rotation_amplitude != 0) check_unit(n, "rotation axis", m.rotation_axis);
}

}  // namespace dem
