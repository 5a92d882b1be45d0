// advance() of the kinematic attitude over lanes (batch.hpp), in place: the
// body integrates (body.cpp: eq. 14, 15, the attitude at its angular
// velocity without a pilot), the wake filter follows (wake.hpp), the beat
// phase advances, and the controls move the drive and turn the attitude
// angles (turn_kinematic), the angular velocity following them. Every
// branch of dragonfly.cpp's advance() is a select on the lane's own flags;
// the quaternion arithmetic is GLM's (glm/detail/type_quat.inl,
// ext/quaternion_geometric.inl).
#pragma once

#include "batch.hpp"
#include "lane_math.hpp"

namespace dragonfly {
namespace lanes {

// fmod(s, 2 pi) of the lanes whose s lies outside [-2 pi, 2 pi): libm, as
// math.hpp's wrap_angle takes it (out of line: lane_math.hpp's far_sincos).
void far_wrap(double* s, std::size_t n);

template <class T>
struct QuatL {
    T w, x, y, z;
};

// p * q (glm's qua::operator*=).
template <class T>
QuatL<T> product(const QuatL<T>& p, const QuatL<T>& q) {
    return {p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z, p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
            p.w * q.y + p.y * q.w + p.z * q.x - p.x * q.z, p.w * q.z + p.z * q.w + p.x * q.y - p.y * q.x};
}

// axis_angle() of math.hpp.
template <class T>
QuatL<T> axis_angle(const V3<T>& axis, const T& angle) {
    const SinCosL<T> h = sin_cos(T(0.5) * angle);
    return {h.cos, axis.x * h.sin, axis.y * h.sin, axis.z * h.sin};
}

// glm::normalize of a quaternion: length (w w + x x) + (y y + z z).
template <class T>
QuatL<T> normalized(const QuatL<T>& q) {
    const T len = root((q.w * q.w + q.x * q.x) + (q.y * q.y + q.z * q.z));
    const T one_over = T(1.0) / len;
    const auto degenerate = len <= T(0.0);
    const T zero(0.0);
    return {pick(degenerate, T(1.0), q.w * one_over), pick(degenerate, zero, q.x * one_over),
            pick(degenerate, zero, q.y * one_over), pick(degenerate, zero, q.z * one_over)};
}

// wrap_angle() of math.hpp.
template <class T>
T wrap(const T& a) {
    T s = a + T(kPi);
    const auto far = !(s >= T(-kTwoPi) && s < T(kTwoPi));
    if (Lane<T>::any(far)) {
        alignas(64) double ss[Lane<T>::width];
        put(ss, s);
        far_wrap(ss, Lane<T>::width);
        s = load<T>(ss);
    }
    s = pick(s < T(0.0), s + T(kTwoPi), s);
    return s - T(kPi);
}

template <class T>
void batch_advance(const LaneModels& m, LaneStates& st, const LaneForces& f, double step) {
    constexpr std::size_t W = Lane<T>::width, L = kBatchLanes;
    const T dt(step), zero(0.0);
    for (std::size_t l = 0; l < L; l += W) {
        // !(a == b), not a != b: AVX's != is ordered (false for NaN), C++'s is not.
        const auto moves = !(load<T>(&st.moves[l]) == zero);
        const auto controlled = !(load<T>(&st.controlled[l]) == zero);
        // integrate_translation (body.cpp).
        const T mass = load<T>(&m.mass[l]), gravity = load<T>(&m.gravity[l]);
        const V3<T> force = load3<T>(&f.aerodynamic[0][l], L);
        const V3<T> acceleration = V3<T>{force.x / mass, force.y / mass, force.z / mass} + V3<T>{zero, zero, -gravity};
        const V3<T> v0 = load3<T>(&st.velocity[0][l], L), p0 = load3<T>(&st.position[0][l], L);
        const V3<T> v1 = v0 + acceleration * dt;
        const V3<T> p1 = p0 + (T(0.5) * (v0 + v1)) * dt;
        put3(&st.velocity[0][l], L, select3(moves, v1, v0));
        put3(&st.position[0][l], L, select3(moves, p1, p0));

        // integrate_attitude (body.cpp) without controls: q <- normalize(q
        // exp(omega dt / 2)) when omega is not zero.
        const QuatL<T> q0{load<T>(&st.attitude[0][l]), load<T>(&st.attitude[1][l]), load<T>(&st.attitude[2][l]),
                          load<T>(&st.attitude[3][l])};
        QuatL<T> q = q0;
        const V3<T> w = load3<T>(&st.angular_velocity[0][l], L);
        const T rate = root(dot(w, w));
        const auto turns = moves && !controlled && rate > zero;
        if (Lane<T>::any(turns)) {
            const QuatL<T> turned =
                normalized(product(q0, axis_angle(V3<T>{w.x / rate, w.y / rate, w.z / rate}, rate * dt)));
            q = {pick(turns, turned.w, q.w), pick(turns, turned.x, q.x), pick(turns, turned.y, q.y),
                 pick(turns, turned.z, q.z)};
        }

        // The wake filter (filter_thrust) and the beat phase.
        const T blend = load<T>(&m.thrust_blend[l]);
        for (int k = 0; k < kWingCount; ++k) {
            const T filtered = load<T>(&st.filtered_thrust[k][l]);
            put(&st.filtered_thrust[k][l], filtered + (load<T>(&f.thrust[k][l]) - filtered) * blend);
        }
        const T frequency = load<T>(&st.frequency[l]);
        const T phase = load<T>(&st.beat_phase[l]) + T(kTwoPi) * frequency * dt;
        const auto wrapped = phase >= T(kTwoPi);
        put(&st.beat_phase[l], pick(wrapped, phase - T(kTwoPi), phase));
        put(&st.wrapped[l], pick(wrapped, T(1.0), zero));

        // The controls in force: the drive at their rates within its
        // bounds (eq. 17, 18, 21), and turn_kinematic (body.cpp).
        if (Lane<T>::any(controlled)) {
            auto bounded = [](const T& x, const T& lo, const T& hi) { return pick(x < lo, lo, pick(x > hi, hi, x)); };
            const T f1 = bounded(frequency + load<T>(&st.rate_frequency[l]) * dt, load<T>(&m.frequency_min[l]),
                                 load<T>(&m.frequency_max[l]));
            const T amplitude = load<T>(&st.amplitude[l]);
            const T a1 =
                bounded(amplitude + load<T>(&st.rate_amplitude[l]) * dt, load<T>(&st.amplitude_min[l]), T(1.0));
            const T stroke = load<T>(&st.stroke_plane[l]);
            const T s1 = stroke + load<T>(&st.rate_stroke_plane[l]) * dt;
            const T gait = load<T>(&st.gait[l]);
            const T g1 = bounded(gait + load<T>(&st.rate_gait[l]) * dt, zero, T(1.0));
            put(&st.frequency[l], pick(controlled, f1, frequency));
            put(&st.amplitude[l], pick(controlled, a1, amplitude));
            put(&st.stroke_plane[l], pick(controlled, s1, stroke));
            put(&st.gait[l], pick(controlled, g1, gait));

            const T heading = load<T>(&st.angles[0][l]), pitch = load<T>(&st.angles[1][l]);
            const T bank = load<T>(&st.angles[2][l]);
            const T pitch_limit = load<T>(&st.pitch_limit[l]), bank_limit = load<T>(&st.bank_limit[l]);
            const T h1 = wrap(heading + load<T>(&st.rate_attitude[0][l]) * dt);
            const T pt1 = bounded(pitch + load<T>(&st.rate_attitude[1][l]) * dt, -pitch_limit, pitch_limit);
            const T b1 = bounded(bank + load<T>(&st.rate_attitude[2][l]) * dt, -bank_limit, bank_limit);
            put(&st.angles[0][l], pick(controlled, h1, heading));
            put(&st.angles[1][l], pick(controlled, pt1, pitch));
            put(&st.angles[2][l], pick(controlled, b1, bank));
            // kinematic_angular_velocity (body.cpp) of the new angles, for the next step.
            {
                const SinCosL<T> sb = sin_cos(b1), sp = sin_cos(pt1);
                const T rh = load<T>(&st.rate_attitude[0][l]), rp = load<T>(&st.rate_attitude[1][l]);
                const T rb = load<T>(&st.rate_attitude[2][l]);
                const T hc = rh * sp.cos;
                const V3<T> turning{rb + rh * sp.sin, hc * sb.sin - rp * sb.cos, hc * sb.cos + rp * sb.sin};
                put3(&st.angular_velocity[0][l], L, select3(controlled, turning, w));
            }
            // attitude_from_angles: Rz(heading) Ry(-pitch) Rx(bank).
            const T one(1.0);
            const QuatL<T> turned = product(product(axis_angle(V3<T>{zero, zero, one}, h1),
                                                    axis_angle(V3<T>{zero, one, zero}, -pt1)),
                                            axis_angle(V3<T>{one, zero, zero}, b1));
            q = {pick(controlled, turned.w, q.w), pick(controlled, turned.x, q.x), pick(controlled, turned.y, q.y),
                 pick(controlled, turned.z, q.z)};
        }
        put(&st.attitude[0][l], q.w);
        put(&st.attitude[1][l], q.x);
        put(&st.attitude[2][l], q.y);
        put(&st.attitude[3][l], q.z);
    }
}

}  // namespace lanes
}  // namespace dragonfly
