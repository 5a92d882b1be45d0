#include "parameters.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace dragonfly {
namespace {

constexpr const char* kAzuma85Table1 = "Azuma et al. 1985, Table 1 (Sympetrum frequens)";
// The ranges of the wings' size are those of insects: the largest living
// odonate, Megaloprepus caerulatus, spans some 19 cm (a half-span under
// 10 cm); a wing of 10 cm by 2 cm is 20 cm^2. (Up to 1 m and 1 m^2, as
// before, the model was asked to fly birds' wings and left any envelope.)
constexpr double kLargestHalfSpan = 0.1;   // m
constexpr double kLargestWingArea = 2e-3;  // m^2
constexpr const char* kPaper = "Zhu, Muraoka & Mizuno, Visual Simulation of Dragonflies Based on Aerodynamics";

const char* const kForceFitChoices[] = {"dickinson1999", "wang2004", "azuma1985"};

std::vector<ParameterInfo> make_table() {
    std::vector<ParameterInfo> body = {
        // ---------------------------------------------------------------- body
        {"mass", "kg", &Parameters::mass, 260e-6, 1e-7, 1.0, "body mass (wings included)", kAzuma85Table1},
        {"rho", "kg/m^3", &Parameters::rho, 1.225, 1e-3, 10.0, "air density",
         "ISA standard atmosphere at sea level, 15 C"},
        {"gravity", "m/s^2", &Parameters::gravity, 9.80665, 0.0, 100.0, "gravitational acceleration",
         "standard gravity (CGPM 1901)"},
        {"body_length", "m", &Parameters::body_length, 0.040, 1e-3, 1.0,
         "body length, head to abdomen tip (rig and collision size)", kAzuma85Table1},
        // ----------------------------------------------------------- morphology
        {"fore_span", "m", &Parameters::fore_span, 0.0335, 1e-3, kLargestHalfSpan, "forewing half-span R_f (root to tip)",
         kAzuma85Table1},
        {"hind_span", "m", &Parameters::hind_span, 0.0325, 1e-3, kLargestHalfSpan, "hindwing half-span R_h", kAzuma85Table1},
        {"fore_area", "m^2", &Parameters::fore_area, 221e-6, 1e-7, kLargestWingArea, "area S of one forewing",
         "Azuma et al. 1985, Table 1: 4.42 cm^2 per pair"},
        {"hind_area", "m^2", &Parameters::hind_area, 272e-6, 1e-7, kLargestWingArea, "area S of one hindwing",
         "Azuma et al. 1985, Table 1: 5.44 cm^2 per pair"},
        {"span_point", "-", &Parameters::span_point, 0.55, 0.05, 1.0,
         "position of the representative point P along the span, as a fraction of the half-span",
         "radius of the second moment of wing area, where v^2 equals its area-weighted span average "
         "(quasi-steady force ~ r^2); r2/R is 0.5-0.6 for insect wings (Ellington 1984, Phil. Trans. R. Soc. "
         "B 305, 17-40); 1/sqrt(3) = 0.577 would be a rectangular wing, dragonfly wings taper"},
        {"fore_root_x", "m", &Parameters::fore_root_x, 0.0092, -1.0, 1.0,
         "forewing root ahead of the centre of mass (body x)",
         "centre of gravity 7.2 mm behind the wing-root reference (Azuma et al. 1985, Table 1); fore and "
         "hind roots placed 2 mm either side of it (estimate from a 40 mm body)"},
        {"hind_root_x", "m", &Parameters::hind_root_x, 0.0052, -1.0, 1.0,
         "hindwing root ahead of the centre of mass (body x)", "as fore_root_x"},
        {"root_y", "m", &Parameters::root_y, 0.0015, 0.0, 1.0,
         "wing roots' distance from the body mid-plane (left +, right -)",
         "estimate: half the width of the pterothorax of a 40 mm Sympetrum"},
        {"root_z", "m", &Parameters::root_z, 0.0020, -1.0, 1.0, "wing roots above the centre of mass (body z)",
         "estimate: the wings hinge on the top of the thorax"},
        // ----------------------------------------------------------- kinematics
        {"fore_stroke_plane_deg", "deg", &Parameters::fore_stroke_plane_deg, 47.0, -90.0, 135.0,
         "initial forewing stroke plane angle to the body's long axis (90: the wings beat up and down "
         "across the body, 0: fore and aft along it)",
         "Azuma et al. 1985: forewing stroke plane 37 deg to the horizontal with the body pitched 10 deg up"},
        {"hind_stroke_plane_offset_deg", "deg", &Parameters::hind_stroke_plane_offset_deg, 3.0, -45.0, 45.0,
         "hindwing stroke plane angle minus the forewing's (the controller moves both together)",
         "Azuma et al. 1985: hind stroke plane 40 deg, fore 37 deg to the horizontal"},
        {"hind_phase_deg", "deg", &Parameters::hind_phase_deg, 77.0, -360.0, 360.0,
         "how far the hindwings lead the forewings in phase (0: in phase, 180: alternate)",
         "Azuma et al. 1985 (the source paper's summary: about 80 deg)"},
        {"frequency", "Hz", &Parameters::frequency, 41.5, 0.1, 1000.0, "initial wing-beat frequency",
         "Azuma et al. 1985, all four wings"},
        {"amplitude", "-", &Parameters::amplitude, 1.0, 0.0, 1.0,
         "initial amplitude factor amp (eq. 18): scales the flapping and feathering oscillation about "
         "their means", "the published kinematics are amp = 1"},
        {"frequency_min", "Hz", &Parameters::frequency_min, 30.0, 0.1, 1000.0,
         "lowest beat frequency the controller uses (fmin, eq. 17)",
         "stated reason: 28 % below Azuma's 41.5 Hz; with amplitude_min the mean force falls to about a "
         "quarter of the weight, enough to descend steeply (docs/model.md, control authority)"},
        {"frequency_max", "Hz", &Parameters::frequency_max, 50.0, 0.1, 1000.0,
         "highest beat frequency the controller uses (fmax, eq. 17)",
         "stated reason: 20 % above Azuma's 41.5 Hz; the hovering force then reaches about 2.5 times the "
         "weight, the margin for climbing and braking (docs/model.md, control authority)"},
        {"amplitude_min", "-", &Parameters::amplitude_min, 0.5, 0.0, 1.0,
         "lowest amplitude factor (Kmin, eq. 18; the highest is 1, the published kinematics)",
         "stated reason: half the published sweep, where the force is about a quarter of the full-amplitude "
         "force; below that the stroke no longer resembles a dragonfly's"},
    };
    std::vector<ParameterInfo> rest = {
        // --------------------------------------------------------- aerodynamics
        {"force_fit", "choice", &Parameters::force_fit, 2.0, 0.0, 2.0,
         "the forward gait's quasi-steady lift/drag coefficients: azuma1985 (the piecewise-linear curves of "
         "Azuma et al. 1985, Fig. 8, which the source paper used), dickinson1999 (Cl = 0.225 + 1.58 "
         "sin(2.13a - 7.2), Cd = 1.92 - 1.55 cos(2.04a - 9.82), mirrored for negative a) or wang2004 "
         "(Cl = 1.2 sin 2a, Cd = 1.4 - cos 2a)",
         "Azuma et al. 1985, Fig. 8: the coefficients of the analysis the forward gait comes from, derived for "
         "this dragonfly's wings at its Reynolds number (about 1,500); the source paper used them too",
         kForceFitChoices, 3},
        {"hover_force_fit", "choice", &Parameters::hover_force_fit, 1.0, 0.0, 2.0,
         "the hover gait's quasi-steady lift/drag coefficients (choices as force_fit); between the gaits the "
         "coefficients blend as the wing histories do",
         "Wang, Birch & Dickinson 2004, J. exp. Biol. 207, 449: Z. J. Wang's quasi-steady fit for hovering "
         "wings, the force model that goes with the hover gait's source (Wang & Russell 2007)",
         kForceFitChoices, 3},
        {"cfh", "-", &Parameters::cfh, 1.2, 0.0, 2.0,
         "share of the forewing induced velocity that reaches the hindwings (eq. 7)",
         "Azuma et al. 1985: about 1.2 on average by the vortex method (0.3 in the simple trimmed "
         "momentum analysis); above 1 because the hindwings sit downstream of the forewing disc, where "
         "the induced flow grows towards twice its disc value"},
        {"wake_time_constant", "s", &Parameters::wake_time_constant, 0.024, 0.0, 10.0,
         "time constant of the forewing thrust that drives the induced flow (eq. 5, 6); 0 uses the "
         "instantaneous thrust",
         "one beat at 41.5 Hz: momentum theory is a theory of the mean flow, which the wake of the last "
         "beat sets up"},
        {"induced_power_factor", "-", &Parameters::induced_power_factor, 1.2, 1.0, 2.0,
         "the mean induced velocity over its Rankine-Froude value, for both pairs (eq. 5 times this): the wake "
         "of real flapping wings is neither uniform nor steady",
         "Ellington 1984, Phil. Trans. R. Soc. B 305, 145-181 (a vortex theory of hovering insect flight): "
         "the induced power of real wakes exceeds the Rankine-Froude minimum by 10 to 20 %; 1.2, as Wakeling "
         "& Ellington 1997 (J. exp. Biol. 200, 583) take it for dragonflies"},
        // ------------------------------------------------------------- steering
        {"pitch_limit_deg", "deg", &Parameters::pitch_limit_deg, 10.0, 0.0, 89.0,
         "largest pitch of the body's long axis above or below the horizontal", kPaper},
        {"bank_limit_deg", "deg", &Parameters::bank_limit_deg, 24.0, 0.0, 89.0,
         "largest bank angle (roll, lowering the wing on the side of the turn)", kPaper},
        {"reach_radius", "m", &Parameters::reach_radius, 0.05, 1e-4, 100.0,
         "a control point is reached inside this sphere (rp)",
         "about one body length: close enough to read as touching the point"},
        {"hover_radius", "m", &Parameters::hover_radius, 0.3, 1e-4, 100.0,
         "inside this sphere around a hover point the stroke plane brakes (rh > rp)",
         "a braking distance of about 0.3 m from 1 m/s at half a g of braking force"},
        {"avoid_radius", "m", &Parameters::avoid_radius, 0.5, 0.0, 100.0,
         "neighbours inside this radius push the steering target away (eq. 24); 0 disables avoidance",
         "stated reason: at a closing speed of 2 m/s this leaves a quarter second, enough to bank in and "
         "swerve a few body lengths (docs/steering.md)"},
        {"avoid_side_share", "-", &Parameters::avoid_side_share, 1.0, 0.0, 10.0,
         "sideways part of the avoidance push, to the right of the line to the neighbour, as a share of "
         "eq. 24's push away from it",
         "stated reason: eq. 24 pushes straight back, so two dragonflies meeting head-on would only stop; "
         "both turning right (as ships do) lets them pass"},
        {"avoid_hold_share", "-", &Parameters::avoid_hold_share, 1.0, 0.0, 10.0,
         "share of eq. 24's Vca (a length: the sum of -Q (1 - |Q|/r) over the neighbours within avoid_radius) "
         "by which a dragonfly holding a point (hovering, waiting, braking, landing) moves that point away from "
         "its neighbours; 0 keeps held points where they are",
         "stated reason: eq. 24's Vca as it is (share 1): two dragonflies holding one point settle "
         "avoid_radius / 2 apart (the fixed point of s = 2 s (1 - s/r)), where one neighbour's push is "
         "largest: 25 cm at the default radius, clear of each other's wings and still together at the point"},
        {"turn_rate_deg", "deg/s", &Parameters::turn_rate_deg, 120.0, 0.0, 10000.0,
         "base turning rate R of yaw, pitch and roll (eq. 16, 19)",
         "stated reason: a third of a turn per second for small corrections"},
        {"turn_rate_max_deg", "deg/s", &Parameters::turn_rate_max_deg, 720.0, 0.0, 10000.0,
         "largest turning rate Rmax, reached when the error is 180 deg (eq. 19)",
         "stated reason: a right-angle turn within about six wing beats"},
        {"turn_exponent", "-", &Parameters::turn_exponent, 1.0, 0.01, 100.0,
         "shaping exponent n of eq. 19: larger n keeps the rate near R for longer",
         "stated reason: linear, the rate grows in proportion to the error (n = 2 turns too slowly for 45 deg corners between close points)"},
        {"frequency_rate", "Hz/s", &Parameters::frequency_rate, 40.0, 0.0, 10000.0,
         "largest rate of change of the beat frequency, Kf of eq. 17",
         "stated reason: crosses frequency_min to frequency_max in half a second"},
        {"amplitude_rate", "1/s", &Parameters::amplitude_rate, 2.0, 0.0, 1000.0,
         "largest rate of change of the amplitude factor, Ka of eq. 18",
         "stated reason: from full to the smallest amplitude in a quarter second"},
        {"stroke_plane_rate_deg", "deg/s", &Parameters::stroke_plane_rate_deg, 180.0, 0.0, 10000.0,
         "largest rate of change of the stroke plane angle, Ks of eq. 21",
         "stated reason: a 90 deg tilt in half a second, about twenty beats"},
        {"stroke_plane_min_deg", "deg", &Parameters::stroke_plane_min_deg, -40.0, -90.0, 135.0,
         "smallest forewing stroke plane angle (theta_min, eq. 21): strongest braking",
         "stated reason: tilts the thrust about 45 deg backwards, a hard brake"},
        {"stroke_plane_max_deg", "deg", &Parameters::stroke_plane_max_deg, 110.0, -90.0, 135.0,
         "largest forewing stroke plane angle (theta_max, eq. 21)",
         "stated reason: the hover gait trims at about 77 deg (docs/model.md); a third of a right angle more "
         "tilts its force well forward, a hard acceleration"},
        {"cruise_stroke_plane_deg", "deg", &Parameters::cruise_stroke_plane_deg, 62.0, -90.0, 135.0,
         "forewing stroke plane angle between control points in the forward gait: sets the cruising speed",
         "stated reason: about a metre a second in level flight (docs/steering.md), a patrolling pace"},
        {"hover_cruise_stroke_plane_deg", "deg", &Parameters::hover_cruise_stroke_plane_deg, 90.0, -90.0, 135.0,
         "the same in the hover gait, the stroke plane a run starts with from rest; between the gaits the travel "
         "stroke plane blends as the gait does",
         "stated reason: 13 deg forward of the hover gait's trim (77 deg): about a third of the weight forward, "
         "a brisk start"},
        {"anticipation_time", "s", &Parameters::anticipation_time, 0.25, 0.0, 10.0,
         "the controller steers height and position by where the dragonfly will be this far ahead "
         "(e - tau v - tau^2/2 a); 0 gives the paper's sign laws on the error alone",
         "stated reason: with the beat frequency, amplitude and stroke plane changing at a bounded rate "
         "(eq. 17, 18, 21), the sign law on the error alone cannot settle (it oscillates with growing "
         "swing); anticipating by tau gives a damping of 0.7 and about one second to settle"},
        {"altitude_band", "m", &Parameters::altitude_band, 0.05, 1e-6, 10.0,
         "within this predicted height error, eq. 17 and 18 change f and amp proportionally instead of at "
         "their full rates (sgn becomes a saturated ramp)",
         "stated reason: removes the chatter of a pure sign law, about a body length"},
        {"hold_band", "m", &Parameters::hold_band, 0.05, 1e-6, 10.0,
         "within this predicted distance error, eq. 21 tilts the stroke plane proportionally",
         "as altitude_band"},
        {"hold_bank_gain", "deg/m", &Parameters::hold_bank_gain, 150.0, 0.0, 1e6,
         "bank commanded per metre of sideways error anticipated (e - tau v) while holding a position",
         "stated reason: with bank giving g tan(bank) sideways, a natural frequency of 5 rad/s and a damping "
         "of 0.6 at anticipation_time 0.25 s"},
        {"control_rate", "Hz", &Parameters::control_rate, 1000.0, 1e-3, 1e9,
         "how often the pilot decides: its laws and mode changes are evaluated every 1 / control_rate "
         "(a whole number of steps, at least one) and the rates they set are held in between; the beat "
         "meter still reads every step",
         "stated reason: 24 decisions a beat at 41.5 Hz, on beat-averaged motion, act as if continuous (the "
         "steering tests hold at 750, 1000 and 2000 Hz and every step; at 500 Hz three fail: docs/steering.md); a "
         "dragonfly's own wing responses to the prey's image lag it by ca. 30 ms (Olberg et al. 2007, "
         "J. Comp. Physiol. A 193, 685), thirty times longer"},
        {"hover_settle_speed", "m/s", &Parameters::hover_settle_speed, 0.05, 0.0, 10.0,
         "a hover (and its duration) begins when the dragonfly is inside reach_radius and its beat-averaged "
         "speed, now and anticipated anticipation_time ahead, is below this",
         "stated reason: still to the eye, about a body length per second"},
        {"attempt_limit", "-", &Parameters::attempt_limit, 3.0, 1.0, 1000.0,
         "attempts at a control point before it is skipped: an attempt is a pass (closest approach within "
         "hover_radius, then leaving again) or a full circle turned without reaching it",
         "stated reason: a miss, a loop back and one more try", nullptr, 0, true},
        {"cruise_run_min", "m", &Parameters::cruise_run_min, 0.4, 0.01, 100.0,
         "h_min of eq. 22: shortest straight run between cruising sub-points (the length of a run)",
         "the paper: straight runs of tens of centimetres up to a few metres"},
        {"cruise_run_max", "m", &Parameters::cruise_run_max, 1.5, 0.01, 100.0,
         "h_max of eq. 22: longest straight run between cruising sub-points", "as cruise_run_min"},
        {"cruise_angle_min_deg", "deg", &Parameters::cruise_angle_min_deg, 20.0, 0.0, 89.0,
         "psi_min of eq. 23: smallest half apex angle of the cruising cone",
         "stated reason: every run visibly leaves the straight line"},
        {"cruise_angle_max_deg", "deg", &Parameters::cruise_angle_max_deg, 50.0, 0.0, 89.0,
         "psi_max of eq. 23: largest half apex angle of the cruising cone",
         "stated reason: zigzags, not loops: every run still gains on the target"},
        {"cruise_vertical_share", "-", &Parameters::cruise_vertical_share, 0.25, 0.0, 1.0,
         "how much of the cruising zigzag goes up and down (1: the paper's round cone, 0: level zigzag)",
         "stated reason: patrolling dragonflies hold their height; a round cone of 1.5 m runs dives into "
         "the ground"},
        {"perch_approach_distance", "m", &Parameters::perch_approach_distance, 0.2, 0.01, 100.0,
         "distance of the sub-point above a prone perch, or in front of a hanging one (paper 5.2)",
         "stated reason: five body lengths, room to brake"},
        {"perch_descent_speed", "m/s", &Parameters::perch_descent_speed, 0.1, 0.001, 10.0,
         "sinking speed onto a prone perch",
         "stated reason: settles onto the perch in a couple of seconds from perch_approach_distance"},
        {"perch_creep_speed", "m/s", &Parameters::perch_creep_speed, 0.1, 0.001, 10.0,
         "at the point in front of a hanging perch, the dragonfly starts creeping in once slower than this, and "
         "creeps in at this speed",
         "stated reason: slow, but not stopped: the paper's hanging approach does not halt in the air"},
        {"perch_grip_radius", "m", &Parameters::perch_grip_radius, 0.006, 1e-4, 1.0,
         "the legs take hold when the centre of mass comes this close to the perch point",
         "stated reason: within the reach of the legs of a 40 mm Sympetrum"},
        {"hanging_stroke_plane_min_deg", "deg", &Parameters::hanging_stroke_plane_min_deg, 60.0, -90.0, 135.0,
         "theta_min while creeping towards a hanging perch: larger than stroke_plane_min_deg, so that the creep "
         "brakes gently (paper 5.2: a larger theta_min than in hovering)",
         "stated reason: 17 deg behind the hover gait's trim (77 deg), about a third of the weight backwards: "
         "enough to keep to the creeping pace, never a hard stop"},
        {"hanging_pitch_deg", "deg", &Parameters::hanging_pitch_deg, 60.0, -90.0, 90.0,
         "body pitch of a dragonfly hanging from a perch: head up, the abdomen hanging below the legs' grip",
         "stated reason: hanging dragonflies hold their bodies steeply nose-up under the twig"},
        {"crab_rate_deg", "deg/s", &Parameters::crab_rate_deg, 30.0, 0.0, 720.0,
         "holding a point in wind, the held heading turns towards the side the sideways hold pushes, at this "
         "rate at a sideways error of hold_band or more: the dragonfly turns into a crosswind (crabs) and holds "
         "it with the stroke plane",
         "stated reason: slow next to the sideways hold (5 rad/s), so that the two do not fight; 90 deg in 3 s"},
        {"obstacle_clearance", "m", &Parameters::obstacle_clearance, 0.08, 1e-3, 10.0,
         "travelling, the dragonfly steers clear of obstacles (the scene's distance grid) once the free space "
         "ahead, beyond its wing tips, is less than this: a push away growing linearly as it shrinks (eq. 24's "
         "form), and the aim turned along the obstacle's surface",
         "stated reason: two body lengths, room to turn at the cruise speed within the look-ahead"},
        {"obstacle_look_ahead", "s", &Parameters::obstacle_look_ahead, 0.5, 0.0, 10.0,
         "how far ahead along its velocity the dragonfly looks for obstacles",
         "stated reason: about the time a 90 deg turn takes at eq. 19's rates, 45 cm at the cruise speed"},
        {"wind_ground_speed", "m/s", &Parameters::wind_ground_speed, 0.9, 0.05, 10.0,
         "travelling in wind, the ground speed aimed for along the way to the next point: the heading allows for "
         "the drift and the stroke plane tilts on from the cruise's by the airspeed needed beyond this (match it "
         "to the still-air speed of cruise_stroke_plane_deg); in still air the cruise stroke plane alone sets the "
         "speed",
         "flying insects hold their ground speed in wind (Kennedy 1940; David 1982, J. Comp. Physiol. 147, 485); "
         "0.9 m/s is the still-air speed at cruise_stroke_plane_deg (docs/steering.md)"},
        {"chase_stroke_plane_deg", "deg", &Parameters::chase_stroke_plane_deg, 75.0, -90.0, 135.0,
         "forewing stroke plane while chasing prey in the forward gait (in the hover gait, "
         "hover_cruise_stroke_plane_deg), as cruise_stroke_plane_deg sets the cruise",
         "stated reason: 1.5 m/s level (docs/steering.md), faster than the small flies dragonflies take "
         "(Drosophila fly about 0.5-1 m/s): a sally is a sprint"},
        {"prey_view_half_angle_deg", "deg", &Parameters::prey_view_half_angle_deg, 60.0, 0.0, 180.0,
         "half-angle of the cone in which a waiting dragonfly sees prey, round its view axis",
         "perching dragonflies take off for prey seen above and ahead, by the dorsal acute zone of the eye "
         "(Labhart & Nilsson 1995, J. Comp. Physiol. A 176, 437; Olberg et al. 2000, J. Comp. Physiol. A 186, "
         "155); stated reason for the width: from below the horizon to overhead"},
        {"prey_view_elevation_deg", "deg", &Parameters::prey_view_elevation_deg, 30.0, -90.0, 90.0,
         "elevation of the view axis above the heading", "as prey_view_half_angle_deg: the view looks up"},
        {"prey_detection_range", "m", &Parameters::prey_detection_range, 1.5, 0.0, 100.0,
         "prey farther than this is not seen",
         "stated reason: a 5 mm fly subtends 0.2 deg at 1.5 m, a fraction of a degree, near the resolution of "
         "the dorsal acute zone (Labhart & Nilsson 1995)"},
        {"navigation_gain", "-", &Parameters::navigation_gain, 3.0, 0.0, 20.0,
         "N of proportional navigation: the turn rate of the flight path is N times the turn rate of the line "
         "of sight to the prey (0: pure pursuit, heading at the prey)",
         "dragonflies steer to hold the prey's image still on the eye (Olberg et al. 2000) and lead it by "
         "internal models (Mischiati et al. 2015, Nature 517, 333): interception, for which proportional "
         "navigation is the classical law, N = 3 to 5 (Zarchan, Tactical and Strategic Missile Guidance); "
         "peregrines fly N = 2.6 (Brighton, Thomas & Taylor 2017, PNAS 114, 13495)"},
        {"catch_radius", "m", &Parameters::catch_radius, 0.01, 1e-4, 1.0,
         "the prey is caught when the centre of mass comes this close to it",
         "stated reason: a quarter of the body length, the reach of the legs' basket that takes the prey"},
    };
    std::vector<ParameterInfo> t = body;
    for (const ParameterInfo& row : gait_table()) t.push_back(row);
    t.insert(t.end(), rest.begin(), rest.end());
    for (const ParameterInfo& row : attitude_table()) t.push_back(row);
    return t;
}

}  // namespace

const std::vector<ParameterInfo>& parameter_table() {
    static const std::vector<ParameterInfo> table = make_table();
    return table;
}

const std::vector<SpeciesInfo>& species_table() {
    static const std::vector<SpeciesInfo> table = make_species_table();
    return table;
}

const ParameterInfo* find_parameter(const std::string& name) {
    for (const auto& info : parameter_table())
        if (name == info.name) return &info;
    return nullptr;
}

const SpeciesInfo* find_species(const std::string& name) {
    for (const auto& info : species_table())
        if (name == info.name) return &info;
    return nullptr;
}

double get(const Parameters& p, const ParameterInfo& info) { return p.*(info.member); }
void set(Parameters& p, const ParameterInfo& info, double value) { p.*(info.member) = value; }

Parameters species_parameters(const std::string& species) {
    const SpeciesInfo* s = find_species(species);
    if (!s) throw std::invalid_argument("unknown species '" + species + "'");
    Parameters p{};
    for (const auto& info : parameter_table()) set(p, info, info.default_value);
    for (int i = 0; i < s->override_count; ++i) {
        const ParameterInfo* info = find_parameter(s->overrides[i].name);
        set(p, *info, s->overrides[i].value);
    }
    return p;
}

std::string validate(const Parameters& p) {
    for (const auto& info : parameter_table()) {
        const double v = get(p, info);
        const std::string name = std::string(info.name) + ": ";
        if (!std::isfinite(v)) return name + "not a finite number";
        if (v < info.min_value || v > info.max_value) {
            char text[160];
            std::snprintf(text, sizeof text, "%g %s is out of range [%g, %g]", v, info.unit, info.min_value,
                          info.max_value);
            return name + text;
        }
        if ((info.integer || info.choices) && v != std::floor(v)) return name + "must be a whole number";
    }
    if (!(p.hover_radius > p.reach_radius))
        return "hover_radius: must be larger than reach_radius";
    if (!(p.frequency_min <= p.frequency_max))
        return "frequency_min: must not exceed frequency_max";
    if (p.frequency < p.frequency_min || p.frequency > p.frequency_max)
        return "frequency: must lie between frequency_min and frequency_max";
    if (p.amplitude < p.amplitude_min)
        return "amplitude: must not be below amplitude_min";
    // The body's three parts (inertia.cpp): the head, thorax and four wings
    // must leave the abdomen some mass and some length.
    if (!(1.0 - p.head_mass_share - p.thorax_mass_share - 4.0 * p.wing_mass_share > 0.0))
        return "head_mass_share: with thorax_mass_share and four wings of wing_mass_share it leaves the abdomen no mass";
    if (!(1.0 - p.head_length_share - p.thorax_length_share > 0.0))
        return "head_length_share: with thorax_length_share it leaves the abdomen no length";
    if (!(p.stroke_plane_min_deg <= p.stroke_plane_max_deg))
        return "stroke_plane_min_deg: must not exceed stroke_plane_max_deg";
    if (p.cruise_stroke_plane_deg < p.stroke_plane_min_deg || p.cruise_stroke_plane_deg > p.stroke_plane_max_deg)
        return "cruise_stroke_plane_deg: must lie between stroke_plane_min_deg and stroke_plane_max_deg";
    if (p.hover_cruise_stroke_plane_deg < p.stroke_plane_min_deg ||
        p.hover_cruise_stroke_plane_deg > p.stroke_plane_max_deg)
        return "hover_cruise_stroke_plane_deg: must lie between stroke_plane_min_deg and stroke_plane_max_deg";
    if (p.chase_stroke_plane_deg < p.stroke_plane_min_deg || p.chase_stroke_plane_deg > p.stroke_plane_max_deg)
        return "chase_stroke_plane_deg: must lie between stroke_plane_min_deg and stroke_plane_max_deg";
    if (p.hanging_stroke_plane_min_deg < p.stroke_plane_min_deg ||
        p.hanging_stroke_plane_min_deg > p.stroke_plane_max_deg)
        return "hanging_stroke_plane_min_deg: must lie between stroke_plane_min_deg and stroke_plane_max_deg";
    if (!(p.cruise_run_min <= p.cruise_run_max))
        return "cruise_run_min: must not exceed cruise_run_max";
    if (!(p.cruise_angle_min_deg <= p.cruise_angle_max_deg))
        return "cruise_angle_min_deg: must not exceed cruise_angle_max_deg";
    if (!(p.turn_rate_deg <= p.turn_rate_max_deg))
        return "turn_rate_deg: must not exceed turn_rate_max_deg";
    return {};
}

}  // namespace dragonfly
