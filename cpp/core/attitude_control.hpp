// The dynamic attitude's inner loop (docs/model.md, "Attitude from torques"):
// the paper's laws (eq. 16 to 25, pilot.hpp) stay the outer loop and say
// what attitude and rates are wanted (the reference, body.angles turning at
// the controls' rates); this loop turns the body after the reference through
// the wings alone, the way insects steer:
//
//   roll  by a left-right difference of stroke amplitude (Alexander 1986's
//         "conventional" turn): left amp (1 + d_roll), right amp (1 - d_roll);
//   yaw   by a left-right difference of stroke plane (his "yaw turn", one
//         side rowing back as the other pulls forward): left + d_yaw, right - d_yaw;
//   roll  also by a left-right difference of the mean feathering angle
//         (Alexander's "occasionally in the angle of attack"; the righting
//         roll of Wang, Melfi & Leonardo 2022): left + d_feather, right -
//         d_feather; in a hover it mostly yaws, in fast flight it rolls the
//         most (docs/model.md);
//   pitch by the mean flapping angle of all four wings (their coning), which
//         moves the wings' centre of pressure fore and aft of the centre of
//         mass: the start's trim (pitch_trim) plus d_pitch.
//
// Each a PID loop on the attitude error e (the rotation from the body to the
// reference, body frame), its integral and the rate error, the error and the
// rate averaged over the last beat (AttitudeMeter), against the beat-averaged
// body I domega/dt = M + D omega, D the wings' own damping (flapping
// counter-torque, measured at the trim like the authority, trim.hpp):
//
//   M = K e + C (omega_ref - omega) + Ki int e dt - D omega_ref,   per axis,
//   K = 2 zeta wn B + wn^2 I,  C = (1 + 2 zeta) wn I,  Ki = wn^2 B,  B = |D| + wn I
//   the four asymmetries for M: the least sum of squares, each in units of its
//   limit (allocate()); a left-right one past its limit scales all three, and
//   a channel at its limit stops integrating
//
// which makes the closed loop's characteristic polynomial (s^2 + 2 zeta wn s +
// wn^2)(I s + B): a pair at wn of damping ratio zeta and a pole at -(wn +
// |D| / I), the same pair however strong the passive damping (rolling: |D| /
// I about 700 1/s). The integral holds an attitude against steady moments the
// trim does not foresee (a sideslip's, a speed's). wn = attitude_bandwidth_share
// x 2 pi f (f the beat frequency), zeta = attitude_damping; the authority is the
// beat-averaged moment per unit of each asymmetry, measured at the start's
// trim (trim.hpp), its pitch part kept up beat by beat with the pitch trim
// (retrim_pitch), the loop's feed-forward. A second feed-forward cancels the
// sideslip's moment (per m/s of sideways velocity, measured at the trim too).
#pragma once

#include "dragonfly.hpp"

namespace dragonfly {

// The asymmetries of the four wings for the four channels: amplitude
// difference, flap (the pitch trim and its shift, rad of mean flapping
// angle), stroke plane and feathering differences (rad; left +, right -).
void apply_asymmetry(WingAsymmetry (&out)[kWingCount], double roll, double pitch_flap, double yaw,
                     double feather = 0.0);

// The authority's allocation (AttitudeAuthority::allocation) from its four
// columns and the limits: the asymmetries, each in units of its limit, of the
// least squared sum that give a moment.
void allocate(const Parameters& p, AttitudeAuthority& a);

// The inner loop for the next instant: sets state.asymmetry (and its rate
// over dt) from the reference and the body's attitude and angular velocity.
// A body gripping a perch holds its wings at the trim. `air`: the air's
// velocity at the centre of mass (world frame), which the pitch retrim's
// probes hold the body in and the sideslip is measured through.
void steer_attitude(const DragonflyModel& model, DragonflyState& state, const Controls& controls, bool gripping,
                    double dt, const Vec3& air);

// The rotation (rotation vector, rad, in the frame of `from`) that takes
// attitude `from` to attitude `to`.
Vec3 rotation_between(const Quat& from, const Quat& to);

}  // namespace dragonfly
