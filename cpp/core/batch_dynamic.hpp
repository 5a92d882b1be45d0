// evaluate_forces() of the dynamic attitude over lanes (batch.hpp): each
// wing posed with its own asymmetry, the inertia of body and wings at this
// pose, the body's angular velocity from its angular momentum, the four
// plate forces and their moment about the centre of mass; the operations
// and order of dragonfly.cpp's evaluate_dynamic, inertia.cpp's
// point_inertia and GLM's 3x3 inverse (glm/detail/func_matrix.inl,
// compute_inverse<3, 3>, the same in Debian 12's GLM and sid's).
#pragma once

#include "batch_forces.hpp"

namespace dragonfly {
namespace lanes {

// A 3x3 matrix of lanes, [column][row] as GLM's.
template <class T>
struct Mat3L {
    T m[3][3];
};

// glm::inverse of a 3x3 matrix.
template <class T>
Mat3L<T> inverse(const Mat3L<T>& a) {
    const auto& m = a.m;
    const T one_over = T(1.0) / (m[0][0] * (m[1][1] * m[2][2] - m[2][1] * m[1][2]) -
                                 m[1][0] * (m[0][1] * m[2][2] - m[2][1] * m[0][2]) +
                                 m[2][0] * (m[0][1] * m[1][2] - m[1][1] * m[0][2]));
    Mat3L<T> out;
    out.m[0][0] = (m[1][1] * m[2][2] - m[2][1] * m[1][2]) * one_over;
    out.m[1][0] = -(m[1][0] * m[2][2] - m[2][0] * m[1][2]) * one_over;
    out.m[2][0] = (m[1][0] * m[2][1] - m[2][0] * m[1][1]) * one_over;
    out.m[0][1] = -(m[0][1] * m[2][2] - m[2][1] * m[0][2]) * one_over;
    out.m[1][1] = (m[0][0] * m[2][2] - m[2][0] * m[0][2]) * one_over;
    out.m[2][1] = -(m[0][0] * m[2][1] - m[2][0] * m[0][1]) * one_over;
    out.m[0][2] = (m[0][1] * m[1][2] - m[1][1] * m[0][2]) * one_over;
    out.m[1][2] = -(m[0][0] * m[1][2] - m[1][0] * m[0][2]) * one_over;
    out.m[2][2] = (m[0][0] * m[1][1] - m[1][0] * m[0][1]) * one_over;
    return out;
}

// m * v (GLM: the columns weighted by v's components, summed in order).
template <class T>
V3<T> times(const Mat3L<T>& a, const V3<T>& v) {
    const auto& m = a.m;
    return {(m[0][0] * v.x + m[1][0] * v.y) + m[2][0] * v.z, (m[0][1] * v.x + m[1][1] * v.y) + m[2][1] * v.z,
            (m[0][2] * v.x + m[1][2] * v.y) + m[2][2] * v.z};
}

// inertia += point_inertia(mass, r): Mat3(mass |r|^2) - mass outerProduct(r, r).
template <class T>
void add_point_inertia(Mat3L<T>& inertia, const T& mass, const V3<T>& r) {
    const T diagonal = mass * dot(r, r);
    const T c[3] = {r.x, r.y, r.z};
    const T zero(0.0);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            inertia.m[i][j] = inertia.m[i][j] + ((i == j ? diagonal : zero) - mass * (c[j] * c[i]));
}

template <class T>
void batch_dynamic_forces(const LaneModels& m, const LaneStates& st, LaneForces& out, const WindField* wind,
                          double time) {
    constexpr std::size_t W = Lane<T>::width, L = kBatchLanes;
    const DickinsonCubics table = dickinson_cubics();
    for (std::size_t l = 0; l < L; l += W) {
        const BodyFrameL<T> frame = body_frame<T>(st, l);
        const M3<T>& to_world = frame.to_world;
        const V3<T>& velocity = frame.velocity;
        const DriveL<T> drive = load_drive<T>(st, l);
        PoseL<T> pose[kWingCount];
        for (int w = 0; w < kWingCount; ++w) {
            const int p = w / 2;
            const bool left = w % 2 == 0;  // the right wing: the left's model mirrored (batchable())
            const V3<T> root = load3<T>(&m.root[p][0][l], L);
            pose[w] = pose_of<true>(m, p, T(left ? 1.0 : -1.0), left ? root : flip_y(root), drive,
                                    load_asymmetry<T>(st.asymmetry[w], l), load_asymmetry<T>(st.asymmetry_rate[w], l),
                                    l);
            put(&out.wing_angles[w][0][l], pose[w].stroke_plane);
            put(&out.wing_angles[w][1][l], pose[w].flap);
            put(&out.wing_angles[w][2][l], pose[w].feather);
            if (left) {  // (what unpack_lane reads; unpack_dynamic_lane replaces it with each wing's)
                put(&out.angles[p][0][l], pose[w].stroke_plane);
                put(&out.angles[p][1][l], pose[w].flap);
                put(&out.angles[p][2][l], pose[w].feather);
            }
        }

        // The inertia with the wings' mass points where they are now, their
        // own angular momentum, and how far their masses move the centre.
        Mat3L<T> inertia;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) inertia.m[i][j] = load<T>(&m.body_inertia[i][j][l]);
        const T zero(0.0), wing_mass = load<T>(&m.wing_mass[l]);
        V3<T> own{zero, zero, zero}, shift{zero, zero, zero};
        for (int w = 0; w < kWingCount; ++w) {
            const T radius = load<T>(&m.mass_radius[w][l]);
            const bool left = w % 2 == 0;
            const V3<T> root = load3<T>(&m.root[w / 2][0][l], L);
            const V3<T> r = (left ? root : flip_y(root)) + radius * pose[w].span;
            const V3<T> v = (radius / load<T>(&m.point_radius[w / 2][l])) * pose[w].point_velocity;
            add_point_inertia(inertia, wing_mass, r);
            own = own + wing_mass * cross(r, v);
            shift = shift + wing_mass * (r - load3<T>(&m.rest_mass_point[w][0][l], L));
        }
        // !(a == b), not a != b: AVX's != is ordered (false for NaN), C++'s is not.
        const auto held = !(load<T>(&st.held[l]) == zero);
        const V3<T> momentum = transpose_times(to_world, load3<T>(&st.angular_momentum[0][l], L));
        const V3<T> omega = select3(held, load3<T>(&st.angular_velocity[0][l], L), times(inverse(inertia), momentum - own));

        V3<T> total, moment;
        wing_forces<true>(m, st, to_world, velocity, omega, drive, pose, wind, time, table, l, out, total, moment);
        // The wings' masses move the centre of mass by shift / M, where the
        // forces' sum acts: the moment about the origin gains -(shift / M) x F.
        const T mass = load<T>(&m.mass[l]);
        moment = moment - cross(V3<T>{shift.x / mass, shift.y / mass, shift.z / mass}, total);
        put3(&out.aerodynamic[0][l], L, times(to_world, total));
        put3(&out.moment[0][l], L, times(to_world, moment));
        put3(&out.angular_velocity[0][l], L, omega);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) put(&out.inertia[i][j][l], inertia.m[i][j]);
        put3(&out.wing_momentum[0][l], L, own);
    }
}

}  // namespace lanes
}  // namespace dragonfly
