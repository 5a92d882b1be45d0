#include "attitude_control.hpp"

#include <algorithm>
#include <cmath>

#include "attitude_trim.hpp"

namespace dragonfly {

void apply_asymmetry(WingAsymmetry (&out)[kWingCount], double roll, double pitch_flap, double yaw, double feather) {
    for (int w = 0; w < kWingCount; ++w) {
        const double side = (w % 2 == 0) ? 1.0 : -1.0;  // left +, right -
        out[w].amplitude = side * roll;
        out[w].flap_mean = pitch_flap;
        out[w].stroke_plane = side * yaw;
        out[w].feather_mean = side * feather;
    }
}

namespace {

// The four channels' limits: amplitude difference, flap shift (rad), stroke
// plane difference (rad), feathering difference (rad).
glm::dvec4 channel_limits(const Parameters& p) {
    return glm::dvec4(p.roll_amplitude_limit, radians(p.pitch_flap_limit_deg), radians(p.yaw_stroke_plane_limit_deg),
                      radians(p.roll_feather_limit_deg));
}

}  // namespace

void allocate(const Parameters& p, AttitudeAuthority& a) {
    // Normalized channels s = u / limit: moment = A diag(limit) s; the least
    // |s| for a moment is s = An^T (An An^T)^-1 M, An = A diag(limit).
    const glm::dvec4 limit = channel_limits(p);
    const Vec3 column[4] = {a.moment[0], a.moment[1], a.moment[2], a.feather};
    Mat3 gram(0.0);
    for (int c = 0; c < 4; ++c) gram += (limit[c] * limit[c]) * glm::outerProduct(column[c], column[c]);
    a.allocation = glm::dmat3x4(0.0);
    // A channel limited to nothing (a limit of 0) can leave a moment no
    // channel reaches: then the least squares of what can be reached
    // (the ridge's limit; An^T takes the unreachable part to nothing).
    const double trace = gram[0][0] + gram[1][1] + gram[2][2];
    if (!(trace > 0.0)) return;
    if (!(std::fabs(glm::determinant(gram)) > 1e-12 * trace * trace * trace)) gram += Mat3(1e-9 * trace);
    const Mat3 inverse = glm::inverse(gram);
    for (int c = 0; c < 4; ++c) {
        const Vec3 row = (limit[c] * limit[c]) * (glm::transpose(inverse) * column[c]);  // u_c = row . M
        for (int k = 0; k < 3; ++k) a.allocation[k][c] = row[k];
    }
}

Vec3 rotation_between(const Quat& from, const Quat& to) {
    Quat q = glm::conjugate(from) * to;
    if (q.w < 0.0) q = -q;  // the shorter way round
    const Vec3 v(q.x, q.y, q.z);
    const double s = glm::length(v);
    if (!(s > 1e-15)) return 2.0 * v;
    return (2.0 * std::atan2(s, q.w) / s) * v;
}

namespace {

// Adds this step to the meter; returns the beat means of the rate and the
// error (the instantaneous values until a whole beat is measured).
void measure(AttitudeMeter& m, const WingDrive& drive, const Vec3& rate, const Vec3& error, double dt, Vec3& mean_rate,
             Vec3& mean_error) {
    m.rate_integral += rate * dt;
    m.error_integral += error * dt;
    m.time += dt;
    const double phase = drive.beat_phase >= 0.0 ? drive.beat_phase : 0.0;  // (NaN: not into the cast)
    const int bin = static_cast<int>(phase / kTwoPi * AttitudeMeter::kBins) % AttitudeMeter::kBins;
    if (bin != m.bin) {
        m.bin = bin;
        m.rate_at[m.next] = m.rate_integral;
        m.error_at[m.next] = m.error_integral;
        m.time_at[m.next] = m.time;
        m.next = (m.next + 1) % AttitudeMeter::kBins;
        if (m.filled < AttitudeMeter::kBins) ++m.filled;
    }
    // The oldest point, a beat ago once the ring is full.
    const int oldest = m.filled < AttitudeMeter::kBins ? 0 : m.next;
    const double span = m.time - m.time_at[oldest];
    if (m.filled < AttitudeMeter::kBins || !(span > 0.0)) {
        mean_rate = rate;
        mean_error = error;
        return;
    }
    mean_rate = (m.rate_integral - m.rate_at[oldest]) / span;
    mean_error = (m.error_integral - m.error_at[oldest]) / span;
}

}  // namespace

void steer_attitude(const DragonflyModel& model, DragonflyState& state, const Controls& controls, bool gripping,
                    double dt, const Vec3& air) {
    const Parameters& p = model.params;
    const BodyState& body = state.body;
    WingAsymmetry next[kWingCount];
    if (gripping) {
        apply_asymmetry(next, 0.0, state.pitch_trim, 0.0);
        state.attitude_integral = Vec3(0.0);
    } else {
        if (state.drive.beats != state.trimmed_beat && state.authority.moment[1][1] != 0.0) {
            retrim_pitch(model, state, air);  // the feed-forward: the trim kept up with the flight
            state.trimmed_beat = state.drive.beats;
        }
        const Attitude& a = body.angles;
        const Quat reference = attitude_from_angles(a.heading, a.pitch, a.bank);
        const Vec3 error = rotation_between(body.attitude, reference);
        // The reference's rates, turned from its frame into the body's.
        const Vec3 reference_rate = (glm::conjugate(body.attitude) * reference) *
                                    kinematic_angular_velocity(a, controls.attitude);
        Vec3 rate, mean_error;
        measure(state.attitude_meter, state.drive, body.angular_velocity, error, dt, rate, mean_error);
        const double wn = p.attitude_bandwidth_share * kTwoPi * state.drive.frequency;
        const double zeta = p.attitude_damping;
        const Mat3& I = model.inertia.rest;
        const Mat3& D = state.authority.damping;
        Vec3 moment = -(D * reference_rate);  // what holds the reference's rates against the damping
        // ... and what cancels the sideslip's moment (the coned wings' dihedral
        // rolls the body away from the side the air comes from; it yaws it
        // too): the slip through the air, not over the ground.
        moment -= state.authority.sideslip * (glm::transpose(glm::mat3_cast(body.attitude)) * (body.velocity - air)).y;
        Vec3 integral = state.attitude_integral + error * dt;
        for (int a = 0; a < 3; ++a) {
            // PID on the beat-averaged body I dw/dt = M + D w: the closed loop's
            // characteristic polynomial is (s^2 + 2 zeta wn s + wn^2)(I s + B),
            // B = |D| + wn I (attitude_control.hpp): a pair at wn and a pole at
            // -(wn + |D| / I), however strong the passive damping |D| (rolling:
            // |D| / I is about 700 1/s, pitching and yawing 2 to 20).
            const double Ia = I[a][a], B = std::max(0.0, -D[a][a]) + wn * Ia;
            const double stiffness = 2.0 * zeta * wn * B + wn * wn * Ia;
            const double rate_gain = (1.0 + 2.0 * zeta) * wn * Ia;
            moment[a] += stiffness * mean_error[a] + rate_gain * (reference_rate[a] - rate[a]) +
                         wn * wn * B * integral[a];
        }
        // (amplitude, flap, stroke plane, feathering) asymmetries
        const glm::dvec4 u = state.authority.allocation * moment;
        const glm::dvec4 limit = channel_limits(p);
        const double flap = clamp(state.pitch_trim + u.y, -limit.y, limit.y);
        // The three left-right channels all turn roll and yaw (their authority's
        // cross terms): one at its limit scales all three, so that the moment
        // keeps its direction.
        double scale = 1.0;
        for (int c : {0, 2, 3})
            if (std::fabs(u[c]) > limit[c]) scale = std::min(scale, limit[c] / std::fabs(u[c]));
        // Anti-windup: a channel at its limit stops integrating.
        if (scale < 1.0) integral.x = state.attitude_integral.x, integral.z = state.attitude_integral.z;
        if (flap != state.pitch_trim + u.y) integral.y = state.attitude_integral.y;
        state.attitude_integral = integral;
        apply_asymmetry(next, scale * u.x, flap, scale * u.z, scale * u.w);
    }
    // The wings take up a new asymmetry over a share of the beat, not within
    // a step: a critically damped second-order lag of natural frequency
    // 2 pi f (settling in about a beat), so that each wing's asymmetry moves
    // with a continuous rate. The rate the wing pose used this step (state.
    // asymmetry_rate, which moved P and the wing's mass, dragonfly.cpp) is
    // exactly the one that carries the asymmetry to the next step, so the
    // wings' momentum and their motion agree (test_attitude.cpp, honest rotation).
    const double wa = kTwoPi * state.drive.frequency;
    auto follow = [&](double& value, double& rate, double target) {
        const double acceleration = wa * wa * (target - value) - 2.0 * wa * rate;
        value += rate * dt;
        rate += acceleration * dt;
    };
    for (int w = 0; w < kWingCount; ++w) {
        WingAsymmetry& a = state.asymmetry[w];
        WingAsymmetry& r = state.asymmetry_rate[w];
        follow(a.amplitude, r.amplitude, next[w].amplitude);
        follow(a.flap_mean, r.flap_mean, next[w].flap_mean);
        follow(a.stroke_plane, r.stroke_plane, next[w].stroke_plane);
        follow(a.feather_mean, r.feather_mean, next[w].feather_mean);
    }
}

}  // namespace dragonfly
