#include "trim.hpp"

#include <cmath>

#include "batch.hpp"

namespace dragonfly {

namespace {

constexpr int kSamples = 64;     // per beat, as settle_wake
constexpr int kIterations = 12;  // Newton steps: the trim converges in a handful
constexpr double kTolerance = 1e-6;  // weights
static_assert(kSamples % kBatchLanes == 0, "a beat's samples fill whole batches");

// The state held (the dynamic attitude: turning at its own angular
// velocity) at kSamples phases over its beat: use(i, aerodynamic force,
// moment), both world frame, in the order of i. In the dynamic attitude
// they go eight at once through the model's batch kernel where it has one
// and batches (the same bits as one by one, batch.hpp): the pitch retrim's
// probes every beat were a third of a dynamic step's work.
template <class Use>
void over_the_beat(const DragonflyModel& model, const DragonflyState& state, const WindField* wind, Use&& use) {
    DragonflyState probe = state;
    probe.tethered = true;
    const BatchForcesKernel kernel = model.attitude == AttitudeModel::Dynamic && model.kernels && batchable(model)
                                         ? model.kernels->dynamic_forces
                                         : nullptr;
    if (!kernel) {
        ForceEvaluation eval;
        for (int i = 0; i < kSamples; ++i) {
            probe.drive.beat_phase = state.drive.beat_phase + kTwoPi * i / kSamples;
            evaluate_forces(model, probe, eval, wind);
            use(i, eval.aerodynamic, eval.moment);
        }
        return;
    }
    LaneModels lanes;
    for (int l = 0; l < kBatchLanes; ++l) fill_lane_model(lanes, l, model);
    LaneStates in;
    LaneForces out;
    for (int first = 0; first < kSamples; first += kBatchLanes) {
        for (int l = 0; l < kBatchLanes; ++l) {
            probe.drive.beat_phase = state.drive.beat_phase + kTwoPi * (first + l) / kSamples;
            pack_lane(in, l, probe);
            pack_dynamic_lane(in, l, probe);
        }
        kernel(lanes, in, out, wind, 0.0);
        for (int l = 0; l < kBatchLanes; ++l)
            use(first + l, Vec3(out.aerodynamic[0][l], out.aerodynamic[1][l], out.aerodynamic[2][l]),
                Vec3(out.moment[0][l], out.moment[1][l], out.moment[2][l]));
    }
}

// The mean force over one beat with the state's wake as it is.
Vec3 settled_mean_force(const DragonflyModel& model, const DragonflyState& state, const WindField* wind) {
    Vec3 sum(0.0);
    over_the_beat(model, state, wind, [&](int, const Vec3& force, const Vec3&) { sum += force; });
    return sum / double(kSamples);
}

// (fore-aft along the heading, vertical) mean force in weights.
struct Balance {
    double ahead, up;
};

Balance balance(const DragonflyModel& model, DragonflyState& state, double stroke_plane, double frequency,
                double amplitude, const WindField* wind) {
    state.drive.stroke_plane = stroke_plane;
    state.drive.frequency = frequency;
    state.drive.amplitude = amplitude;
    settle_wake(model, state, wind);  // from the last balance's wake: a few passes
    const Vec3 f = settled_mean_force(model, state, wind);
    const Vec3 x = body_x(state.body.attitude);
    const double h = std::sqrt(x.x * x.x + x.y * x.y);
    const Vec3 heading = h > 1e-9 ? Vec3(x.x / h, x.y / h, 0.0) : Vec3(1.0, 0.0, 0.0);
    const double weight = model.params.mass * model.params.gravity;
    return {glm::dot(f, heading) / weight, f.z / weight - 1.0};
}

}  // namespace

BeatMean beat_mean(const DragonflyModel& model, const DragonflyState& state) {
    BeatMean sum{Vec3(0.0), Vec3(0.0)};
    const Mat3 to_body = glm::transpose(glm::mat3_cast(state.body.attitude));
    over_the_beat(model, state, nullptr, [&](int, const Vec3& force, const Vec3& moment) {
        sum.force += force;
        sum.moment += to_body * moment;
    });
    return {sum.force / double(kSamples), sum.moment / double(kSamples)};
}

Vec3 beat_mean_force(const DragonflyModel& model, const DragonflyState& state) {
    DragonflyState probe = state;
    probe.controls.reset();
    for (double& t : probe.filtered_thrust) t = 0.0;
    settle_wake(model, probe);
    return settled_mean_force(model, probe, nullptr);
}

Trim find_trim(const DragonflyModel& model, const DragonflyState& state, const WindField* wind) {
    const Parameters& p = model.params;
    // Unknowns: the stroke plane and the "power", the amplitude at the
    // initial frequency, then the frequency at the amplitude's bound.
    double sp = state.drive.stroke_plane, power = state.drive.amplitude;
    const double f0 = state.drive.frequency;
    auto drive = [&](double q, double& frequency, double& amplitude) {
        if (q > 1.0) {
            amplitude = 1.0;
            frequency = clamp(f0 * std::sqrt(q), p.frequency_min, p.frequency_max);  // force ~ f^2
        } else if (q < p.amplitude_min) {
            amplitude = p.amplitude_min;
            frequency = clamp(f0 * std::sqrt(q / p.amplitude_min), p.frequency_min, p.frequency_max);
        } else {
            amplitude = q;
            frequency = f0;
        }
    };
    DragonflyState probe = state;  // its wake carried from balance to balance
    probe.controls.reset();
    for (double& t : probe.filtered_thrust) t = 0.0;
    auto residual = [&](double s, double q) {
        double f, a;
        drive(q, f, a);
        return balance(model, probe, s, f, a, wind);
    };
    Balance r = residual(sp, power);
    const double lo = radians(p.stroke_plane_min_deg), hi = radians(p.stroke_plane_max_deg);
    for (int it = 0; it < kIterations && std::fmax(std::fabs(r.ahead), std::fabs(r.up)) > kTolerance; ++it) {
        const double ds = radians(0.5), dq = 0.01;
        const Balance rs = residual(sp + ds, power), rq = residual(sp, power + dq);
        const double a = (rs.ahead - r.ahead) / ds, b = (rq.ahead - r.ahead) / dq;
        const double c = (rs.up - r.up) / ds, d = (rq.up - r.up) / dq;
        const double det = a * d - b * c;
        if (!(std::fabs(det) > 1e-12)) break;
        sp = clamp(sp - (d * r.ahead - b * r.up) / det, lo, hi);
        power = clamp(power - (a * r.up - c * r.ahead) / det, 0.05, 4.0);
        r = residual(sp, power);
    }
    Trim t;
    t.stroke_plane = sp;
    drive(power, t.frequency, t.amplitude);
    t.residual = std::fmax(std::fabs(r.ahead), std::fabs(r.up));
    return t;
}

}  // namespace dragonfly
