#include "world.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <limits>
#include <thread>

#include "avoidance.hpp"
#include "batch.hpp"
#include "envelope.hpp"
#include "message.hpp"
#include "swarm.hpp"
#include "start.hpp"
#include "worker_pool.hpp"

namespace dragonfly {

namespace {

// A dragonfly of the world. Its models are the world's (ModelCache): shared
// by every dragonfly of the same parameters, they stay in the cache, and a
// swarm's per-dragonfly memory is what changes (in a swarm larger than the
// caches each block reads it from memory).
struct Dragonfly {
    const DragonflyModel* model = nullptr;
    const PilotModel* pilot_model = nullptr;  // a pilot flies the route, if there is one
    PilotState pilot;
    Neighbours around;  // what the others do to its pilot, as of the last snapshot
    long decision_steps = 1;  // the pilot decides every this many steps (control_rate)
    long left_envelope = -1;  // the step after which its state left the envelope (envelope.hpp), or -1
    RoutePlan plan;
    DragonflyState state;  // (what a block reads of it, up to `tethered`, follows the above in memory)
    ForceEvaluation eval;
    std::vector<PilotEvent> events;
};

// What a worker steps at a time: one dragonfly, or a batch of up to
// kBatchLanes whose forces one kernel evaluates (batch.hpp).
struct Unit {
    int count = 1;
    std::size_t index[kBatchLanes] = {};
    std::shared_ptr<const LaneModels> models;  // a batch's lanes (shared by alike batches); none: stepped alone
    bool dynamic = false;  // a batch in the dynamic attitude (every lane's)
};

// The models of a scene's dragonflies, built once per distinct parameter set
// (building one tabulates each wing's sweep over the gait blend: about a
// millisecond, which a thousand alike would spend a thousand times).
class ModelCache {
public:
    // (Its probes batched with `kernels`: the world's, which outlive it.)
    const DragonflyModel& build(const Parameters& params, double dt, const BatchKernels* kernels) {
        for (const DragonflyModel& m : models_)
            if (std::memcmp(&m.params, &params, sizeof params) == 0) return m;
        models_.push_back(DragonflyModel::build(params, dt));
        models_.back().kernels = kernels;
        return models_.back();
    }
    // The pilot of these parameters in this world's air and among its obstacles.
    const PilotModel& pilot(const Parameters& params, const WindField& air, const ObstacleGrid& obstacles) {
        for (const auto& [key, p] : pilots_)
            if (std::memcmp(&key, &params, sizeof params) == 0) return p;
        PilotModel p = PilotModel::build(params);
        p.in_wind = !air.still();
        p.air = &air;
        if (!obstacles.empty()) p.obstacles = &obstacles;
        pilots_.emplace_back(params, p);
        return pilots_.back().second;
    }

private:
    std::deque<DragonflyModel> models_;  // one dt per scene: the parameters are the key
    std::deque<std::pair<Parameters, PilotModel>> pilots_;
};

// Asks for the cache lines [p, p + bytes) lies on (a hint; no effect on results).
void prefetch(const void* p, std::size_t bytes) {
    const std::uintptr_t first = reinterpret_cast<std::uintptr_t>(p) & ~std::uintptr_t{63};
    const std::uintptr_t last = reinterpret_cast<std::uintptr_t>(p) + bytes;  // (one past)
    for (std::uintptr_t at = first; at < last; at += 64) __builtin_prefetch(reinterpret_cast<const void*>(at));
}

}  // namespace

struct World::Impl {
    std::vector<DragonflySetup> setups;
    std::vector<MovingTarget> tracks;  // the scene's moving targets, which plans follow
    ObstacleGrid obstacles;            // the scene's; the pilots steer clear of it
    ModelCache models;  // the dragonflies' (each points into it)
    std::vector<Dragonfly> flies;
    WindField wind;  // the scene's air; still, the aerodynamics skips it
    double dt;
    long step = 0;
    bool decided = false;  // the current step's decision is taken
    double avoid_cell = 0.0;
    // The neighbour snapshot, double-buffered: the block reads one while its
    // units write the next block's entries into the other as they finish.
    struct Snapshot {
        std::vector<Vec3> positions;         // for the grid
        std::vector<RoutePoint> route_points;  // what each holds or flies to
    };
    Snapshot snapshots[2];
    int current = 0;  // the snapshot this block reads
    NeighbourGrid grid;
    bool perching = false;            // more than one dragonfly, and a perch on some route
    std::vector<PerchClaim> claims;   // who uses which perch, as of the snapshot
    int threads = 1;
    std::unique_ptr<WorkerPool> pool;
    BatchArch arch = BatchArch::Off;
    BatchKernels kernels;  // none: every dragonfly stepped alone
    std::vector<Unit> units;  // every dragonfly in exactly one

    bool avoiding() const { return avoid_cell > 0.0 && flies.size() > 1; }

    long next_at = -1;  // the step whose entries the other snapshot holds, written by the units' blocks
    std::atomic<bool> any_left{false};  // a dragonfly has left the envelope (check_envelope() looks)

    // Dragonfly i's entry of a neighbour snapshot: where it is, what it holds or flies to.
    void snap(Snapshot& into, std::size_t i) const {
        const Dragonfly& d = flies[i];
        into.positions[i] = d.state.body.position;
        into.route_points[i] = d.pilot_model ? route_point(d.plan, d.pilot) : RoutePoint{};
    }

    // The neighbour snapshot and the perch claims, at the start of each block.
    // A block that ended here has written each of its dragonflies' entries
    // into the other snapshot while they were in the cache (step_unit):
    // that one is read now; otherwise they are taken now.
    void take_snapshot() {
        if (step % kStepsPerBlock != 0) return;
        if (avoiding()) {
            if (next_at == step) {
                current = 1 - current;
            } else {
                for (std::size_t i = 0; i < flies.size(); ++i) snap(snapshots[current], i);
            }
            grid.build(snapshots[current].positions, avoid_cell);
        }
        if (perching) list_claims();
    }

    // What the neighbours do to the unit's pilots (eq. 24, 25) for the block
    // that starts at this step, from the snapshot: at the start of the
    // unit's block, in the same dispatch to the workers as its steps (a
    // dispatch of its own cost the two threads a wake-up more each block).
    void avoid(const Unit& u) {
        if (step % kStepsPerBlock != 0 || !avoiding()) return;
        for (int l = 0; l < u.count; ++l) {
            Dragonfly& d = flies[u.index[l]];
            if (!d.pilot_model) continue;
            const Snapshot& now = snapshots[current];
            const Avoidance a =
                avoidance(grid, now.positions, now.route_points, static_cast<int>(u.index[l]), d.model->params);
            d.around.push = a.push;
            d.around.displacement = a.displacement;
            d.around.displaced = a.displacement != Vec3(0.0);
            d.around.crowded_target = a.crowded ? d.pilot.target : -1;
        }
    }

    // Every dragonfly waiting for, landing on or sitting on a perch (the
    // capacity is reserved for all: no allocation).
    void list_claims() {
        claims.clear();
        for (std::size_t i = 0; i < flies.size(); ++i) {
            const Dragonfly& d = flies[i];
            if (!d.pilot_model) continue;
            const PilotState& p = d.pilot;
            const int id = static_cast<int>(i);
            const Vec3* perch = p.target < static_cast<int>(d.plan.targets.size()) ? &d.plan.targets[p.target].position
                                                                                  : nullptr;
            switch (p.mode) {
                case PilotMode::Wait: claims.push_back({*perch, PerchUse::Waiting, p.mode_start, id}); break;
                case PilotMode::Descend:
                case PilotMode::Creep: claims.push_back({*perch, PerchUse::Landing, p.mode_start, id}); break;
                // A perched dragonfly holds the perch where it sits (a moving
                // perch moves on without it).
                case PilotMode::Perched:
                case PilotMode::TakeOff:
                    claims.push_back({d.state.body.position, PerchUse::Perched, p.mode_start, id});
                    break;
                default:
                    // Just taken off: the perch is not free until it is clear of it.
                    if (p.has_left_perch) claims.push_back({p.left_perch, PerchUse::Perched, p.mode_start, id});
            }
        }
    }

    // The pilot's part of a decision: its controls for this instant, in force.
    void steer(std::size_t i, long k) {
        Dragonfly& d = flies[i];
        if (!d.pilot_model) return;
        if (k % kStepsPerBlock == 0 && !d.plan.tracked.empty()) follow_targets(d.plan, tracks, k * dt);
        // The pilot decides at its control_rate and its rates hold in between
        // (advance() turns the body under them, its angular velocity
        // following); the beat meter reads every step.
        if (d.state.controls && k % d.decision_steps != 0) {
            measure_beat(d.pilot.meter, d.state.body, d.state.drive, k * dt);
            return;
        }
        const Controls* last = d.state.controls ? &*d.state.controls : nullptr;
        const Controls c = pilot_update(*d.pilot_model, d.plan, d.state.body, d.state.drive, last, d.pilot, k * dt,
                                        d.decision_steps * dt, d.events, d.around);
        take_controls(d.state, c);
    }

    void decide(std::size_t i, long k, StepObserver* observer) {
        Dragonfly& d = flies[i];
        steer(i, k);
        evaluate_forces(*d.model, d.state, d.eval, wind.still() ? nullptr : &wind, k * dt);
        if (observer) observer->observe(i, k, d.state, d.eval, mode(i));
    }

    // The forces of a batch's lanes at step k (a lane no dragonfly fills
    // computes lane 0's again, unread), from its dragonflies' states.
    void evaluate_unit(const Unit& u, long k, LaneStates& in, LaneForces& out) {
        for (int l = 0; l < kBatchLanes; ++l) {
            const DragonflyState& state = flies[u.index[l < u.count ? l : 0]].state;
            pack_lane(in, l, state);
            if (u.dynamic) pack_rigid_lane(in, l, state);
        }
        const WindField* air = wind.still() ? nullptr : &wind;
        if (u.dynamic) return kernels.dynamic_forces(*u.models, in, out, air, k * dt);
        kernels.forces(*u.models, in, out, air, k * dt);
        keep_angular_velocity(in, out);
    }

    // A lane's forces into its dragonfly, shown to the observer.
    void take_forces(const Unit& u, int l, const LaneForces& out, long k, StepObserver* observer) {
        Dragonfly& d = flies[u.index[l]];
        unpack_lane(out, l, d.eval);
        if (u.dynamic) unpack_rigid_lane(out, l, d.eval);
        if (observer) observer->observe(u.index[l], k, d.state, d.eval, mode(u.index[l]));
    }

    // decide() for a batch (World::decide()): the pilots one by one, the
    // forces of all together; step_batch() packs them again for the step.
    void decide(const Unit& u, long k, StepObserver* observer) {
        for (int l = 0; l < u.count; ++l) steer(u.index[l], k);
        LaneStates in;
        LaneForces out{};  // (the dynamic kernel leaves the kinematic angles)
        evaluate_unit(u, k, in, out);
        for (int l = 0; l < u.count; ++l) take_forces(u, l, out, k, observer);
    }

    // step_unit() of a batch in the dynamic attitude: the forces of all its
    // lanes together every step, each dragonfly's advance() (the rigid body,
    // and the inner loop, which sets the wings' asymmetries for the next
    // step) and decisions alone, as a dragonfly stepped alone takes them.
    void step_rigid_batch(const Unit& u, long from, long to, bool decided, StepObserver* observer) {
        bool active[kBatchLanes] = {};
        int flying = u.count;
        for (int l = 0; l < u.count; ++l) active[l] = true;
        LaneStates in;
        LaneForces out{};
        for (long k = from; k < to && flying > 0; ++k) {
            if (k > from || !decided) {
                for (int l = 0; l < u.count; ++l)
                    if (active[l]) steer(u.index[l], k);
                evaluate_unit(u, k, in, out);
                for (int l = 0; l < u.count; ++l)
                    if (active[l]) take_forces(u, l, out, k, observer);
            }
            for (int l = 0; l < u.count; ++l) {
                if (!active[l]) continue;
                Dragonfly& d = flies[u.index[l]];
                advance(*d.model, d.state, d.eval, dt);
                if (!inside_envelope(d.state)) {
                    d.left_envelope = k;
                    any_left.store(true, std::memory_order_relaxed);
                    active[l] = false;
                    --flying;
                }
            }
        }
    }

    // Steps [from, to) of one unit (the block of step()): each dragonfly
    // decides and advances until it leaves the envelope, then steps no
    // further (the block ends with the run).
    void step_unit(const Unit& u, long from, long to, bool decided, StepObserver* observer) {
        if (!u.models) {
            Dragonfly& d = flies[u.index[0]];
            for (long k = from; k < to; ++k) {
                if (k > from || !decided) decide(u.index[0], k, observer);
                advance(*d.model, d.state, d.eval, dt);
                if (!inside_envelope(d.state)) {
                    d.left_envelope = k;
                    any_left.store(true, std::memory_order_relaxed);
                    break;
                }
            }
        } else if (u.dynamic) {
            step_rigid_batch(u, from, to, decided, observer);
        } else {
            step_batch(u, from, to, decided, observer);
        }
        // The next block's snapshot entries (take_snapshot), while this
        // unit's dragonflies are in the cache.
        if (to % kStepsPerBlock == 0 && avoiding())
            for (int l = 0; l < u.count; ++l) snap(snapshots[1 - current], u.index[l]);
    }

    // Whether the pilot acts at step k, so that the dragonfly's
    // DragonflyState must be its lane's: it decides, or (at a block's start)
    // its plan follows its moving targets.
    bool steers(const Dragonfly& d, long k) const {
        return d.pilot_model && (!d.state.controls || k % d.decision_steps == 0 ||
                                 (k % kStepsPerBlock == 0 && !d.plan.tracked.empty()));
    }

    // Asks for what a unit's block reads of its dragonflies (avoid(), the
    // first decisions, the lanes' packing), all at once: in a swarm larger
    // than the caches each would otherwise miss one after the other, the
    // pilots waiting on memory in turn. for_each() asks for the next unit's
    // while the worker steps this one. (A hint: no effect on results.)
    void prefetch_unit(const Unit& u) const {
        for (int l = 0; l < u.count; ++l) {
            const Dragonfly& d = flies[u.index[l]];
            // Its pilot, neighbours, plan and the state's flight part, one run of memory.
            const char* start = reinterpret_cast<const char*>(&d);
            prefetch(start, static_cast<std::size_t>(reinterpret_cast<const char*>(&d.state.tethered) - start));
            prefetch(&d.eval, sizeof(ForceEvaluation));  // written at the block's end
            if (d.pilot.target < static_cast<int>(d.plan.targets.size()))
                prefetch(&d.plan.targets[d.pilot.target], sizeof(Target));
        }
    }

    // The first step from k on at which steers(d, .) holds: k itself, or the
    // pilot's next decision (a plan follows its moving targets only at a
    // block's first step, and a block ends at the next block's); never
    // without a pilot. (One division a decision, not one a step.)
    long next_steer(const Dragonfly& d, long k) const {
        if (!d.pilot_model) return std::numeric_limits<long>::max();
        if (steers(d, k)) return k;
        return (k / d.decision_steps + 1) * d.decision_steps;
    }

    // step_unit() of a batch. Its lanes stay packed from step to step: a
    // lane is unpacked into its dragonfly only when its pilot decides, the
    // observer looks at it, it leaves the envelope, or the block ends. In
    // between, the kernels turn it under the held controls, and a completed
    // beat is counted and read by the beat meter from the lanes.
    void step_batch(const Unit& u, long from, long to, bool decided, StepObserver* observer) {
        bool active[kBatchLanes] = {}, fresh[kBatchLanes] = {}, watched[kBatchLanes] = {};
        // Of each lane, the next step its pilot acts at and the next the
        // observer wants (World::decide() took and showed `from`'s).
        long acts[kBatchLanes], wanted[kBatchLanes];
        int flying = u.count;
        const long first = decided ? from + 1 : from;
        for (int l = 0; l < u.count; ++l) {
            active[l] = fresh[l] = true;
            acts[l] = next_steer(flies[u.index[l]], first);
            wanted[l] = observer ? observer->next_wanted(u.index[l], first) : std::numeric_limits<long>::max();
        }
        LaneStates in;
        LaneForces out;
        for (int l = 0; l < kBatchLanes; ++l) {
            const Dragonfly& d = flies[u.index[l < u.count ? l : 0]];
            pack_lane(in, l, d.state);
            if (decided) pack_lane_forces(out, l, d.eval);  // World::decide() took this instant's decision
        }
        bool computed = false;  // the forces of the last step are in `out` (not only a decision's)
        for (long k = from; k < to && flying > 0; ++k) {
            computed = k > from || !decided;
            if (computed) {
                for (int l = 0; l < u.count; ++l) {
                    if (!active[l]) continue;
                    Dragonfly& d = flies[u.index[l]];
                    const bool decides = acts[l] == k;
                    watched[l] = wanted[l] == k;
                    if ((decides || watched[l]) && !fresh[l]) unpack_lane_state(in, l, d.state);
                    fresh[l] = fresh[l] || decides || watched[l];
                    if (decides) {
                        steer(u.index[l], k);
                        pack_lane(in, l, d.state);
                        acts[l] = next_steer(d, k + 1);
                    }
                }
                kernels.forces(*u.models, in, out, wind.still() ? nullptr : &wind, k * dt);
                keep_angular_velocity(in, out);
                for (int l = 0; l < u.count; ++l) {
                    if (!active[l] || !watched[l]) continue;
                    Dragonfly& d = flies[u.index[l]];
                    unpack_lane(out, l, d.eval);
                    observer->observe(u.index[l], k, d.state, d.eval, mode(u.index[l]));
                    wanted[l] = observer->next_wanted(u.index[l], k + 1);
                }
            }
            kernels.advance(*u.models, in, out, dt);
            for (int l = 0; l < u.count; ++l) {
                if (!active[l]) continue;
                Dragonfly& d = flies[u.index[l]];
                fresh[l] = false;
                if (in.wrapped[l] != 0.0) {  // a beat completed: counted, and read by the meter at the next instant
                    in.wrapped[l] = 0.0;
                    ++d.state.drive.beats;
                    if (d.pilot_model)
                        measure_beat(d.pilot.meter, lane_position(in, l), lane_velocity(in, l), in.beat_phase[l],
                                     (k + 1) * dt);
                }
                if (!lane_inside_envelope(in, l)) {
                    unpack_lane_state(in, l, d.state);
                    if (computed) unpack_lane(out, l, d.eval);
                    d.left_envelope = k;
                    any_left.store(true, std::memory_order_relaxed);
                    active[l] = false;
                    --flying;
                }
            }
        }
        // The block's end: every dragonfly's state and its last forces.
        for (int l = 0; l < u.count; ++l) {
            if (!active[l]) continue;
            Dragonfly& d = flies[u.index[l]];
            unpack_lane_state(in, l, d.state);
            if (computed && !watched[l]) unpack_lane(out, l, d.eval);
        }
    }

    // The units: dragonflies the batch covers (batchable()) in batches of
    // kBatchLanes in the order of the scene, one attitude model to a batch,
    // a last batch of each of what is left (one alone steps alone), the
    // others one by one.
    void make_units() {
        units.clear();
        Unit batches[2];  // kinematic, dynamic: the one being filled
        // Batches whose lanes are alike (a swarm of one species) share one
        // LaneModels, which then stays in the cache from unit to unit (ten
        // thousand dragonflies' own would be 13 MB, read every block).
        std::vector<std::shared_ptr<const LaneModels>> distinct;
        auto close = [&](Unit& batch) {
            const bool dynamic = batch.dynamic;
            if (batch.count >= 2) {
                std::shared_ptr<LaneModels> lanes(new LaneModels());  // zeroed, padding too: compared below
                for (int l = 0; l < kBatchLanes; ++l)
                    fill_lane_model(*lanes, l, *flies[batch.index[l < batch.count ? l : 0]].model);
                for (const auto& seen : distinct)
                    if (std::memcmp(seen.get(), lanes.get(), sizeof(LaneModels)) == 0) {
                        batch.models = seen;
                        break;
                    }
                if (!batch.models) {
                    batch.models = lanes;
                    if (distinct.size() < 16) distinct.push_back(lanes);  // a few kinds; beyond them, each its own
                }
                units.push_back(std::move(batch));
            } else if (batch.count == 1) {
                Unit one;
                one.index[0] = batch.index[0];
                units.push_back(std::move(one));
            }
            batch = Unit();
            batch.count = 0;
            batch.dynamic = dynamic;
        };
        for (int b = 0; b < 2; ++b) {
            batches[b].count = 0;
            batches[b].dynamic = b == 1;
        }
        for (std::size_t i = 0; i < flies.size(); ++i) {
            const DragonflyModel& model = *flies[i].model;
            if (kernels.forces && batchable(model)) {
                Unit& batch = batches[model.attitude == AttitudeModel::Dynamic ? 1 : 0];
                batch.index[batch.count++] = i;
                if (batch.count == kBatchLanes) close(batch);
            } else {
                Unit one;
                one.index[0] = i;
                units.push_back(std::move(one));
            }
        }
        for (Unit& batch : batches) close(batch);
    }

    // Stops the run (SceneError) when a dragonfly has left the physical
    // envelope (envelope.hpp), naming it, the time and what went wrong.
    void check_envelope() const {
        if (!any_left.load(std::memory_order_relaxed)) return;
        for (std::size_t i = 0; i < flies.size(); ++i) {
            if (flies[i].left_envelope < 0) continue;
            const std::string problem = envelope_problem(flies[i].state);
            char at[48];
            std::snprintf(at, sizeof at, "%.4g", (flies[i].left_envelope + 1) * dt);
            throw SceneError("dragonflies[" + std::to_string(i) + "] ('" + printable(setups[i].name) + "'): at t = " +
                             at + " s " + problem +
                             ": the flight became unstable (check its params: mass, wing areas, frequencies) "
                             "and nothing was recorded");
        }
    }

    FlightMode mode(std::size_t i) const {
        return flies[i].pilot_model ? flight_mode(flies[i].pilot.mode) : FlightMode::Flying;
    }

    // job(u) for every unit. Each worker has its share of the units, the
    // same every block (so that its dragonflies stay in its core's caches),
    // and takes it unit by unit (a unit's block is some 30 us: the atomic
    // costs nothing beside it); a worker done with its own share takes the
    // units left of the others', so a thread the system descheduled holds
    // up the block by one unit, not by its whole share.
    // (Each dragonfly's block depends only on its own state and the
    // snapshot: the result is the same whichever thread takes it.)
    struct alignas(64) Share {
        std::atomic<std::size_t> next{0};
        std::size_t end = 0;
    };
    std::unique_ptr<Share[]> shares;  // one per worker

    template <typename Job>
    void for_each(Job&& job) {
        const std::size_t n = units.size();
        if (threads == 1) {
            if (n > 0) prefetch_unit(units[0]);
            for (std::size_t i = 0; i < n; ++i) {
                if (i + 1 < n) prefetch_unit(units[i + 1]);
                job(units[i]);
            }
            return;
        }
        const std::size_t t = static_cast<std::size_t>(threads);
        if (!shares) shares.reset(new Share[t]);
        for (std::size_t s = 0; s < t; ++s) {
            shares[s].next.store(n * s / t, std::memory_order_relaxed);
            shares[s].end = n * (s + 1) / t;
        }
        pool->run([&](int worker) {
            bool first = true;
            for (std::size_t k = 0; k < t; ++k) {
                Share& share = shares[(static_cast<std::size_t>(worker) + k) % t];
                for (;;) {
                    const std::size_t i = share.next.fetch_add(1, std::memory_order_relaxed);
                    if (i >= share.end) break;
                    if (first) prefetch_unit(units[i]);
                    first = false;
                    if (i + 1 < share.end) prefetch_unit(units[i + 1]);
                    job(units[i]);
                }
            }
        });
    }
};

World::World(const Scene& scene, int threads) : impl_(new Impl) {
    if (threads < 0 || threads > kMaxThreads)
        throw SceneError("threads: " + std::to_string(threads) + " is out of range [0, " + std::to_string(kMaxThreads) +
                         "] (0: one per core)");
    validate_scene(scene);
    Impl& w = *impl_;
    w.setups = scene.dragonflies;
    w.tracks = scene.targets;
    w.dt = scene.dt;
    w.wind = WindField(scene.wind, scene.seed);
    w.obstacles = scene.obstacles;
    w.arch = batch_arch_from_environment();
    w.kernels = batch_kernels(w.arch);  // (the starts' probes use them too)
    const std::size_t n = w.setups.size();
    w.flies.resize(n);
    StartCache starts;
    std::size_t planned = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const DragonflySetup& s = w.setups[i];
        Dragonfly& d = w.flies[i];
        const Parameters params = s.parameters();
        d.model = &w.models.build(params, w.dt, &w.kernels);
        // Each dragonfly draws from its own stream of the scene's seed.
        Random rng(scene.seed, i);
        try {
            d.plan = plan_dragonfly(s, w.tracks, params, rng, scene.duration);
        } catch (const SceneError& e) {
            throw SceneError("dragonflies[" + std::to_string(i) + "]." + e.what());
        }
        planned += d.plan.targets.size();
        if (planned > kMaxScenePlanPoints)
            throw SceneError("dragonflies[" + std::to_string(i) + "].route: the plans of the dragonflies so far have " +
                             std::to_string(planned) + " points, more than " + std::to_string(kMaxScenePlanPoints) +
                             " (fewer dragonflies cruising, or shorter routes)");
        d.state.body.position = s.position;
        d.state.body.velocity = s.velocity;
        d.state.body.attitude = s.attitude;
        // In wind it starts in the gait and trim of its speed through the air
        // at its centre at t = 0, held steady (a gust's own instant is not
        // worth a trim of its own).
        const WindField start_air = WindField::constant(w.wind.velocity(s.position, 0.0));
        const double airspeed = glm::length(start_air.still() ? s.velocity : s.velocity - start_air.mean());
        d.state.drive = initial_drive(*d.model, airspeed);
        d.state.tethered = s.tethered;
        // A piloted dragonfly starts in the trim of where it is (at rest
        // hovering in the hover gait, flying in the trim of its velocity);
        // every one with its wake settled.
        starts.start(*d.model, d.state, !s.route.empty(), start_air.still() ? nullptr : &start_air);
        if (!s.route.empty()) {
            d.pilot_model = &w.models.pilot(params, w.wind, w.obstacles);
            d.state.body.angles = angles_from_attitude(d.state.body.attitude);
            d.pilot = pilot_start(d.plan, d.state.body, d.state.drive, d.events);
            d.decision_steps = std::max(1L, std::lround(1.0 / (params.control_rate * w.dt)));
            w.avoid_cell = std::max(w.avoid_cell, params.avoid_radius);
            for (const RouteItem& item : s.route) w.perching = w.perching || item.kind == RouteKind::Perch;
        }
    }
    w.perching = w.perching && n > 1;
    w.claims.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
        w.flies[i].around.queue = {w.perching ? &w.claims : nullptr, static_cast<int>(i)};
    for (Impl::Snapshot& shot : w.snapshots) {
        shot.positions.resize(n);
        shot.route_points.resize(n);
    }
    // More threads than twice the cores (or 8) would only wait for each
    // other, and their stacks would crowd a limited address space.
    const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const int useful = std::max(8, 2 * cores);
    w.threads = std::max(1, std::min({threads > 0 ? threads : cores, useful, static_cast<int>(n)}));
    w.pool.reset(new WorkerPool(w.threads));
    w.threads = w.pool->size();  // fewer when the system would not start them all
    w.make_units();
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

std::size_t World::size() const { return impl_->flies.size(); }
int World::threads() const { return impl_->threads; }
const char* World::simd() const {
    for (const Unit& u : impl_->units)
        if (u.models) return batch_arch_name(impl_->arch);
    return "off";  // no batch: every dragonfly steps alone
}
double World::dt() const { return impl_->dt; }
long World::step_count() const { return impl_->step; }
double World::time() const { return impl_->step * impl_->dt; }

void World::step(long n, StepObserver* observer) {
    Impl& w = *impl_;
    const long end = w.step + n;
    while (w.step < end) {
        const long from = w.step, to = std::min(end, (from / kStepsPerBlock + 1) * kStepsPerBlock);
        const bool decided = w.decided;
        if (!decided) w.take_snapshot();
        w.for_each([&](const Unit& u) {
            if (!decided) w.avoid(u);
            w.step_unit(u, from, to, decided, observer);
        });
        if (to % kStepsPerBlock == 0) w.next_at = to;
        w.step = to;
        w.decided = false;
        w.check_envelope();
    }
}

void World::decide(StepObserver* observer) {
    Impl& w = *impl_;
    if (w.decided) return;
    w.take_snapshot();
    w.for_each([&](const Unit& u) {
        w.avoid(u);
        if (!u.models) return w.decide(u.index[0], w.step, observer);
        w.decide(u, w.step, observer);
    });
    w.decided = true;
}

const DragonflySetup& World::setup(std::size_t i) const { return impl_->setups[i]; }
const DragonflyState& World::state(std::size_t i) const { return impl_->flies[i].state; }
const ForceEvaluation& World::forces(std::size_t i) const { return impl_->flies[i].eval; }
FlightMode World::mode(std::size_t i) const { return impl_->mode(i); }
const RoutePlan& World::plan(std::size_t i) const { return impl_->flies[i].plan; }
const std::vector<PilotEvent>& World::events(std::size_t i) const { return impl_->flies[i].events; }

}  // namespace dragonfly
