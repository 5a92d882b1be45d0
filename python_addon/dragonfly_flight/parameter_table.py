"""Every flight parameter as the add-on shows it (no bpy here): a readable
name, the sub-panel it belongs to, the Blender subtype and unit it is edited
in, and the conversion between what Blender stores and the core's unit.

The core's table (dragonfly_core.parameter_list(), docs/parameters.md) is in
SI units with angles in degrees. Blender stores lengths in Blender units
(scale_length metres each), angles in radians, and shows both in the
scene's units; `to_core` and `to_blender` convert between the two, as
Blender's own unit display does (BKE_scene_unit_scale: lengths, speeds and
accelerations scale with scale_length, areas with its square, masses with
its cube).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from .core import dragonfly_core

# The sub-panels of the rig, in the order they are drawn. The core's table
# has no sections a user would recognise (its rows go body, aerodynamics,
# steering), so the grouping is this explicit map: what an animator reaches
# for together. Each sub-panel names the context its short labels leave out
# (in Stroke Plane, "Cruise" is the cruising stroke plane). The wing
# histories (56 Fourier coefficients) get two panels of their own, closed,
# because they are measured data rarely touched.
GROUPS = (
    ("BODY", "Body", "Mass, size and wing geometry: what a species sets"),
    ("BEAT", "Wings & Gait", "The beat at the start, its range, and which gait the wings beat"),
    ("STROKE_PLANE", "Stroke Plane", "The forewing stroke plane, which sets the speed: its angle between "
                                     "points, its limits and how fast it tilts"),
    ("STEERING", "Steering", "Turning, attitude limits, how fast the beat changes, and when a control point "
                             "counts as reached"),
    ("HOVER", "Hover", "Braking into a hover point and holding still there"),
    ("CRUISE", "Cruising", "The zigzag between distant points (eq. 22, 23), when Cruise is on"),
    ("PERCH", "Perching", "Approaching, landing on and hanging from perches"),
    ("SWARM", "Swarm", "Keeping clear of other dragonflies (eq. 24) and of obstacles"),
    ("HUNT", "Hunting", "Seeing prey from a perch and intercepting it"),
    ("ATTITUDE", "Attitude", "How the body turns (the paper's kinematic attitude, or from the wings' moments), "
                             "its mass distribution and the inner loop that steers it through the wings"),
    ("AERO", "Aerodynamics", "The air, gravity and the quasi-steady force model"),
    ("FORWARD_STROKE", "Forward Gait Strokes", "The forward gait's measured wing histories (Azuma et al. 1985)"),
    ("HOVER_STROKE", "Hover Gait Strokes", "The hover gait's measured wing histories (Wang & Russell 2007)"),
    ("OTHER", "Other", "Parameters of a newer core that this add-on does not know yet"),
)
GROUP_LABELS = {key: label for key, label, _ in GROUPS}

_MEMBERS = {
    "BODY": ("mass", "body_length", "fore_span", "hind_span", "fore_area", "hind_area", "span_point",
             "fore_root_x", "hind_root_x", "root_y", "root_z"),
    "BEAT": ("fore_stroke_plane_deg", "hind_stroke_plane_offset_deg", "hind_phase_deg", "frequency", "amplitude",
             "frequency_min", "frequency_max", "amplitude_min", "gait", "forward_gait_speed", "gait_rate",
             "hover_hind_phase_deg", "hover_hind_stroke_plane_offset_deg"),
    "STROKE_PLANE": ("cruise_stroke_plane_deg", "hover_cruise_stroke_plane_deg", "stroke_plane_min_deg",
                     "stroke_plane_max_deg", "stroke_plane_rate_deg"),
    "STEERING": ("reach_radius", "attempt_limit", "pitch_limit_deg", "bank_limit_deg", "turn_rate_deg",
                 "turn_rate_max_deg", "turn_exponent", "frequency_rate", "amplitude_rate", "anticipation_time",
                 "altitude_band", "control_rate"),
    "HOVER": ("hover_radius", "hover_settle_speed", "hold_band", "hold_bank_gain", "crab_rate_deg", "wind_ground_speed"),
    "CRUISE": ("cruise_run_min", "cruise_run_max", "cruise_angle_min_deg", "cruise_angle_max_deg",
               "cruise_vertical_share"),
    "PERCH": ("perch_approach_distance", "perch_descent_speed", "perch_creep_speed", "perch_grip_radius",
              "hanging_stroke_plane_min_deg", "hanging_pitch_deg"),
    "SWARM": ("avoid_radius", "avoid_side_share", "avoid_hold_share", "obstacle_clearance", "obstacle_look_ahead"),
    "HUNT": ("chase_stroke_plane_deg", "prey_view_half_angle_deg", "prey_view_elevation_deg", "prey_detection_range", "navigation_gain",
             "catch_radius"),
    "ATTITUDE": ("attitude_model", "head_mass_share", "thorax_mass_share", "wing_mass_share", "head_length_share",
                 "thorax_length_share", "head_width_share", "thorax_width_share", "abdomen_width_share",
                 "wing_mass_radius", "attitude_bandwidth_share", "attitude_damping", "roll_amplitude_limit",
                 "yaw_stroke_plane_limit_deg", "pitch_flap_limit_deg", "roll_feather_limit_deg"),
    "AERO": ("rho", "gravity", "force_fit", "hover_force_fit", "cfh", "wake_time_constant", "induced_power_factor"),
}
_GROUP_OF = {name: group for group, names in _MEMBERS.items() for name in names}

# Behaviour: what a behaviour preset may set (flight_presets.py); the body,
# the beat and the aerodynamics stay the species'.
BEHAVIOUR_GROUPS = ("STROKE_PLANE", "STEERING", "HOVER", "CRUISE", "PERCH", "SWARM")

# Full readable names (the property's name, in tooltips and searches) where
# the rule (drop _deg, words of the core's name, fore/hind -> forewing/
# hindwing) would not read well.
_NAMES = {
    "rho": "Air density", "cfh": "Hindwing inflow share", "root_y": "Wing root Y", "root_z": "Wing root Z",
    "fore_root_x": "Forewing root X", "hind_root_x": "Hindwing root X",
    "hind_stroke_plane_offset_deg": "Hindwing stroke plane offset", "hind_phase_deg": "Hindwing phase lead",
    "hover_hind_phase_deg": "Hover hindwing phase lead",
    "hover_hind_stroke_plane_offset_deg": "Hover hindwing stroke plane offset",
    "hover_radius": "Hover brake radius", "cruise_angle_min_deg": "Cruise cone angle min",
    "cruise_angle_max_deg": "Cruise cone angle max", "hanging_stroke_plane_min_deg": "Hanging stroke plane min",
}
_WORDS = {"fore": "forewing", "hind": "hindwing"}

# The label in the panel, where the full name is too long for the sidebar's
# label column at its default width (about 14 characters with the unit): the
# sub-panel says the rest.
_SHORT = {
    "fore_span": "Fore span", "hind_span": "Hind span", "fore_area": "Fore area", "hind_area": "Hind area",
    "fore_root_x": "Fore root X", "hind_root_x": "Hind root X", "root_y": "Root Y", "root_z": "Root Z",
    "fore_stroke_plane_deg": "Stroke plane", "hind_stroke_plane_offset_deg": "Hind offset",
    "hind_phase_deg": "Hind lead", "forward_gait_speed": "Forward from", "hover_hind_phase_deg": "Hover lead",
    "hover_hind_stroke_plane_offset_deg": "Hover offset", "cruise_stroke_plane_deg": "Cruise",
    "hover_cruise_stroke_plane_deg": "Hover cruise", "stroke_plane_min_deg": "Braking limit",
    "stroke_plane_max_deg": "Thrust limit", "stroke_plane_rate_deg": "Tilt rate", "turn_rate_max_deg": "Max turn",
    "frequency_rate": "Beat rate", "amplitude_rate": "Amplitude", "anticipation_time": "Anticipation",
    "control_rate": "Decisions",
    "altitude_band": "Height band", "hold_bank_gain": "Bank gain", "hover_radius": "Brake radius",
    "hover_settle_speed": "Settle speed", "attempt_limit": "Attempts", "cruise_run_min": "Run min",
    "cruise_run_max": "Run max", "cruise_angle_min_deg": "Cone min", "cruise_angle_max_deg": "Cone max",
    "cruise_vertical_share": "Vertical share", "perch_approach_distance": "Approach",
    "perch_descent_speed": "Descent speed", "perch_creep_speed": "Creep speed", "perch_grip_radius": "Grip radius",
    "hanging_stroke_plane_min_deg": "Hanging brake", "hanging_pitch_deg": "Hanging pitch",
    "avoid_side_share": "Swerve share", "avoid_hold_share": "Hold share", "rho": "Air", "cfh": "Hind inflow",
    "force_fit": "Forward fit",
    "hover_force_fit": "Hover fit", "wake_time_constant": "Wake time", "induced_power_factor": "Induced power",
    "gait_rate": "Gait rate",
    "attitude_model": "Model", "head_mass_share": "Head mass", "thorax_mass_share": "Thorax mass",
    "wing_mass_share": "Wing mass", "head_length_share": "Head length", "thorax_length_share": "Thorax length",
    "head_width_share": "Head width", "thorax_width_share": "Thorax width", "abdomen_width_share": "Abdomen width",
    "wing_mass_radius": "Wing mass at", "attitude_bandwidth_share": "Bandwidth", "attitude_damping": "Damping",
    "roll_amplitude_limit": "Roll limit", "yaw_stroke_plane_limit_deg": "Yaw limit",
    "pitch_flap_limit_deg": "Pitch limit", "roll_feather_limit_deg": "Feather limit",
    "crab_rate_deg": "Crab rate", "wind_ground_speed": "Wind speed", "prey_view_half_angle_deg": "View cone",
    "prey_view_elevation_deg": "View elevation", "prey_detection_range": "Sight range",
    "navigation_gain": "Nav gain", "catch_radius": "Catch radius", "chase_stroke_plane_deg": "Chase",
    "obstacle_clearance": "Obstacle gap", "obstacle_look_ahead": "Look ahead",
}

# The wing histories: (hover_)(fore|hind)_(flap|feather)_(mean|aN|pN)_deg,
# drawn under a heading per wing and angle ("Forewing flapping").
_HARMONIC = re.compile(r"^(hover_)?(fore|hind)_(flap|feather)_(mean|a(\d)|p(\d))_deg$")


def _full_name(name):
    if name in _NAMES:
        return _NAMES[name]
    words = []
    for word in name.removesuffix("_deg").split("_"):
        if re.fullmatch(r"[ap]\d", word):
            words += ["amplitude" if word[0] == "a" else "phase", word[1]]
        else:
            words.append(_WORDS.get(word, word))
    return " ".join(words).capitalize()


def _harmonic_short(m):
    term = m.group(4)
    if term == "mean":
        return "Mean"
    return f"{'Amplitude' if term[0] == 'a' else 'Phase'} {term[1]}"


def _harmonic_heading(m):
    return f"{_WORDS[m.group(2)].capitalize()} {'flapping' if m.group(3) == 'flap' else 'feathering'}"


# unit -> (subtype, unit, power of the length in it, shown after the label
# when Blender has no unit for it). Angles are ANGLE: stored in radians,
# shown in the scene's rotation unit. A rate is shown in the unit of what
# changes, "/s" after its label (Blender has no angular or frequency rates):
# "Turn rate (/s)  120°".
_UNITS = {
    "m": ("DISTANCE", "LENGTH", 1, ""),
    "m^2": ("NONE", "AREA", 2, ""),
    "m/s": ("NONE", "VELOCITY", 1, ""),
    "m/s^2": ("NONE", "ACCELERATION", 1, ""),
    "kg": ("NONE", "MASS", 3, ""),  # Blender scales a mass with the volume
    "s": ("TIME_ABSOLUTE", "TIME_ABSOLUTE", 0, ""),
    "Hz": ("NONE", "FREQUENCY", 0, ""),
    "deg": ("ANGLE", "ROTATION", 0, ""),
    "deg/s": ("ANGLE", "ROTATION", 0, "/s"),
    "deg/m": ("ANGLE", "ROTATION", 0, "/m"),  # per metre of error, whatever the scene's units
    "kg/m^3": ("NONE", "NONE", 0, "kg/m³"),
    "Hz/s": ("NONE", "FREQUENCY", 0, "/s"),
    "1/s": ("NONE", "NONE", 0, "/s"),
    "-": ("NONE", "NONE", 0, ""),
    "choice": ("NONE", "NONE", 0, ""),
}

# Counts, edited as whole numbers (the core takes them as numbers).
_INTEGERS = ("attempt_limit",)


@dataclass(frozen=True)
class ParameterView:
    name: str  # the core's name
    full_name: str  # readable: "Cruise stroke plane", the Blender property's name
    label: str  # what the panel shows, in the context of its sub-panel: "Cruise"
    heading: str  # the heading it is drawn under in its sub-panel ("Forewing flapping"), or ""
    group: str  # one of GROUPS
    kind: str  # "FLOAT", "INT" or "CHOICE"
    subtype: str  # the Blender property's subtype
    unit: str  # the Blender property's unit
    length_power: int  # stored = core / scale_length ** length_power
    suffix: str  # a unit Blender cannot show, for the label
    degrees: bool  # stored in radians, the core's value in degrees
    default: object
    minimum: float | None
    maximum: float | None
    choices: tuple
    meaning: str
    core_unit: str

    @property
    def scaled(self):
        """Whether the stored value depends on the scene's unit scale."""
        return self.length_power != 0

    @property
    def text(self):
        """The label with the unit Blender cannot show: "Turn rate (/s)"."""
        return f"{self.label} ({self.suffix})" if self.suffix else self.label

    def to_core(self, stored, scale_length=1.0):
        """The core's value of what Blender stores (scale_length: metres per Blender unit)."""
        if self.kind == "CHOICE":
            return stored
        value = math.degrees(stored) if self.degrees else float(stored)
        return value * scale_length ** self.length_power

    def to_blender(self, core_value, scale_length=1.0):
        """What Blender stores for the core's value."""
        if self.kind == "CHOICE":
            return core_value
        value = float(core_value) / scale_length ** self.length_power
        if self.degrees:
            value = math.radians(value)
        return round(value) if self.kind == "INT" else value


def _view(row):
    name, unit = row["name"], row["unit"]
    harmonic = _HARMONIC.match(name)
    full_name = _full_name(name)
    if harmonic:
        group = "HOVER_STROKE" if harmonic.group(1) else "FORWARD_STROKE"
        label, heading = _harmonic_short(harmonic), _harmonic_heading(harmonic)
    else:
        group = _GROUP_OF.get(name, "OTHER")
        label, heading = _SHORT.get(name, full_name), ""
    subtype, blender_unit, power, suffix = _UNITS.get(unit, ("NONE", "NONE", 0, unit))
    if "choices" in row:
        kind = "CHOICE"
    elif name in _INTEGERS:
        kind = "INT"
    else:
        kind = "FLOAT"
    if kind == "FLOAT" and unit == "-" and row.get("min", -1.0) >= 0.0 and row.get("max") == 1.0:
        subtype = "FACTOR"  # a share: a slider
    return ParameterView(name=name, full_name=full_name, label=label, heading=heading, group=group, kind=kind,
                         subtype=subtype, unit=blender_unit, length_power=power, suffix=suffix,
                         degrees=subtype == "ANGLE", default=row["default"], minimum=row.get("min"),
                         maximum=row.get("max"), choices=tuple(row.get("choices", ())), meaning=row["meaning"],
                         core_unit=unit)


VIEWS = tuple(_view(row) for row in dragonfly_core.parameter_list())
BY_NAME = {v.name: v for v in VIEWS}


def views_of(group):
    """The parameters of a sub-panel: in the order of its map (the most used
    first), then in the core's table order."""
    order = _MEMBERS.get(group, ())
    members = [v for v in VIEWS if v.group == group]
    return tuple(sorted(members, key=lambda v: order.index(v.name) if v.name in order else len(order)))


def behaviour_names():
    return tuple(v.name for v in VIEWS if v.group in BEHAVIOUR_GROUPS)


_SPECIES_CACHE = {}


def species_values(species):
    """The species' full parameter set (the core's units); cached, as the table is fixed."""
    if species not in _SPECIES_CACHE:
        try:
            _SPECIES_CACHE[species] = dict(dragonfly_core.species_parameters(species))
        except ValueError:  # a species this core does not know (a file from elsewhere)
            return dict(dragonfly_core.species_parameters())
    return _SPECIES_CACHE[species]
