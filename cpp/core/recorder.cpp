#include "recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene.hpp"

namespace dragonfly {

namespace {

template <typename Real>
void allocate(std::size_t values, std::vector<Real>& position, std::vector<Real>& velocity,
              std::vector<Real>& quaternion, std::vector<Real>& force, std::vector<Real>& wing_angles,
              std::vector<Real>& frequency, std::vector<Real>& amplitude, std::vector<Real>& beat_phase,
              std::vector<Real>& gait) {
    position.assign(values * 3, Real(0));
    velocity.assign(values * 3, Real(0));
    quaternion.assign(values * 4, Real(0));
    force.assign(values * 3, Real(0));
    wing_angles.assign(values * kWingCount * 3, Real(0));
    frequency.assign(values, Real(0));
    amplitude.assign(values, Real(0));
    beat_phase.assign(values, Real(0));
    gait.assign(values, Real(0));
}

}  // namespace

Recorder::Recorder(std::size_t n, double duration, double fps, double dt, Precision precision)
    : tracks_(n), dt_(dt) {
    rec_.dragonflies = n;
    rec_.precision = precision;
    rec_.samples = sample_count(duration, fps);
    rec_.time.resize(rec_.samples);
    for (std::size_t k = 0; k < rec_.samples; ++k) rec_.time[k] = k / fps;
    const std::size_t values = n * rec_.samples;
    if (precision == Precision::Float32) {
        SampleArrays<float>& a = rec_.single;
        allocate(values, a.position, a.velocity, a.quaternion, a.force, a.wing_angles, a.frequency, a.amplitude,
                 a.beat_phase, a.gait);
    } else {
        allocate(values, rec_.position, rec_.velocity, rec_.quaternion, rec_.force, rec_.wing_angles, rec_.frequency,
                 rec_.amplitude, rec_.beat_phase, rec_.gait);
    }
    rec_.state.assign(values, 0);
    // The last step's time must reach the last sample.
    steps_ = static_cast<long>(std::ceil(rec_.time.back() / dt - 1e-9));
}

Recorder::Snapshot Recorder::take(const DragonflyState& s, const ForceEvaluation& f, FlightMode mode) {
    Snapshot out;
    out.position = s.body.position;
    out.velocity = s.body.velocity;
    out.force = f.aerodynamic;
    out.attitude = s.body.attitude;
    for (int w = 0; w < kWingCount; ++w) out.angles[w] = f.angles[w];
    out.frequency = s.drive.frequency;
    out.amplitude = s.drive.amplitude;
    out.beat_phase = s.drive.beats * kTwoPi + s.drive.beat_phase;
    out.gait = s.drive.gait;
    out.mode = mode;
    return out;
}

bool Recorder::falls_by(const Track& track, double t) const {
    return track.next_sample < rec_.samples && rec_.time[track.next_sample] <= t + 1e-9 * dt_;
}

// A sample falls in (t_{step-1}, t_step], or in the next step's interval
// (which needs this step as its `previous`): most steps at a frame rate well
// below the step rate have neither, and take nothing.
bool Recorder::wants(const Track& track, long step) const {
    return falls_by(track, step * dt_) || falls_by(track, (step + 1) * dt_);
}

// wants() is false up to the step before the next sample's and true from
// there on: the scan starts a few steps below where t/dt puts that step (so
// never above it, whatever the rounding) and finds it by wants() itself.
long Recorder::next_wanted(std::size_t i, long step) const {
    const Track& track = tracks_[i];
    if (track.next_sample >= rec_.samples) return std::numeric_limits<long>::max();
    long s = std::max(step, static_cast<long>(std::floor(rec_.time[track.next_sample] / dt_)) - 3);
    while (!wants(track, s)) ++s;
    return s;
}

void Recorder::observe(std::size_t i, long step, const DragonflyState& state, const ForceEvaluation& forces,
                       FlightMode mode) {
    Track& track = tracks_[i];
    if (!wants(track, step)) return;
    const double t_now = step * dt_;
    const Snapshot now = take(state, forces, mode);
    // Every sample that falls in (t_{step-1}, t_step].
    while (falls_by(track, t_now)) {
        const double t_k = rec_.time[track.next_sample];
        double w = step == 0 ? 1.0 : (t_k - (t_now - dt_)) / dt_;
        if (w > 1.0 - 1e-9) w = 1.0;
        write(i, track.next_sample, step == 0 ? now : track.previous, now, w);
        ++track.next_sample;
    }
    track.previous = now;
}

void Recorder::write(std::size_t i, std::size_t k, const Snapshot& a, const Snapshot& b, double w) {
    Recording& rec = rec_;
    const std::size_t at = i * rec.samples + k;
    if (rec.precision == Precision::Float32) {
        SampleArrays<float>& s = rec.single;
        float* scalars[4] = {&s.frequency[at], &s.amplitude[at], &s.beat_phase[at], &s.gait[at]};
        write_into(&s.position[at * 3], &s.velocity[at * 3], &s.force[at * 3], &s.quaternion[at * 4],
                   &s.wing_angles[at * kWingCount * 3], scalars, a, b, w);
    } else {
        double* scalars[4] = {&rec.frequency[at], &rec.amplitude[at], &rec.beat_phase[at], &rec.gait[at]};
        write_into(&rec.position[at * 3], &rec.velocity[at * 3], &rec.force[at * 3], &rec.quaternion[at * 4],
                   &rec.wing_angles[at * kWingCount * 3], scalars, a, b, w);
    }
    rec.state[at] = static_cast<std::int8_t>(w < 1.0 ? a.mode : b.mode);
}

// One sample, interpolated in double and stored as Real (a float is
// rounded from the same double the Float64 recording stores).
template <typename Real>
void Recorder::write_into(Real* position, Real* velocity, Real* force, Real* quaternion, Real* wing_angles,
                          Real* scalars[4], const Snapshot& a, const Snapshot& b, double w) {
    auto lerp = [w](double x, double y) { return x + (y - x) * w; };
    for (int c = 0; c < 3; ++c) {
        position[c] = static_cast<Real>(lerp(a.position[c], b.position[c]));
        velocity[c] = static_cast<Real>(lerp(a.velocity[c], b.velocity[c]));
        force[c] = static_cast<Real>(lerp(a.force[c], b.force[c]));
    }
    Quat qb = b.attitude;
    if (glm::dot(a.attitude, qb) < 0.0) qb = -qb;
    const Quat q = glm::normalize(Quat(lerp(a.attitude.w, qb.w), lerp(a.attitude.x, qb.x),
                                       lerp(a.attitude.y, qb.y), lerp(a.attitude.z, qb.z)));
    quaternion[0] = static_cast<Real>(q.w);
    quaternion[1] = static_cast<Real>(q.x);
    quaternion[2] = static_cast<Real>(q.y);
    quaternion[3] = static_cast<Real>(q.z);
    for (int wing = 0; wing < kWingCount; ++wing) {
        Real* out = &wing_angles[wing * 3];
        out[0] = static_cast<Real>(lerp(a.angles[wing].stroke_plane, b.angles[wing].stroke_plane));
        out[1] = static_cast<Real>(lerp(a.angles[wing].flap, b.angles[wing].flap));
        out[2] = static_cast<Real>(lerp(a.angles[wing].feather, b.angles[wing].feather));
    }
    *scalars[0] = static_cast<Real>(lerp(a.frequency, b.frequency));
    *scalars[1] = static_cast<Real>(lerp(a.amplitude, b.amplitude));
    *scalars[2] = static_cast<Real>(lerp(a.beat_phase, b.beat_phase));
    *scalars[3] = static_cast<Real>(lerp(a.gait, b.gait));
}

}  // namespace dragonfly
