// The batched step (batch.hpp) gives each lane the scalar step's bits: the
// kernels of every instruction set this processor runs against
// evaluate_forces() on random states of mixed species and force fits, and
// whole worlds (pilots, mixed species, a batch that does not fill, the
// dynamic attitude's fallback) with the batch off and on, on 1 and 2
// threads.
#include "batch_checks.hpp"

using namespace dragonfly;
using namespace dragonfly::batch_checks;

TEST(Batch, EveryKernelGivesEachLaneTheScalarBits) {
    const std::vector<WindField> air = airs();
    std::vector<DragonflyModel> models;
    LaneModels lanes;
    for (int l = 0; l < kBatchLanes; ++l) {
        models.push_back(lane_model(l));
        fill_lane_model(lanes, l, models.back());
    }
    std::mt19937_64 rng(14);
    for (int round = 0; round < 400; ++round) {
        DragonflyState states[kBatchLanes];
        LaneStates in;
        for (int l = 0; l < kBatchLanes; ++l) {
            states[l] = random_state(rng, models[l], round + l);
            pack_lane(in, l, states[l]);
        }
        const WindField* wind = round % 5 == 0 ? nullptr : &air[round % 4];
        const double time = 0.01 * round;
        for (BatchArch arch : archs_here()) {
            LaneForces out;
            batch_kernels(arch).forces(lanes, in, out, wind, time);
            keep_angular_velocity(in, out);
            for (int l = 0; l < kBatchLanes; ++l) {
                ForceEvaluation scalar, batched;
                evaluate_forces(models[l], states[l], scalar, wind, time);
                unpack_lane(out, l, batched);
                expect_same(scalar, batched, std::string(batch_arch_name(arch)) + " round " +
                                                 std::to_string(round) + " lane " + std::to_string(l));
            }
            // advance() under those forces, from the same states.
            constexpr double kStep = 1.0 / 12000.0;
            batch_kernels(arch).advance(lanes, in, out, kStep);
            for (int l = 0; l < kBatchLanes; ++l) {
                DragonflyState scalar = states[l], batched = states[l];
                ForceEvaluation eval;
                evaluate_forces(models[l], scalar, eval, wind, time);
                advance(models[l], scalar, eval, kStep);
                unpack_lane_state(in, l, batched);
                expect_same(scalar, batched, std::string(batch_arch_name(arch)) + " advance, round " +
                                                 std::to_string(round) + " lane " + std::to_string(l));
            }
            for (int l = 0; l < kBatchLanes; ++l) pack_lane(in, l, states[l]);  // for the next arch
        }
        if (HasFailure()) break;  // one round's report is enough
    }
}

namespace {

// Eleven dragonflies (a batch of eight and one of three), of all three
// species and their own overrides: open loop, on routes, one tethered, one
// in the dynamic attitude (stepped alone).
Scene mixed_scene() {
    Scene s;
    s.duration = 0.12;
    s.fps = 240.0;
    s.seed = 3;
    for (int i = 0; i < 11; ++i) {
        DragonflySetup d;
        d.name = "d" + std::to_string(i);
        d.species = kSpecies[i % 3];
        d.position = Vec3(0.4 * i, 0.1 * (i % 4), 1.0);
        d.velocity = Vec3(i % 3 == 0 ? 1.5 : 0.0, 0.0, 0.0);
        if (i % 4 == 1) d.overrides.push_back({"force_fit", 1.0});
        if (i % 4 == 2) d.overrides.push_back({"hover_force_fit", 2.0});
        if (i % 2 == 1) {
            d.route.push_back({RouteKind::Waypoint, d.position + Vec3(1.0, 0.3, 0.2), std::nullopt, PerchStyle::None});
            d.route.push_back({RouteKind::Hover, d.position + Vec3(0.3, -0.2, 0.0), 0.05, PerchStyle::None});
        }
        if (i == 4) d.tethered = true;
        if (i == 7) d.overrides.push_back({"attitude_model", 1.0});
        s.dragonflies.push_back(d);
    }
    return s;
}

}  // namespace

TEST(Batch, AWorldRecordsTheSameBitsWithTheBatchOffAndOn) {
    Scene windy = mixed_scene();
    windy.wind.velocity = Vec3(0.4, 0.2, 0.0);
    windy.wind.gust_intensity = 0.3;
    windy.wind.sources.push_back({Vec3(2.0, 0.0, 1.0), Vec3(0.0, -0.8, 0.0), 1.0, 1.0, WindShape::Sphere});
    for (const Scene& scene : {mixed_scene(), windy}) expect_same_runs(scene);
}

TEST(Batch, TheEnvironmentSwitchNamesTheKernel) {
    Scene scene = mixed_scene();
    setenv("DRAGONFLY_SIMD", "off", 1);
    EXPECT_STREQ(World(scene, 1).simd(), "off");
    setenv("DRAGONFLY_SIMD", "scalar", 1);
    EXPECT_STREQ(World(scene, 1).simd(), "scalar");
    scene.dragonflies.resize(1);  // a single dragonfly steps alone
    EXPECT_STREQ(World(scene, 1).simd(), "off");
    unsetenv("DRAGONFLY_SIMD");
}
