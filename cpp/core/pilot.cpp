// The pilot's laws by mode, and the instant's update (pilot.hpp): measure
// the beat, take the due mode changes (pilot_transition.cpp), steer.
#include "pilot.hpp"

namespace dragonfly {

namespace {

// Below this length (m) a direction is undefined: nothing to turn towards.
constexpr double kNoDirection = 1e-9;

// The crab turns at its full rate once the anticipated error is this share
// of hold_band (1 cm): a breeze that holds a dragonfly a centimetre off its
// point, too little for the hold's own laws to notice, still turns it into
// the wind, and a perch needs it within millimetres.
constexpr double kCrabBandShare = 0.2;

// (m/s)/rad: how much faster level flight is per radian of stroke plane
// near the cruise (docs/steering.md measures 0.49, 0.9 and 1.51 m/s at 50,
// 62 and 75 deg: about 0.04 m/s per degree).
constexpr double kStrokePlaneSpeedSlope = 0.04 / kDegree;

double horizontal_length(const Vec3& v) { return std::sqrt(v.x * v.x + v.y * v.y); }

// The laws of one mode at one instant, building its controls.
struct Steer {
    const PilotModel& model;
    const Situation& now;
    PilotState& pilot;
    Controls c;
    bool steering_clear = false;  // travel turned the aim away from an obstacle this instant

    const Motion& m() const { return now.motion; }
    double dt() const { return now.dt; }
    double rate(double phi) const { return turn_rate(phi, model.turn, now.dt); }

    // Height by beat frequency and amplitude (eq. 17, 18) against a target
    // height z (moving at z_rate), on the anticipated error.
    void height(double z, double z_rate) {
        const double s = anticipated(z - m().position.z, m().velocity.z - z_rate, m().acceleration.z,
                                     model.anticipation_time);
        const double push = ramp(s, model.altitude_band);
        c.drive.frequency = model.frequency_rate * push;  // eq. 17
        c.drive.amplitude = model.amplitude_rate * push;  // eq. 18
    }

    void level(double pitch_goal) {
        c.attitude.pitch = rate(now.angles.pitch - pitch_goal);
        c.attitude.bank = rate(now.angles.bank);
        c.attitude.heading = 0.0;
    }

    // Travel: towards `target` (with the avoidance push), eq. 19 for yaw and
    // pitch, the coordinated-turn bank, eq. 20 for the height.
    void travel(const Vec3& target) {
        Vec3 aim = target - m().position;
        const double distance = glm::length(aim);
        if (distance > kNoDirection) aim /= distance;
        aim += now.around->push;  // eq. 25, on the unit vector to the target
        if (model.obstacles) {
            const Vec3 free_aim = aim;
            aim = steer_clear(*model.obstacles, model.obstacle_steering, m().position, m().velocity, aim,
                              pilot.obstacle_side, distance);
            steering_clear = aim != free_aim;
        }
        const double aim_h = horizontal_length(aim);
        c.attitude.heading =
            aim_h > kNoDirection ? rate(wrap_angle(now.angles.heading - fast::atan2(aim.y, aim.x))) : 0.0;
        const double pitch_goal = clamp(fast::atan2(aim.z, aim_h), -model.pitch_limit, model.pitch_limit);
        c.attitude.pitch = rate(now.angles.pitch - pitch_goal);
        const double bank_goal =
            turn_bank(horizontal_length(m().velocity), c.attitude.heading, model.gravity, model.bank_limit);
        c.attitude.bank = rate(now.angles.bank - bank_goal);
        c.drive.stroke_plane = approach_rate(now.drive->stroke_plane, model.travel_stroke_plane(now.drive->gait),
                                             model.stroke_plane_rate, dt());
        if (model.in_wind && aim_h > kNoDirection) wind_triangle(aim / aim_h);
        // eq. 20, with the progress along the segment kept: circling near a point
        // that lies well above or below must not swing the wanted height back.
        const double remaining = segment_remaining(pilot.segment_start, target, m().position);
        double z_rate = 0.0;
        if (remaining < pilot.segment_remaining) {
            pilot.segment_remaining = remaining;
            z_rate = segment_height_rate(pilot.segment_start, target, m().position, m().velocity);
        }
        height(segment_height(pilot.segment_start, target, pilot.segment_remaining), z_rate);
    }

    // Travelling in wind (docs/steering.md, "Wind"): flying insects hold a
    // ground speed whatever the wind (Kennedy 1940 for mosquitoes; David 1982,
    // J. Comp. Physiol. 147, 485, for Drosophila), so the pilot heads where
    // the air must carry it for a ground velocity of wind_ground_speed along
    // the aim (the wind triangle: the air velocity needed is that minus the
    // steady wind it senses), and tilts the stroke plane for that airspeed.
    void wind_triangle(const Vec3& aim) {
        const Vec3 air = model.air->steady(m().position);
        const Vec3 need(model.wind_ground_speed * aim.x - air.x, model.wind_ground_speed * aim.y - air.y, 0.0);
        const double needed = horizontal_length(need);
        if (needed > kNoDirection)
            c.attitude.heading = rate(wrap_angle(now.angles.heading - fast::atan2(need.y, need.x)));
        const double bank_goal =
            turn_bank(horizontal_length(m().velocity), c.attitude.heading, model.gravity, model.bank_limit);
        c.attitude.bank = rate(now.angles.bank - bank_goal);
        // The stroke plane of travel, tilted on by the airspeed it needs more
        // than in still air (a feed-forward: a feedback on the speed, which
        // lags the stroke plane by the body's inertia, rings).
        const double goal = model.travel_stroke_plane(now.drive->gait) +
                            (needed - model.wind_ground_speed) / kStrokePlaneSpeedSlope;
        c.drive.stroke_plane = approach_rate(now.drive->stroke_plane,
                                             clamp(goal, model.stroke_plane_min, model.stroke_plane_max),
                                             model.stroke_plane_rate, dt());
    }

    // Chasing prey (docs/steering.md, "Prey"): the travel laws towards where
    // it is (pure pursuit), at the chase's stroke plane; with a navigation
    // gain N and the prey within kInterceptCone of the heading, the heading
    // turns at N times the line of sight's rate instead (proportional
    // navigation: it heads for where the prey will be), banked for that turn.
    void intercept(const Target& prey) {
        travel(prey.position);
        const double gait = now.drive->gait;
        const double chase = model.chase_stroke_plane + (model.cruise_stroke_plane[1] - model.chase_stroke_plane) * gait;
        c.drive.stroke_plane = approach_rate(now.drive->stroke_plane, chase, model.stroke_plane_rate, dt());
        // An obstacle in the way comes first: round it as travelling does.
        if (!(model.navigation_gain > 0.0) || steering_clear) return;
        const Vec3 r = prey.position - m().position;
        const double off = wrap_angle(fast::atan2(r.y, r.x) - now.angles.heading);
        if (std::fabs(off) >= kInterceptCone) return;
        const double sight = line_of_sight_rate(m().position, m().velocity, prey.position, prey.velocity);
        c.attitude.heading = clamp(model.navigation_gain * sight, -model.turn.maximum, model.turn.maximum);
        const double bank_goal =
            turn_bank(horizontal_length(m().velocity), c.attitude.heading, model.gravity, model.bank_limit);
        c.attitude.bank = rate(now.angles.bank - bank_goal);
    }

    // Holding (or creeping to) `point`, moving at `point_velocity`: stroke
    // plane fore and aft (eq. 21 on the anticipated distance), bank sideways,
    // eq. 17/18 for height `z`, each on the error anticipated from the
    // velocity relative to the point's.
    void hold(const Vec3& point, const Vec3& point_velocity, double z, double z_rate, double stroke_plane_min) {
        const Vec3 error = point - m().position;
        const Vec3 velocity = m().velocity - point_velocity;
        if (!pilot.heading_frozen && horizontal_length(error) > model.face_radius) {
            c.attitude.heading = rate(wrap_angle(now.angles.heading - fast::atan2(error.y, error.x)));
        } else {
            if (!pilot.heading_frozen) pilot.hold_heading = now.angles.heading;
            pilot.heading_frozen = true;
            c.attitude.heading = rate(wrap_angle(now.angles.heading - pilot.hold_heading));
        }
        c.attitude.pitch = rate(now.angles.pitch);

        const fast::SinCos h = fast::sincos(now.angles.heading);
        const Vec3 forward(h.cos, h.sin, 0.0), left(-h.sin, h.cos, 0.0);
        const double tau = model.anticipation_time;
        const double ahead = anticipated(glm::dot(error, forward), glm::dot(velocity, forward),
                                         glm::dot(m().acceleration, forward), tau);
        // Bank sets the sideways force at once (a second-order plant): the error
        // and its rate suffice, and the delayed beat-mean acceleration in the
        // loop would only make it ring.
        const double aside = anticipated(glm::dot(error, left), glm::dot(velocity, left), 0.0, tau);

        // eq. 21, with the anticipated distance ahead in place of L's change.
        const double tilt = model.stroke_plane_rate * ramp(ahead, model.hold_band);
        const double lo = stroke_plane_min, hi = model.stroke_plane_max;
        const double sp = now.drive->stroke_plane;
        c.drive.stroke_plane = clamp(tilt, (lo - sp) / dt(), (hi - sp) / dt());
        // Below the bound (a mode that raised it): back up to it at the rate,
        // or faster forward if the law asks. Not only up to it: a rate to reach
        // the bound in one decision, held over its steps, can leave the stroke
        // plane a rounding short of it, and the hold would wait there for ever.
        if (sp < lo)
            c.drive.stroke_plane =
                std::max(approach_rate(sp, lo, model.stroke_plane_rate, dt()), std::min(tilt, (hi - sp) / dt()));

        // A left error raises the right wing.
        const double bank_goal = clamp(-model.hold_bank_gain * aside, -model.bank_limit, model.bank_limit);
        c.attitude.bank = rate(now.angles.bank - bank_goal);
        height(z, z_rate);
        // In wind the held heading turns towards the side the hold pushes: a
        // steady crosswind becomes a headwind, held by the stroke plane, which
        // has more authority than bank (docs/steering.md, "Wind"). Facing
        // into the wind is where the push aside, and the turn, vanish.
        if (model.in_wind && pilot.heading_frozen) {
            // Towards the anticipated error's direction (ahead 0, beside +-pi/2,
            // behind pi), the faster the larger the error: a tailwind turns
            // it round too.
            const double off = std::sqrt(ahead * ahead + aside * aside);
            const double towards = off > kNoDirection ? fast::atan2(aside, ahead) / kPi : 0.0;
            pilot.hold_heading =
                wrap_angle(pilot.hold_heading + model.crab_rate * ramp(off, kCrabBandShare * model.hold_band) * towards * dt());
        }
    }

    // Above a prone perch: sink (the held height falling at
    // perch_descent_speed) only while over the (held) perch and still.
    void descend(const Vec3& perch, const HeldPoint& held) {
        const Vec3 off = held.position - m().position;
        double z_rate = 0.0;
        if (horizontal_length(off) < model.descend_align_radius &&
            horizontal_length(m().velocity - held.velocity) < model.hover_settle_speed) {
            z_rate = -model.perch_descent_speed;
            pilot.descend_height =
                std::max(perch.z - model.perch_grip_radius, pilot.descend_height + z_rate * dt());
        }
        hold(held.position, held.velocity, pilot.descend_height, z_rate, model.stroke_plane_min);
    }

    // In front of a hanging perch: hold a point that moves in to the perch
    // at perch_creep_speed, at the perch's height.
    void creep(const Vec3& perch, const RoutePlan& plan) {
        Vec3 to = perch - pilot.creep_point;
        to.z = 0.0;
        const double left = glm::length(to), step = model.perch_creep_speed * dt();
        pilot.creep_point = left > step ? pilot.creep_point + to * (step / left) : Vec3(perch.x, perch.y, pilot.creep_point.z);
        const HeldPoint held = held_point(plan, pilot, PilotMode::Creep, *now.around);
        hold(held.position, held.velocity, perch.z, 0.0, model.hanging_stroke_plane_min);
    }

    // On the perch: the wings run down to rest, the body to its perching pitch.
    void perched(double pitch_goal) {
        const WingDrive& d = *now.drive;
        c.drive.stroke_plane = approach_rate(d.stroke_plane, kRestStrokePlane, model.stroke_plane_rate, dt());
        // At the full rate down: the amplitude's bound (0 on a perch) stops it
        // at rest exactly, which a rate to reach 0 in one decision, held over
        // its steps, would miss by a rounding.
        c.drive.amplitude = d.amplitude > 0.0 ? -model.amplitude_rate : 0.0;
        c.drive.frequency = 0.0;
        level(pitch_goal);
    }

    // The gait: towards the one this mode and speed ask for, at gait_rate
    // (pinned by the gait parameter, it stays). Travelling, by the
    // beat-averaged speed (forward at forward_gait_speed and above, hover at
    // rest); holding a point, perching and taking off, the hover gait.
    void gait(bool travelling) {
        double goal = 1.0;
        if (model.gait == GaitChoice::Forward) goal = 0.0;
        else if (model.gait == GaitChoice::Auto && model.in_wind)
            // In wind, by the speed through the air in every mode: holding
            // still against a breeze is flying through it, and the hover gait
            // that suits still air rings there (docs/steering.md, "Wind").
            goal = clamp(1.0 - glm::length(m().velocity - model.air->steady(m().position)) / model.forward_gait_speed,
                         0.0, 1.0);
        else if (model.gait == GaitChoice::Auto && travelling)
            goal = clamp(1.0 - glm::length(m().velocity) / model.forward_gait_speed, 0.0, 1.0);
        c.drive.gait = approach_rate(now.drive->gait, goal, model.gait_rate, dt());
    }

    // Taking off: the wings spin back up to the flight trim, the body levels.
    void take_off() {
        const WingDrive& d = *now.drive;
        c.drive.stroke_plane =
            approach_rate(d.stroke_plane, model.travel_stroke_plane(d.gait), model.stroke_plane_rate, dt());
        c.drive.amplitude = approach_rate(d.amplitude, 1.0, model.amplitude_rate, dt());
        c.drive.frequency = approach_rate(d.frequency, model.cruise_frequency, model.frequency_rate, dt());
        level(0.0);
    }
};

}  // namespace

// The beat meter: at each new beat (the forewing phase wrapping round), the
// mean velocity and acceleration of the beat just ended. Idempotent within
// an instant.
void measure_beat(BeatMeter& m, const Vec3& position, const Vec3& velocity, double beat_phase, double time) {
    if (beat_phase < m.previous_phase) {  // a beat has ended
        const double length = time - m.start_time;
        if (length > 0.0) {
            m.mean_velocity = (position - m.start_position) / length;
            m.mean_acceleration = (velocity - m.start_velocity) / length;
            m.mean_time = time - 0.5 * length;
            m.measured = true;
        }
        m.start_position = position;
        m.start_velocity = velocity;
        m.start_time = time;
    }
    m.previous_phase = beat_phase;
}

void measure_beat(BeatMeter& m, const BodyState& body, const WingDrive& drive, double time) {
    measure_beat(m, body.position, body.velocity, drive.beat_phase, time);
}

HeldPoint held_point(const RoutePlan& plan, const PilotState& pilot, PilotMode mode, const Neighbours& around,
                     const PilotModel* model) {
    if (model && model->obstacles && mode != PilotMode::Descend && mode != PilotMode::Creep) {
        // Landing holds the perch itself, on its surface; every point held in
        // the air keeps the wings clear.
        HeldPoint held = held_point(plan, pilot, mode, around);
        held.position = clear_point(*model->obstacles, point_room(model->obstacle_steering), held.position);
        return held;
    }
    switch (mode) {
        case PilotMode::Finished:
        case PilotMode::Watch:
        case PilotMode::Delay: return {around.moved(pilot.hold_point), Vec3(0.0)};
        case PilotMode::Wait: {
            const Target& approach = plan.targets[pilot.target - 1];  // a perch's approach point comes just before it
            return {around.moved(approach.position + pilot.wait_offset), approach.velocity};
        }
        case PilotMode::Descend: {
            const Target& perch = plan.targets[pilot.target];
            return {perch.position, perch.velocity};
        }
        case PilotMode::Creep: {
            const Target& perch = plan.targets[pilot.target];
            return {Vec3(pilot.creep_point.x, pilot.creep_point.y, perch.position.z), perch.velocity};
        }
        default: {  // braking at or holding a hover point, braking at a hanging perch's approach point
            const Target& t = plan.targets[pilot.target];
            return {around.moved(t.position), t.velocity};
        }
    }
}

RoutePoint route_point(const RoutePlan& plan, const PilotState& pilot) {
    if (pilot.target >= static_cast<int>(plan.targets.size())) {
        if (pilot.mode != PilotMode::Finished || plan.targets.empty()) return {};
        return {plan.targets.back().position, PointUse::Holds};
    }
    const Vec3& target = plan.targets[pilot.target].position;
    switch (pilot.mode) {
        case PilotMode::Travel: return {target, PointUse::FliesTo};
        case PilotMode::Brake:
        case PilotMode::Hover:
        case PilotMode::Approach: return {target, PointUse::Holds};
        case PilotMode::Wait: return {plan.targets[pilot.target - 1].position, PointUse::Holds};
        default: return {};
    }
}

FlightMode flight_mode(PilotMode mode) {
    switch (mode) {
        case PilotMode::Hover:
        case PilotMode::Finished:
        case PilotMode::Delay:
        case PilotMode::Watch:
        case PilotMode::Wait: return FlightMode::Hovering;
        case PilotMode::Perched:
        case PilotMode::TakeOff: return FlightMode::Perched;
        default: return FlightMode::Flying;
    }
}

Motion beat_motion(const BeatMeter& m, const BodyState& body, double time) {
    if (!m.measured) return {body.position, body.velocity, Vec3(0.0)};
    return {body.position, m.mean_velocity + m.mean_acceleration * (time - m.mean_time), m.mean_acceleration};
}

void reset_meter(BeatMeter& meter, const BodyState& body, const WingDrive& drive, double time) {
    meter = BeatMeter{};
    meter.start_position = body.position;
    meter.start_velocity = body.velocity;
    meter.start_time = time;
    meter.previous_phase = drive.beat_phase;
}

PilotState pilot_start(const RoutePlan& plan, const BodyState& body, const WingDrive& drive,
                       std::vector<PilotEvent>& events) {
    PilotState pilot;
    pilot.segment_start = body.position;
    pilot.hold_point = body.position;
    pilot.mode = plan.targets.empty() ? PilotMode::Finished
                 : plan.start_time > 0.0  ? PilotMode::Delay
                                          : PilotMode::Travel;
    reset_meter(pilot.meter, body, drive, 0.0);
    events.reserve(events.size() + 8 * plan.targets.size() + 8);
    return pilot;
}

Controls pilot_update(const PilotModel& model, const RoutePlan& plan, const BodyState& body, const WingDrive& drive,
                      const Controls* last, PilotState& pilot, double time, double dt,
                      std::vector<PilotEvent>& events, const Neighbours& around) {
    measure_beat(pilot.meter, body, drive, time);
    Situation now{{}, &body, &drive, body.angles, last ? last->attitude.heading : 0.0, time, dt, false, &around};
    PilotMode steer_as = pilot.mode;
    // Each change either moves on along the plan or settles in a mode whose
    // own changes are not due at the same facts, so this ends well within
    // a few changes per target.
    const std::size_t most = 3 * plan.targets.size() + 8;
    for (std::size_t i = 0; i < most; ++i) {
        now.motion = beat_motion(pilot.meter, body, time);
        now.measured = pilot.meter.measured;
        const PilotChanges t = change_modes(model, plan, pilot, now);
        events.insert(events.end(), t.events, t.events + t.event_count);
        steer_as = t.steer_as;
        if (!t.again) break;
    }

    Steer s{model, now, pilot, {}};
    s.gait(steer_as == PilotMode::Travel);
    const Target* target = pilot.target < static_cast<int>(plan.targets.size()) ? &plan.targets[pilot.target] : nullptr;
    switch (steer_as) {
        case PilotMode::Travel:
            if (pilot.chasing) s.intercept(*target);
            else if (model.obstacles)  // to a point the wings have room at
                s.travel(clear_point(*model.obstacles, point_room(model.obstacle_steering), around.moved(target->position)));
            else s.travel(around.moved(target->position));
            break;
        case PilotMode::Brake:
        case PilotMode::Hover:
        case PilotMode::Approach:
        case PilotMode::Wait:
        case PilotMode::Finished:
        case PilotMode::Watch:
        case PilotMode::Delay: {
            const HeldPoint held = held_point(plan, pilot, steer_as, around, &model);
            s.hold(held.position, held.velocity, held.position.z, held.velocity.z, model.stroke_plane_min);
            break;
        }
        case PilotMode::Descend:
            s.descend(target->position, held_point(plan, pilot, steer_as, around));
            break;
        case PilotMode::Creep: s.creep(target->position, plan); break;
        case PilotMode::Perched: {
            const bool hanging = plan.items[target->item].style == PerchStyle::Hanging;
            s.perched(hanging ? model.hanging_pitch : 0.0);
            break;
        }
        case PilotMode::TakeOff: s.take_off(); break;
    }
    // The bounds of the mode it is in now.
    const bool flying = pilot.mode != PilotMode::Perched && pilot.mode != PilotMode::TakeOff;
    s.c.amplitude_min = flying ? model.amplitude_min : 0.0;
    s.c.pitch_limit = flying ? model.pitch_limit : kPerchedPitchLimit;
    s.c.bank_limit = model.bank_limit;
    s.c.grip = flight_mode(pilot.mode) == FlightMode::Perched;
    return s.c;
}

}  // namespace dragonfly
