#include "start.hpp"

#include "attitude_trim.hpp"
#include "trim.hpp"

namespace dragonfly {

namespace {

template <typename T>
void append(std::string& key, const T& value) {
    key.append(reinterpret_cast<const char*>(&value), sizeof value);
}

}  // namespace

void StartCache::start(const DragonflyModel& model, DragonflyState& state, bool trimmed, const WindField* wind) {
    // Everything the trim and the settled wake depend on, byte for byte
    // (Parameters and the drive are plain doubles: no padding).
    std::string key;
    append(key, model.params);
    append(key, model.thrust_blend);
    append(key, state.body.velocity);
    append(key, state.body.attitude);
    append(key, state.body.angular_velocity);
    append(key, state.drive);
    append(key, trimmed);
    append(key, state.tethered);
    if (wind) append(key, wind->mean());
    for (const auto& [k, found] : starts_) {
        if (k != key) continue;
        apply(found, state);
        return;
    }
    const bool dynamic = model.attitude == AttitudeModel::Dynamic;
    if (trimmed) {
        const Trim t = find_trim(model, state, wind);
        state.drive.stroke_plane = t.stroke_plane;
        state.drive.frequency = t.frequency;
        state.drive.amplitude = t.amplitude;
    }
    settle_wake(model, state, wind);
    Start found{};
    if (dynamic && !state.tethered) {
        // The attitude's trim and probes fly in still air: moving through it
        // at the velocity less the start's air (uniform, as the trim above
        // takes it), which the velocity gets back after.
        if (wind) state.body.velocity -= wind->mean();
        trim_attitude(model, state, trimmed, model.dt);
        found.authority = measure_authority(model, state);
        found.angular_momentum = glm::transpose(glm::mat3_cast(state.body.attitude)) * state.angular_momentum;
        found.held_pitch_moment = held_pitch_moment(model, state, state.pitch_trim);
        if (wind) state.body.velocity += wind->mean();
    }
    found.velocity = state.body.velocity;
    found.drive = state.drive;
    for (int w = 0; w < kWingCount; ++w) {
        found.filtered_thrust[w] = state.filtered_thrust[w];
        found.asymmetry[w] = state.asymmetry[w];
    }
    found.pitch_trim = state.pitch_trim;
    starts_.emplace_back(std::move(key), found);
    apply(found, state);
}

void StartCache::apply(const Start& found, DragonflyState& state) {
    state.body.velocity = found.velocity;
    state.drive = found.drive;
    for (int w = 0; w < kWingCount; ++w) {
        state.filtered_thrust[w] = found.filtered_thrust[w];
        state.asymmetry[w] = found.asymmetry[w];
        state.asymmetry_rate[w] = WingAsymmetry{};
    }
    state.pitch_trim = found.pitch_trim;
    state.authority = found.authority;
    state.angular_momentum = glm::mat3_cast(state.body.attitude) * found.angular_momentum;
    state.held_pitch_moment = found.held_pitch_moment;
    state.trimmed_beat = state.drive.beats;  // the first retrim at the next beat
}

}  // namespace dragonfly
