// evaluate_forces() of the kinematic attitude, over lanes
// (batch.hpp): the induced flows (eq. 5, wake.cpp), the four plate forces
// (eq. 1 to 3 and 7, aerodynamics.cpp), their sum and (for the dynamic
// attitude, batch_dynamic.hpp) their moment, in the operations and order of
// dragonfly.cpp's wing_forces<kMoments>. Each lane has its own
// force fits: a fit is evaluated when some lane uses it and selected per
// lane; the tables (the swept angle over the blend, dickinson1999) are
// gathered lane by lane.
#pragma once

#include "aerodynamics.hpp"
#include "batch_pose.hpp"

namespace dragonfly {
namespace lanes {

// WingModel::half_range of pair p at each lane's gait.
template <class T>
T half_range(const LaneModels& m, int p, const T& gait, std::size_t l) {
    constexpr std::size_t n = Lane<T>::width;
    const T x = pick(gait > T(0.0), pick(gait < T(1.0), gait, T(1.0)), T(0.0)) * T(kBlendSamples - 1);
    alignas(64) double xs[n], a[n], b[n], at[n];
    put(xs, x);
    for (std::size_t k = 0; k < n; ++k) {
        const int i = xs[k] >= kBlendSamples - 1 ? kBlendSamples - 2 : static_cast<int>(xs[k]);
        a[k] = m.half_range[p][i][l + k];
        b[k] = m.half_range[p][i + 1][l + k];
        at[k] = i;
    }
    const T lo = load<T>(a), hi = load<T>(b);
    return lo + (hi - lo) * (x - load<T>(at));
}

// induced_velocity() (wake.cpp), times the induced power factor.
template <class T>
T induced(const T& thrust, const T& axial_speed, const T& rho, const T& disc_area, const T& factor) {
    const auto flows = (thrust > T(0.0)) && (disc_area > T(0.0));
    const T half_v = T(0.5) * std_max(axial_speed, T(0.0));
    const T v = -half_v + root(thrust / (T(2.0) * rho * disc_area) + half_v * half_v);
    return factor * pick(flows, v, T(0.0));
}

template <class T>
struct CoefficientsL {
    T lift, drag;
};

// dickinson_table()(t) of aerodynamics.cpp.
template <class T>
CoefficientsL<T> dickinson(const T& t, const DickinsonCubics& table) {
    constexpr std::size_t n = Lane<T>::width;
    const T x = (t + T(1.0)) * T(0.5 * table.intervals);
    alignas(64) double xs[n], at[n], l[4][n], d[4][n];
    put(xs, x);
    for (std::size_t k = 0; k < n; ++k) {
        const double xk = xs[k];
        const int i = xk >= 0.0 ? (xk < table.intervals ? static_cast<int>(xk) : table.intervals - 1) : 0;
        at[k] = i;
        for (int j = 0; j < 4; ++j) l[j][k] = table.lift[i][j], d[j][k] = table.drag[i][j];
    }
    const T u = x - load<T>(at);
    return {load<T>(l[0]) + u * (load<T>(l[1]) + u * (load<T>(l[2]) + u * load<T>(l[3]))),
            load<T>(d[0]) + u * (load<T>(d[1]) + u * (load<T>(d[2]) + u * load<T>(d[3])))};
}

// azuma1985(fast::asin(s, c)): the piecewise-linear curves, their ifs as
// selects from the last case to the first.
template <class T>
CoefficientsL<T> azuma(const T& s, const T& c) {
    const T a = asin_lanes(s, c) / T(kDegree);
    T lift = T(-0.03) * a - T(2.6);
    lift = pick(a > T(-50.0), T(-1.1), lift);
    lift = pick(a > T(-20.0), T(-1.1) + (a + T(20.0)) * T(2.9 / 45.0), lift);
    lift = pick(a > T(25.0), T(1.8), lift);
    lift = pick(a > T(50.0), T(-0.045) * a + T(4.05), lift);
    T drag = T(-0.04) * a - T(0.8);
    drag = pick(a >= T(-25.0), T(0.2), drag);
    drag = pick(a > T(10.0), T(0.04) * a - T(0.2), drag);
    return {lift, drag};
}

// force_coefficients(fit, s, c) for the fit each lane's `code` names,
// computing only the fits some lane of `use` names.
template <class T>
CoefficientsL<T> coefficients(const T& code, const typename Lane<T>::Mask& use, const T& s, const T& c,
                              const DickinsonCubics& table) {
    CoefficientsL<T> out{T(0.0), T(0.0)};
    const auto is_wang = code == T(static_cast<double>(ForceFit::Wang2004));
    const auto is_azuma = code == T(static_cast<double>(ForceFit::Azuma1985));
    const auto is_dickinson = !(is_wang || is_azuma);
    if (Lane<T>::any(use && is_dickinson)) out = dickinson(s / (T(1.0) + c), table);
    if (Lane<T>::any(use && is_wang)) {
        const CoefficientsL<T> w{T(2.4) * s * c, T(0.4) + T(2.0) * s * s};
        out = {pick(is_wang, w.lift, out.lift), pick(is_wang, w.drag, out.drag)};
    }
    if (Lane<T>::any(use && is_azuma)) {
        const CoefficientsL<T> z = azuma(s, c);
        out = {pick(is_azuma, z.lift, out.lift), pick(is_azuma, z.drag, out.drag)};
    }
    return out;
}

template <class T>
struct PlateL {
    V3<T> force;
    T sin_alpha;
};

// plate_force() with BlendedFit{fit_a, fit_b, w} (aerodynamics.cpp).
template <class T>
PlateL<T> plate(const T& fit_a, const T& fit_b, const T& w, const V3<T>& air, const V3<T>& normal, const T& area,
                const T& rho, const DickinsonCubics& table) {
    const T speed2 = dot(air, air);
    const auto moving = speed2 > T(1e-24);
    const T inverse_speed = T(1.0) / root(speed2);
    const V3<T> along = air * inverse_speed;
    const T s = clamp_lane(dot(along, normal), -1.0, 1.0);
    const T cos_alpha = root(std_max(T(0.0), T(1.0) - s * s));
    const T primary = pick(w < T(1.0), fit_a, fit_b);
    const auto blended = (w > T(0.0)) && (w < T(1.0)) && !(fit_a == fit_b);  // (AVX's != is ordered)
    const auto all = moving || !moving;
    CoefficientsL<T> c = coefficients(primary, all, s, cos_alpha, table);
    if (Lane<T>::any(blended && moving)) {
        const CoefficientsL<T> h = coefficients(fit_b, blended, s, cos_alpha, table);
        c.lift = pick(blended, c.lift + (h.lift - c.lift) * w, c.lift);
        c.drag = pick(blended, c.drag + (h.drag - c.drag) * w, c.drag);
    }
    const T q = T(0.5) * rho * speed2 * area;
    V3<T> force = (q * c.drag) * along;
    const V3<T> lifted = force + (q * c.lift / cos_alpha) * (normal - s * along);
    force = select3(cos_alpha > T(1e-9), lifted, force);
    const T zero(0.0);
    return {select3(moving, force, V3<T>{zero, zero, zero}), pick(moving, s, zero)};
}

// WindField::velocity (or, `steady`, WindField::steady) at each lane's
// point (world frame), lane by lane out of line (batch.cpp): the local
// winds are scalar code of the baseline build.
void wind_velocities(const WindField& wind, bool steady, const double* x, const double* y, const double* z,
                     double time, double* u, double* v, double* w, std::size_t n);

template <class T>
V3<T> wind_lane_by_lane(const WindField& wind, bool steady, const V3<T>& p, double time) {
    constexpr std::size_t n = Lane<T>::width;
    alignas(64) double in[3][n], out[3][n];
    put(in[0], p.x);
    put(in[1], p.y);
    put(in[2], p.z);
    wind_velocities(wind, steady, in[0], in[1], in[2], time, out[0], out[1], out[2], n);
    return {load<T>(out[0]), load<T>(out[1]), load<T>(out[2])};
}

// WindField::velocity: the gusts' modes (the same for every lane) summed
// over the lanes in its order, on the steady air (the mean, or the local
// winds lane by lane).
template <class T>
V3<T> wind_at(const WindField& wind, const V3<T>& p, double time) {
    if (!wind.gusty()) return wind_lane_by_lane(wind, false, p, time);
    const std::vector<WindField::Mode>& modes = wind.modes();
    T sum[3] = {T(0.0), T(0.0), T(0.0)};
    for (int c = 0; c < 3; ++c) {
        const WindField::Mode* m = &modes[static_cast<std::size_t>(c) * kGustModes];
        for (int k = 0; k < kGustModes; ++k) {
            const V3<T> wavevector{T(m[k].wavevector.x), T(m[k].wavevector.y), T(m[k].wavevector.z)};
            sum[c] += sin_cos(dot(wavevector, p) - T(m[k].frequency * time) + T(m[k].phase)).cos;
        }
    }
    const Vec3& mean = wind.mean();
    const V3<T> base = wind.has_sources() ? wind_lane_by_lane(wind, true, p, time)
                                          : V3<T>{T(mean.x), T(mean.y), T(mean.z)};
    const T amplitude(wind.gust_amplitude());
    return base + V3<T>{amplitude * sum[0], amplitude * sum[1], amplitude * sum[2]};
}

// What wing_forces<kMoments> (dragonfly.cpp) does for a lane group at l,
// the body frame `to_world` turned to the world, moving at `velocity`
// (body frame) and turning at `omega`, the wings at `pose`: the induced
// flows, the four plate forces into `out`; returns their sum and (kMoments)
// their moment about the centre of mass, each acting at its wing's centre
// of pressure.
template <bool kMoments, class T>
void wing_forces(const LaneModels& m, const LaneStates& st, const M3<T>& to_world, const V3<T>& velocity,
                 const V3<T>& omega, const DriveL<T>& drive, const PoseL<T> (&pose)[kWingCount],
                 const WindField* wind, double time, const DickinsonCubics& table, std::size_t l, LaneForces& out,
                 V3<T>& total, V3<T>& moment) {
    // The wind of wing_forces(): in the body frame at each wing's P, and the
    // disc's axial speed through the air at the centre. Still air skips it:
    // the same arithmetic as before.
    const bool windy = wind && !wind->still();
    constexpr std::size_t L = kBatchLanes;
    V3<T> through_air = velocity, wind_body[kWingCount];
    const T zero(0.0);
    V3<T> centre_wind{zero, zero, zero};
    if (windy) {
        const V3<T> position = load3<T>(&st.position[0][l], L);
        centre_wind = wind_at(*wind, position, time);
        through_air = velocity - transpose_times(to_world, centre_wind);
        for (int w = 0; w < kWingCount; ++w) {
            if (wind->uniform()) {
                const Vec3& mean = wind->mean();
                wind_body[w] = transpose_times(to_world, V3<T>{T(mean.x), T(mean.y), T(mean.z)});
            } else {
                const V3<T> at = position + times(to_world, pose[w].point);
                wind_body[w] = transpose_times(to_world, wind_at(*wind, at, time));
            }
        }
    }
    put3(&out.wind[0][l], L, centre_wind);
    const T rho = load<T>(&m.rho[l]), factor = load<T>(&m.induced_power_factor[l]);
    T flow[kWingCount];
    for (int p = 0; p < 2; ++p) {
        // Both wings of a pair have the same span and swept angle: one
        // disc area serves both (the same bits as computing it twice).
        const T span = load<T>(&m.span[p][l]);
        const T disc_area = drive.amplitude * half_range<T>(m, p, drive.gait, l) * span * span;
        for (int w = 2 * p; w < 2 * p + 2; ++w)
            flow[w] = induced(load<T>(&st.filtered_thrust[w][l]), dot(through_air, pose[w].stroke_normal), rho,
                              disc_area, factor);
    }
    const T fit_a = load<T>(&m.fit[kForwardGait][l]), fit_b = load<T>(&m.fit[kHoverGait][l]);
    const T cfh = load<T>(&m.cfh[l]);
    total = V3<T>{zero, zero, zero};
    moment = V3<T>{zero, zero, zero};
    for (int w = 0; w < kWingCount; ++w) {
        const PoseL<T>& ps = pose[w];
        V3<T> air = -((velocity + ps.point_velocity) + cross(omega, ps.point)) - flow[w] * ps.stroke_normal;
        if (windy) air = air + wind_body[w];
        if (w >= 2) air = air - (cfh * flow[w - 2]) * pose[w - 2].stroke_normal;
        const PlateL<T> f = plate(fit_a, fit_b, drive.gait, air, ps.normal, load<T>(&m.area[w / 2][l]), rho, table);
        put3(&out.wing_force[w][0][l], L, f.force);
        put(&out.sin_alpha[w][l], f.sin_alpha);
        put(&out.thrust[w][l], dot(ps.stroke_normal, f.force));
        put(&out.induced[w][l], flow[w]);
        total = total + f.force;
        if (kMoments) {
            // centre_of_pressure_share() (dragonfly.cpp): Dickinson, Lehmann & Sane 1999.
            const T s = magnitude(f.sin_alpha);
            const T alpha = asin_lanes(s, root(std_max(zero, T(1.0) - s * s)));
            const T share = T(0.82) * alpha / T(kPi) + T(0.05);
            const V3<T> centre = ps.point + (share * load<T>(&m.chord[w / 2][l])) * ps.chord;
            moment = moment + cross(centre, f.force);
        }
    }
}

// A lane group's body frame turned to the world, and its velocity in the
// body frame (both kernels' start: dragonfly.cpp's to_world, velocity).
template <class T>
struct BodyFrameL {
    M3<T> to_world;
    V3<T> velocity;
};

template <class T>
BodyFrameL<T> body_frame(const LaneStates& st, std::size_t l) {
    const M3<T> to_world = mat3_cast(load<T>(&st.attitude[0][l]), load<T>(&st.attitude[1][l]),
                                     load<T>(&st.attitude[2][l]), load<T>(&st.attitude[3][l]));
    return {to_world, transpose_times(to_world, load3<T>(&st.velocity[0][l], kBatchLanes))};
}

// The kernel: every lane group of the batch.
template <class T>
void batch_forces(const LaneModels& m, const LaneStates& st, LaneForces& out, const WindField* wind, double time) {
    constexpr std::size_t W = Lane<T>::width, L = kBatchLanes;
    const DickinsonCubics table = dickinson_cubics();
    for (std::size_t l = 0; l < L; l += W) {
        const BodyFrameL<T> frame = body_frame<T>(st, l);
        const M3<T>& to_world = frame.to_world;
        const V3<T>& velocity = frame.velocity;
        const V3<T> omega = load3<T>(&st.angular_velocity[0][l], L);
        const DriveL<T> drive = load_drive<T>(st, l);
        PoseL<T> pose[kWingCount];
        for (int p = 0; p < 2; ++p) {
            const PoseL<T>& left = pose[2 * p] = left_pose<T>(m, p, drive, l);
            PoseL<T>& right = pose[2 * p + 1];  // (its angles, the left's, are not read)
            right.chord = flip_y(left.chord);
            right.normal = flip_y(left.normal);
            right.stroke_normal = flip_y(left.stroke_normal);
            right.point = flip_y(left.point);
            right.point_velocity = flip_y(left.point_velocity);
            put(&out.angles[p][0][l], left.stroke_plane);
            put(&out.angles[p][1][l], left.flap);
            put(&out.angles[p][2][l], left.feather);
        }
        V3<T> total, unused;
        wing_forces<false>(m, st, to_world, velocity, omega, drive, pose, wind, time, table, l, out, total, unused);
        put3(&out.aerodynamic[0][l], L, times(to_world, total));
    }
}

}  // namespace lanes
}  // namespace dragonfly
