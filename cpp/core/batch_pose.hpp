// wing_pose() over lanes (batch.hpp): a wing of a pair, each lane with its
// own model and drive (and, in the dynamic attitude, each wing its own
// asymmetry). The arithmetic of wing_kinematics.cpp's pose_of and
// fourier_series.hpp, operation for operation; its branches on the gait
// (g <= 0, g >= 1, the blend moving) are selects.
#pragma once

#include "batch.hpp"
#include "lane_math.hpp"

namespace dragonfly {
namespace lanes {

template <class T>
struct SeriesL {
    T mean, c[kMaxHarmonics], s[kMaxHarmonics];
};

template <class T>
struct SeriesValueL {
    T oscillation, derivative;
};

// FourierSeries::evaluate.
template <class T>
SeriesValueL<T> evaluate(const SeriesL<T>& f, const T& cos_tau, const T& sin_tau) {
    T cn = cos_tau, sn = sin_tau;
    T value(0.0), derivative(0.0);
    for (int n = 0; n < kMaxHarmonics; ++n) {
        value += f.c[n] * cn - f.s[n] * sn;
        derivative -= T(static_cast<double>(n + 1)) * (f.c[n] * sn + f.s[n] * cn);
        const T c_next = cn * cos_tau - sn * sin_tau;
        sn = sn * cos_tau + cn * sin_tau;
        cn = c_next;
    }
    return {value, derivative};
}

// A lane group's series of pair p, angle a (0 flap, 1 feather), gait g.
template <class T>
SeriesL<T> series(const LaneModels& m, int p, int a, int g, std::size_t l) {
    SeriesL<T> f;
    f.mean = load<T>(&m.mean[p][a][g][l]);
    for (int n = 0; n < kMaxHarmonics; ++n) {
        f.c[n] = load<T>(&m.c[p][a][g][n][l]);
        f.s[n] = load<T>(&m.s[p][a][g][n][l]);
    }
    return f;
}

// blend() of wing_kinematics.cpp: the forward gait's series at g <= 0, the
// hover gait's at g >= 1, FourierSeries::lerp between (and for NaN).
template <class T>
SeriesL<T> blend(const SeriesL<T>& fwd, const SeriesL<T>& hov, const T& g) {
    const auto forward = g <= T(0.0), hover = g >= T(1.0);
    auto one = [&](const T& a, const T& b) { return pick(forward, a, pick(hover, b, a + (b - a) * g)); };
    SeriesL<T> out;
    out.mean = one(fwd.mean, hov.mean);
    for (int n = 0; n < kMaxHarmonics; ++n) {
        out.c[n] = one(fwd.c[n], hov.c[n]);
        out.s[n] = one(fwd.s[n], hov.s[n]);
    }
    return out;
}

template <class T>
struct PoseL {
    T stroke_plane, flap, feather;  // WingAngles
    V3<T> span, chord, normal, stroke_normal, point, point_velocity;
};

// What the pose reads of each lane's state: the drive and its rates.
template <class T>
struct DriveL {
    T beat_phase, frequency, amplitude, stroke_plane, gait;
    T rate_amplitude, rate_stroke_plane, rate_gait;
};

template <class T>
DriveL<T> load_drive(const LaneStates& s, std::size_t l) {
    return {load<T>(&s.beat_phase[l]),        load<T>(&s.frequency[l]),         load<T>(&s.amplitude[l]),
            load<T>(&s.stroke_plane[l]),      load<T>(&s.gait[l]),              load<T>(&s.rate_amplitude[l]),
            load<T>(&s.rate_stroke_plane[l]), load<T>(&s.rate_gait[l])};
}

// A wing's WingAsymmetry over lanes.
template <class T>
struct AsymmetryL {
    T amplitude, flap_mean, stroke_plane, feather_mean;
};

template <class T>
AsymmetryL<T> load_asymmetry(const double (&a)[4][kBatchLanes], std::size_t l) {
    return {load<T>(&a[0][l]), load<T>(&a[1][l]), load<T>(&a[2][l]), load<T>(&a[3][l])};
}

// pose_of<kAsymmetric> (wing_kinematics.cpp) for a wing of pair p on side
// `side` (+1 left, -1 right) rooted at `root`: without the asymmetry
// exactly the symmetric wing's arithmetic, with it each wing's own.
template <bool kAsymmetric, class T>
PoseL<T> pose_of(const LaneModels& m, int p, const T& side, const V3<T>& root, const DriveL<T>& d,
                 const AsymmetryL<T>& asym, const AsymmetryL<T>& asym_rate, std::size_t l) {
    const T g = d.gait;
    const SeriesL<T> flap_f = series<T>(m, p, 0, kForwardGait, l), flap_h = series<T>(m, p, 0, kHoverGait, l);
    const SeriesL<T> flap = blend(flap_f, flap_h, g);
    const SeriesL<T> feather = blend(series<T>(m, p, 1, kForwardGait, l), series<T>(m, p, 1, kHoverGait, l), g);
    const T po_f = load<T>(&m.phase_offset[p][kForwardGait][l]), po_h = load<T>(&m.phase_offset[p][kHoverGait][l]);
    const T so_f = load<T>(&m.stroke_plane_offset[p][kForwardGait][l]);
    const T so_h = load<T>(&m.stroke_plane_offset[p][kHoverGait][l]);
    const T phase_offset = po_f + (po_h - po_f) * g;
    const T stroke_plane_offset = so_f + (so_h - so_f) * g;

    const T tau = d.beat_phase + phase_offset;
    const SinCosL<T> beat = sin_cos(tau);
    const SeriesValueL<T> fl = evaluate(flap, beat.cos, beat.sin);
    const SeriesValueL<T> fe = evaluate(feather, beat.cos, beat.sin);
    // The wing's own amplitude factor and its rate.
    const T amplitude = kAsymmetric ? d.amplitude * (T(1.0) + asym.amplitude) : d.amplitude;
    const T amplitude_rate = kAsymmetric
                                 ? d.rate_amplitude * (T(1.0) + asym.amplitude) + d.amplitude * asym_rate.amplitude
                                 : d.rate_amplitude;

    PoseL<T> pose;
    pose.stroke_plane = d.stroke_plane + stroke_plane_offset;
    pose.flap = flap.mean + amplitude * fl.oscillation;
    pose.feather = feather.mean + amplitude * fe.oscillation;
    if (kAsymmetric) {
        pose.stroke_plane = pose.stroke_plane + asym.stroke_plane;
        pose.flap = pose.flap + asym.flap_mean;
        pose.feather = pose.feather + asym.feather_mean;
    }
    T phase_rate = T(kTwoPi) * d.frequency;
    T flap_rate = fl.oscillation * amplitude_rate;
    T stroke_plane_rate = d.rate_stroke_plane;
    if (kAsymmetric) {
        flap_rate = flap_rate + asym_rate.flap_mean;
        stroke_plane_rate = stroke_plane_rate + asym_rate.stroke_plane;
    }
    // !(a == b), not a != b: AVX's != is ordered (false for NaN), C++'s is not.
    const auto moving = !(d.rate_gait == T(0.0));
    if (Lane<T>::any(moving)) {
        const T phase_moving = phase_rate + d.rate_gait * (po_h - po_f);
        const T stroke_moving = stroke_plane_rate + d.rate_gait * (so_h - so_f);
        const SeriesValueL<T> fwd = evaluate(flap_f, beat.cos, beat.sin);
        const SeriesValueL<T> hov = evaluate(flap_h, beat.cos, beat.sin);
        const T forward = flap_f.mean + amplitude * fwd.oscillation;
        const T hover = flap_h.mean + amplitude * hov.oscillation;
        const T flap_moving = flap_rate + d.rate_gait * (hover - forward);
        phase_rate = pick(moving, phase_moving, phase_rate);
        stroke_plane_rate = pick(moving, stroke_moving, stroke_plane_rate);
        flap_rate = pick(moving, flap_moving, flap_rate);
    }
    flap_rate += amplitude * fl.derivative * phase_rate;

    const SinCosL<T> sb_ = sin_cos(pose.stroke_plane), sp_ = sin_cos(pose.flap), st_ = sin_cos(pose.feather);
    const T cb = sb_.cos, sb = sb_.sin, cp = sp_.cos, sp = sp_.sin, ct = st_.cos, st = st_.sin;
    const T zero(0.0);
    const V3<T> n_s{sb, zero, cb};
    const V3<T> u_s{-cb, zero, sb};
    const V3<T> y_s{zero, side, zero};
    const V3<T> t_up = -sp * y_s + cp * u_s;
    pose.span = cp * y_s + sp * u_s;
    pose.stroke_normal = n_s;
    pose.chord = ct * t_up - st * n_s;
    pose.normal = st * t_up + ct * n_s;
    const T radius = load<T>(&m.point_radius[p][l]);
    pose.point = root + radius * pose.span;
    pose.point_velocity = radius * (flap_rate * t_up + stroke_plane_rate * sp * n_s);
    return pose;
}

// The left wing of pair p, symmetric (pose_of<false>).
template <class T>
PoseL<T> left_pose(const LaneModels& m, int p, const DriveL<T>& d, std::size_t l) {
    const T zero(0.0);
    const AsymmetryL<T> none{zero, zero, zero, zero};
    return pose_of<false>(m, p, T(1.0), load3<T>(&m.root[p][0][l], kBatchLanes), d, none, none, l);
}

// mirrored(): the right wing, every y negated.
template <class T>
V3<T> flip_y(const V3<T>& v) {
    return {v.x, -v.y, v.z};
}

}  // namespace lanes
}  // namespace dragonfly
