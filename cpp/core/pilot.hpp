// The behaviour (docs/steering.md; the paper's sections 4 to 6): a
// pilot that flies a route plan by returning Controls (controls.hpp): the
// rates of the attitude angles, the beat frequency, the amplitude and the
// stroke plane, and whether the legs grip a perch. The body moves only by the
// forces those produce (dragonfly.hpp); the one exception is the perch, a
// contact that holds a landed body still.
//
// Modes:
//   Travel    towards the next point: yaw and pitch at the rate of eq. 19,
//             a coordinated-turn bank, height by eq. 17 and 18 against the
//             straight segment (eq. 20), the cruising stroke plane;
//   Brake     inside hover_radius of a hover point: hold there (below);
//   Hover     holding still for the point's duration (state "hovering");
//   Approach  at the point in front of a hanging perch: brake as for a hover
//             point, and as soon as it is slow (perch_creep_speed) ...
//   Creep     ... edge in: hold a point that moves in to the perch at
//             perch_creep_speed (so that it never stops in the air), at the
//             perch's height and side, the stroke plane braking no further
//             than hanging_stroke_plane_min_deg;
//   Descend   above a prone perch: hold, and sink onto it when aligned;
//   Perched   on the perch (state "perched"): wings come to rest;
//   TakeOff   wings spin up, then the legs let go;
//   Finished  the route is done: hover where it ended;
//   Delay     before the start delay is over: hover at the start (state
//             "hovering");
//   Wait      at a perch another dragonfly has (perch_queue.hpp): hover
//             beside its approach point until it is free (state "hovering");
//   Watch     at a prey item, not on a perch: hover where it is until the
//             prey is in view (state "hovering"), then chase it (Travel,
//             steering by proportional navigation) until it is caught or
//             out of sight, and fly back to the perch before the item, if
//             any (a sally). On a perch before a prey item it waits perched.
// Holding a point uses the stroke plane for fore and aft (eq. 21), bank for
// sideways and eq. 17/18 for height, all on the error anticipated
// `anticipation_time` ahead from beat-averaged velocity and acceleration
// (relative to the point's own velocity when it follows a moving target).
// Every held point is moved away from the neighbours by eq. 24's
// displacement (held_point), and a hold is judged (reached, still, overshot)
// against the point so moved, so that dragonflies sharing a point hold it
// side by side.
//
// The pilot decides at its own rate (control_rate: every few steps, the
// World's business); its rates are held between decisions. Each decision
// the pilot first takes the mode changes that are due (one
// pure function, pilot_transition.cpp), then applies the laws of the mode it
// is in (pilot.cpp).
#pragma once

#include <vector>

#include "avoidance.hpp"
#include "body.hpp"
#include "controls.hpp"
#include "perch_queue.hpp"
#include "pilot_model.hpp"
#include "route.hpp"
#include "wing_kinematics.hpp"

namespace dragonfly {

enum class PilotMode : int { Travel, Brake, Hover, Approach, Descend, Creep, Perched, TakeOff, Finished, Delay, Wait, Watch };

// What a dragonfly is doing, as the output reports it.
enum class FlightMode : int { Flying = 0, Hovering = 1, Perched = 2 };
FlightMode flight_mode(PilotMode mode);

struct PilotEvent {
    enum class Type : int {
        Reached = 0, Skipped = 1, HoverStart = 2, HoverEnd = 3, Perched = 4, TookOff = 5,
        WaitStart = 6, WaitEnd = 7,  // waiting for a perch another dragonfly has
        Seen = 8, Caught = 9, Lost = 10  // prey: in view, within catch_radius, out of sight while chased
    };
    Type type;
    int target;  // index into the plan's targets
    double time;
    Vec3 position;
};

// Beat-averaged motion: mean velocity and acceleration over the last whole
// beat (the beat's own oscillation averages out), extrapolated to now.
struct BeatMeter {
    Vec3 start_position{0.0}, start_velocity{0.0};
    double start_time = 0.0;
    Vec3 mean_velocity{0.0}, mean_acceleration{0.0};
    double mean_time = 0.0;  // middle of the last whole beat
    double previous_phase = 0.0;
    bool measured = false;
};

struct Motion {
    Vec3 position, velocity, acceleration;  // beat-averaged velocity and acceleration
};

// What the neighbours do to a pilot, as of the last snapshot of the swarm
// (avoidance.hpp, perch_queue.hpp): an input, set between blocks of steps.
struct Neighbours {
    Vec3 push{0.0};          // eq. 24's push for this block, in units of r/4 (travelling, eq. 25)
    Vec3 displacement{0.0};  // eq. 24's Vca for this block, m: every point flown to or held moves by it
    bool displaced = false;  // the displacement is not zero
    int crowded_target = -1; // the target a crowd it has joined held at the snapshot, if any
    PerchQueue queue{};      // the others' perches

    // `point` moved by the displacement. Without one it is exactly as it is
    // (adding zero would turn a -0 coordinate into +0, and a dragonfly with no
    // neighbours must fly exactly as one alone does).
    Vec3 moved(const Vec3& point) const { return displaced ? point + displacement : point; }
};

// What the pilot knows at an instant.
struct Situation {
    Motion motion;
    const BodyState* body;
    const WingDrive* drive;
    Attitude angles;
    double last_heading_rate;  // the yaw rate commanded at the last step (for counting turns)
    double time, dt;
    bool measured = false;  // the beat meter has measured a whole beat (motion is beat-averaged)
    const Neighbours* around = nullptr;  // what the neighbours do; null: alone, nothing
};

struct PilotState {
    PilotMode mode = PilotMode::Travel;
    int target = 0;  // index into plan.targets
    double mode_start = 0.0;
    // Travel: eq. 20's segment, and the attempts at the current point.
    Vec3 segment_start{0.0};
    double segment_remaining = 1.0;  // di/dp of eq. 20, the least so far on this segment
    double closest = 1e300, farthest = 0.0;
    bool leaving = false;
    double turned = 0.0;  // heading change since the last pass (rad)
    int passes = 0;
    bool reached_current = false;
    // Holding: the point (Finished), the heading kept, the sinking height (Descend).
    Vec3 hold_point{0.0};
    double hold_heading = 0.0;
    bool heading_frozen = false;
    double descend_height = 0.0;
    Vec3 creep_point{0.0};  // Creep: the point held, moving in to the perch at perch_creep_speed
    // The perch it last took off from: it still has that perch (perch_queue.hpp)
    // until it has come perch_approach_distance away from it.
    Vec3 left_perch{0.0};
    bool has_left_perch = false;
    Vec3 wait_offset{0.0};  // Wait: where it waits, from the perch's approach point (beside the way in)
    // Prey: chasing the current target, and the last prey target done
    // (caught or lost): a route is flown in order, so every prey target up to
    // it is done.
    bool chasing = false;
    int hunted = -1;
    int obstacle_side = 0;  // the way round an obstacle in the way of this target (obstacles.hpp), 0 none yet
    BeatMeter meter;
};

// What the mode changes due at an instant make besides the pilot's new
// state: the events, and which mode's laws act now.
struct PilotChanges {
    static constexpr int kMaxEvents = 4;
    int event_count = 0;
    PilotEvent events[kMaxEvents];  // the first event_count
    bool again = false;      // the new mode's own changes are due at once too
    PilotMode steer_as = PilotMode::Travel;  // whose laws act this instant
};

// The mode changes due at an instant, made to `pilot` in place: the form
// pilot_update() takes every decision (copying the pilot out and back, the
// pure form's way, stalled it on the state it had just written).
PilotChanges change_modes(const PilotModel& model, const RoutePlan& plan, PilotState& pilot, const Situation& now);

// The same as a pure function: the pilot after them, the events they make,
// and which mode's laws act now.
struct Transition : PilotChanges {
    explicit Transition(const PilotState& before) : pilot(before) {}
    PilotState pilot;
};
Transition transition(const PilotModel& model, const RoutePlan& plan, const PilotState& pilot, const Situation& now);

// The point a holding mode holds and the velocity it moves at: its own
// point (the hover point, the perch's approach point, where the route ended
// or started) moved by the avoidance displacement (eq. 24's Vca,
// Neighbours::displacement). Landing (Descend, Creep) holds the perch
// itself, the creep point on its way in, undisplaced: the legs must take the
// perch, and the others keep clear of a landing dragonfly by their own
// displacements.
struct HeldPoint {
    Vec3 position, velocity;
};
// With a model that has obstacles, a point held in the air is moved out of
// them until the wings have room (obstacles.hpp, clear_point).
HeldPoint held_point(const RoutePlan& plan, const PilotState& pilot, PilotMode mode, const Neighbours& around,
                     const PilotModel* model = nullptr);

// The route point a pilot holds or flies to, as its neighbours see it
// (avoidance.hpp): a hover point braking for or holding it, a perch's
// approach point braking or waiting there, the last point when the route is
// done, the point it travels to; none otherwise (perching is the perch
// queue's, perch_queue.hpp).
RoutePoint route_point(const RoutePlan& plan, const PilotState& pilot);

// The pilot of a dragonfly with a route, at its start: holding its start
// until the plan's start_time, then travelling. `events` gets a capacity so
// that updates do not allocate.
PilotState pilot_start(const RoutePlan& plan, const BodyState& body, const WingDrive& drive,
                       std::vector<PilotEvent>& events);

// The controls for this instant: takes the due mode changes (recording their
// events), then the laws of the mode. `last` are the controls of the last
// step (none at the start); `around` what the neighbours do to it.
Controls pilot_update(const PilotModel& model, const RoutePlan& plan, const BodyState& body, const WingDrive& drive,
                      const Controls* last, PilotState& pilot, double time, double dt,
                      std::vector<PilotEvent>& events, const Neighbours& around = Neighbours{});

// The beat meter's reading of this instant: at every step, also between the
// pilot's decisions (control_rate), so that a beat is measured from the step
// its phase wraps at. Idempotent within an instant (pilot_update reads it too).
void measure_beat(BeatMeter& meter, const BodyState& body, const WingDrive& drive, double time);
// The same from what it reads: the body's position and velocity, the beat phase.
void measure_beat(BeatMeter& meter, const Vec3& position, const Vec3& velocity, double beat_phase, double time);

// The beat meter's motion at `time` (after measure_beat at that instant).
Motion beat_motion(const BeatMeter& meter, const BodyState& body, double time);

// Restarts the beat meter at `time` (nothing measured yet).
void reset_meter(BeatMeter& meter, const BodyState& body, const WingDrive& drive, double time);

}  // namespace dragonfly
