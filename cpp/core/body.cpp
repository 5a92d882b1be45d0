#include "body.hpp"

namespace dragonfly {

void integrate_translation(BodyState& body, const Vec3& aerodynamic_force, double mass, double gravity, double dt) {
    const Vec3 acceleration = aerodynamic_force / mass + Vec3(0.0, 0.0, -gravity);
    const Vec3 v0 = body.velocity;
    body.velocity = v0 + acceleration * dt;
    body.position += 0.5 * (v0 + body.velocity) * dt;
}

void integrate_attitude(BodyState& body, double dt) {
    const Vec3& w = body.angular_velocity;
    const double rate = glm::length(w);
    if (rate > 0.0) {
        body.attitude = glm::normalize(body.attitude * axis_angle(w / rate, rate * dt));
    }
}

Quat attitude_from_angles(double heading, double pitch, double bank) {
    return axis_angle(Vec3(0, 0, 1), heading) * axis_angle(Vec3(0, 1, 0), -pitch) *
           axis_angle(Vec3(1, 0, 0), bank);
}

Vec3 kinematic_angular_velocity(const Attitude& angles, const AttitudeRates& rates) {
    // The two rotations written out (Ry(-p)^T z = (sin p, 0, cos p), then
    // Rx(b)^T): one sine and cosine of each angle, where the quaternion
    // products took two half-angle pairs and two rotations each step.
    const fast::SinCos b = fast::sincos(angles.bank), p = fast::sincos(angles.pitch);
    const double h = rates.heading, hc = h * p.cos;
    return Vec3(rates.bank + h * p.sin, hc * b.sin - rates.pitch * b.cos, hc * b.cos + rates.pitch * b.sin);
}

void turn_reference(BodyState& body, const Controls& controls, double dt) {
    Attitude& a = body.angles;
    const AttitudeRates& rates = controls.attitude;
    a.heading = wrap_angle(a.heading + rates.heading * dt);
    a.pitch = clamp(a.pitch + rates.pitch * dt, -controls.pitch_limit, controls.pitch_limit);
    a.bank = clamp(a.bank + rates.bank * dt, -controls.bank_limit, controls.bank_limit);
}

void turn_kinematic(BodyState& body, const Controls& controls, double dt) {
    turn_reference(body, controls, dt);
    const Attitude& a = body.angles;
    body.attitude = attitude_from_angles(a.heading, a.pitch, a.bank);
}

Attitude angles_from_attitude(const Quat& q) {
    const Vec3 x = body_x(q);
    const Vec3 y = body_y(q);
    Attitude a;
    const double sz = clamp(x.z, -1.0, 1.0);
    a.pitch = fast::asin(sz, std::sqrt(1.0 - sz * sz));
    // Looking straight up or down, the heading is where the left wing's
    // perpendicular points.
    a.heading = (std::fabs(x.x) + std::fabs(x.y) > 1e-12) ? fast::atan2(x.y, x.x) : fast::atan2(-y.x, y.y);
    // Bank: rotation about the long axis, measured from "wings level"
    // (body y horizontal, body z up-ish).
    const fast::SinCos h = fast::sincos(a.heading);
    const Vec3 level_y(-h.sin, h.cos, 0.0);
    const Vec3 level_z = glm::cross(x, level_y);
    a.bank = fast::atan2(glm::dot(y, level_z), glm::dot(y, level_y));
    return a;
}

}  // namespace dragonfly
