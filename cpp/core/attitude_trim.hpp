// The dynamic attitude's trim (docs/model.md, "Attitude from torques"): the
// coning that puts the wings' centre of pressure over the centre of mass, the
// start on the periodic flight, and what the inner loop (attitude_control.hpp)
// knows of the wings: their authority per asymmetry and their damping,
// measured there, and the pitch trim kept up beat by beat.
#pragma once

#include "dragonfly.hpp"

namespace dragonfly {

// The dynamic attitude's trim (docs/model.md, "Attitude from torques"): the
// shift of the mean flapping angle (all four wings, state.pitch_trim) that
// puts the wings' centre of pressure over the centre of mass (no mean
// pitching moment), and, when `force_trim`, the stroke plane and power that
// carry the weight with nothing fore or aft, all three at once: Newton on the
// means over one free beat of dt steps, the body let go turning by nothing on
// average (its angular momentum set so), so that the trim includes the body's
// own rocking within the beat. Sets the state's drive, wake, asymmetries and
// angular momentum. Returns the largest residual (in weights, or weight x
// body length).
double trim_attitude(const DragonflyModel& model, DragonflyState& state, bool force_trim, double dt);

// The beat-mean pitching moment (body y, N m) of the dragonfly held at its
// state, not turning, its wings symmetric with mean flapping shift `flap`,
// in `air` (world frame, m/s, taken as uniform): moving through still air at
// the state's velocity less the air's.
double held_pitch_moment(const DragonflyModel& model, const DragonflyState& state, double flap,
                         const Vec3& air = Vec3(0.0));

// The pitch trim kept up with the flight (the inner loop's feed-forward,
// attitude_control.hpp): one Newton step per beat on the mean flapping shift
// so that the held pitching moment stays what it was at the start's trim
// (state.held_pitch_moment); the centre of pressure stays over the centre of
// mass as the pilot tilts the stroke plane, changes the gait and the speed.
// Also updates the pitch authority to the slope it measured. The probes hold
// the body in `air` (world frame, m/s: the air at the centre of mass, taken
// as uniform): moving through it at the state's velocity less the air's.
void retrim_pitch(const DragonflyModel& model, DragonflyState& state, const Vec3& air = Vec3(0.0));

// The beat-averaged moment per unit of each of the inner loop's asymmetries
// at the state (attitude_control.hpp), their allocation, the
// moment per unit sideslip and the wings' damping.
AttitudeAuthority measure_authority(const DragonflyModel& model, const DragonflyState& state);

// The angular momentum (body frame) with which the body, held at its state
// and then let go, turns by nothing on average over the next beat: the
// periodic turning of a body that has been flying like this already (the
// moment and the wings' own momentum oscillate within the beat, and a body
// let go at rest would drift by their phase).
Vec3 settled_angular_momentum(const DragonflyModel& model, const DragonflyState& state);

}  // namespace dragonfly
