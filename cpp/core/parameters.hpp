// Per-dragonfly parameters: immutable during a simulation, like MuJoCo's
// mjModel. Every parameter has a name, a unit, a meaning, a default and the
// source of that default, all in one table (parameters.cpp); species presets
// override a few of them, each override with its own source.
//
// Values are SI; angles are degrees here (their names end in _deg), exactly
// as published, and are converted to radians once, when the derived models
// are built (DragonflyModel, PilotModel).
#pragma once

#include <string>
#include <vector>

namespace dragonfly {

enum class ForceFit { Dickinson1999 = 0, Wang2004 = 1, Azuma1985 = 2 };

// Which wing histories drive the wings (wing_kinematics.hpp): the forward
// gait, the hover gait, or a blend of them the pilot chooses (auto).
enum class GaitChoice { Auto = 0, Forward = 1, Hover = 2 };

struct Parameters {
    // environment and body
    double mass, rho, gravity, body_length;
    // wings: morphology
    double fore_span, hind_span, fore_area, hind_area, span_point;
    double fore_root_x, hind_root_x, root_y, root_z;
    // wings: kinematics (Azuma 1985 histories, mean + 3 harmonics each)
    double fore_stroke_plane_deg, hind_stroke_plane_offset_deg;
    double hind_phase_deg, frequency, amplitude;
    double frequency_min, frequency_max, amplitude_min;
    double fore_flap_mean_deg, fore_flap_a1_deg, fore_flap_p1_deg, fore_flap_a2_deg,
        fore_flap_p2_deg, fore_flap_a3_deg, fore_flap_p3_deg;
    double hind_flap_mean_deg, hind_flap_a1_deg, hind_flap_p1_deg, hind_flap_a2_deg,
        hind_flap_p2_deg, hind_flap_a3_deg, hind_flap_p3_deg;
    double fore_feather_mean_deg, fore_feather_a1_deg, fore_feather_p1_deg,
        fore_feather_a2_deg, fore_feather_p2_deg, fore_feather_a3_deg, fore_feather_p3_deg;
    double hind_feather_mean_deg, hind_feather_a1_deg, hind_feather_p1_deg,
        hind_feather_a2_deg, hind_feather_p2_deg, hind_feather_a3_deg, hind_feather_p3_deg;
    // wings: the hover gait (Wang & Russell 2007 histories), and the blend
    double gait;  // a GaitChoice, stored as its index
    double forward_gait_speed, gait_rate;
    double hover_hind_phase_deg, hover_hind_stroke_plane_offset_deg;
    double hover_fore_flap_mean_deg, hover_fore_flap_a1_deg, hover_fore_flap_p1_deg, hover_fore_flap_a2_deg,
        hover_fore_flap_p2_deg, hover_fore_flap_a3_deg, hover_fore_flap_p3_deg;
    double hover_hind_flap_mean_deg, hover_hind_flap_a1_deg, hover_hind_flap_p1_deg, hover_hind_flap_a2_deg,
        hover_hind_flap_p2_deg, hover_hind_flap_a3_deg, hover_hind_flap_p3_deg;
    double hover_fore_feather_mean_deg, hover_fore_feather_a1_deg, hover_fore_feather_p1_deg,
        hover_fore_feather_a2_deg, hover_fore_feather_p2_deg, hover_fore_feather_a3_deg, hover_fore_feather_p3_deg;
    double hover_hind_feather_mean_deg, hover_hind_feather_a1_deg, hover_hind_feather_p1_deg,
        hover_hind_feather_a2_deg, hover_hind_feather_p2_deg, hover_hind_feather_a3_deg, hover_hind_feather_p3_deg;
    // aerodynamics and wake
    double force_fit;        // a ForceFit, stored as its index so the table stays uniform: the forward gait's
    double hover_force_fit;  // a ForceFit: the hover gait's
    double cfh, wake_time_constant, induced_power_factor;
    // steering, behaviour and swarm (docs/steering.md; the paper's sections 4 to 6)
    double pitch_limit_deg, bank_limit_deg;
    double reach_radius, hover_radius, avoid_radius;
    double turn_rate_deg, turn_rate_max_deg, turn_exponent;
    double frequency_rate, amplitude_rate, stroke_plane_rate_deg;
    double stroke_plane_min_deg, stroke_plane_max_deg, cruise_stroke_plane_deg, hover_cruise_stroke_plane_deg;
    double anticipation_time, altitude_band, hold_band, hold_bank_gain, control_rate;
    double hover_settle_speed, attempt_limit;
    double cruise_run_min, cruise_run_max, cruise_angle_min_deg, cruise_angle_max_deg, cruise_vertical_share;
    double perch_approach_distance, perch_descent_speed, perch_creep_speed, perch_grip_radius, hanging_stroke_plane_min_deg;
    double hanging_pitch_deg;
    double avoid_side_share, avoid_hold_share;
    // attitude (attitude_table.cpp): kinematic (the paper's) or dynamic (torques), the body's
    // mass distribution, and the inner loop that steers the dynamic attitude through the wings
    double attitude_model;  // an AttitudeModel, stored as its index
    double head_mass_share, thorax_mass_share, wing_mass_share;
    double head_length_share, thorax_length_share, head_width_share, thorax_width_share, abdomen_width_share;
    double wing_mass_radius;
    double attitude_bandwidth_share, attitude_damping;
    double roll_amplitude_limit, yaw_stroke_plane_limit_deg, pitch_flap_limit_deg, roll_feather_limit_deg;
    // wind and prey (docs/steering.md, "Wind", "Prey")
    double crab_rate_deg, wind_ground_speed, chase_stroke_plane_deg;
    double obstacle_clearance, obstacle_look_ahead;
    double prey_view_half_angle_deg, prey_view_elevation_deg, prey_detection_range, navigation_gain, catch_radius;
};

struct ParameterInfo {
    const char* name;
    const char* unit;
    double Parameters::*member;
    double default_value;
    double min_value;   // inclusive bounds that keep the model meaningful
    double max_value;
    const char* meaning;
    const char* source;
    const char* const* choices = nullptr;  // non-null: value is an index into this list
    int choice_count = 0;
    bool integer = false;
};

struct SpeciesOverride {
    const char* name;
    double value;
    const char* source;
};

struct SpeciesInfo {
    const char* name;
    const char* description;
    const SpeciesOverride* overrides;
    int override_count;
};

const std::vector<ParameterInfo>& parameter_table();
const std::vector<SpeciesInfo>& species_table();

// nullptr when unknown.
const ParameterInfo* find_parameter(const std::string& name);
const SpeciesInfo* find_species(const std::string& name);

// The defaults of a species (throws std::invalid_argument for an unknown one).
Parameters species_parameters(const std::string& species);

// Checks every value against its bounds and the cross-parameter rules
// (e.g. hover_radius > reach_radius). Returns an empty string when valid,
// otherwise "name: problem".
std::string validate(const Parameters& p);

double get(const Parameters& p, const ParameterInfo& info);
void set(Parameters& p, const ParameterInfo& info, double value);

inline ForceFit force_fit(const Parameters& p) { return static_cast<ForceFit>(static_cast<int>(p.force_fit)); }
inline ForceFit hover_force_fit(const Parameters& p) {
    return static_cast<ForceFit>(static_cast<int>(p.hover_force_fit));
}
inline GaitChoice gait_choice(const Parameters& p) { return static_cast<GaitChoice>(static_cast<int>(p.gait)); }

// The rows of the table for the wing histories of both gaits and the gait's
// own parameters (gait_table.cpp), and the species presets (species.cpp).
std::vector<ParameterInfo> gait_table();
std::vector<ParameterInfo> attitude_table();  // attitude_table.cpp
std::vector<SpeciesInfo> make_species_table();

constexpr const char* kDefaultSpecies = "sympetrum_frequens";

}  // namespace dragonfly
