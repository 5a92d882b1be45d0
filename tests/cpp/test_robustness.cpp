// Never wrong silently (issue 11), in the core: messages that stay one
// printable line, a pool that runs with the threads it could start, a run
// that stops when its state leaves the physical envelope, defined
// arithmetic for absurd inputs, and a seeded fuzz of the scene reader whose
// every outcome is a one-line SceneError or a finite recording.
#include <chrono>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <random>
#include <system_error>

#include "budget.hpp"
#include "fast_math.hpp"
#include "message.hpp"
#include "simulation.hpp"
#include "swarm.hpp"
#include "worker_pool.hpp"
#include "world.hpp"

using namespace dragonfly;

namespace {

bool one_printable_line(const std::string& s) {
    for (unsigned char c : s)
        if (c < 0x20 || c == 0x7F) return false;
    return first_unprintable(s) < 0;
}

Scene hover_scene(int dragonflies, double duration) {
    Scene s;
    s.duration = duration;
    s.fps = 100.0;
    for (int i = 0; i < dragonflies; ++i) {
        DragonflySetup d;
        d.name = "d" + std::to_string(i);
        d.position = Vec3(0.3 * i, 0.0, 1.0);
        d.route.push_back(RouteItem{RouteKind::Hover, Vec3(0.3 * i, 0.4, 1.1), 0.1, PerchStyle::None});
        s.dragonflies.push_back(d);
    }
    return s;
}

}  // namespace

TEST(Message, EscapesControlCharactersAndBytesThatAreNotUtf8) {
    EXPECT_EQ(printable("a\nb\tc"), "a\\nb\\tc");
    EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
    EXPECT_EQ(printable("caf\xC3\xA9"), "caf\xC3\xA9");                // é stays
    EXPECT_EQ(printable("\xED\xA0\x80"), "\\xED\\xA0\\x80");            // a surrogate's bytes
    EXPECT_EQ(printable("\xC0\xAF"), "\\xC0\\xAF");                     // an overlong '/'
    EXPECT_EQ(printable("\xE2\x80\xA8x"), "\\u2028x");                 // a line separator
    EXPECT_EQ(printable("\xC2\x85"), "\\x85");                          // NEL, a C1 control
    EXPECT_EQ(printable(std::string(100, 'x'), 10), "xxxxxxxxxx... (90 more)");
}

TEST(Message, ASceneErrorIsOneShortLineWhateverItQuotes) {
    const SceneError e("dragonflies[0].name: '" + std::string(1 << 20, '\n') + "' problem");
    const std::string what = e.what();
    EXPECT_TRUE(one_printable_line(what));
    EXPECT_LT(what.size(), 1000u);
    EXPECT_EQ(what.substr(0, 22), "dragonflies[0].name: '");
    EXPECT_EQ(what.substr(what.size() - 9), "' problem");
}

TEST(WorkerPool, RunsWithTheThreadsItCouldStartAndNeverHangs) {
    for (int allowed : {0, 1, 3}) {
        int started = 0;
        const ThreadStarter limited = [&](std::function<void()> body) {
            if (started == allowed) throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again));
            ++started;
            return std::thread(std::move(body));
        };
        WorkerPool pool(8, limited);
        EXPECT_EQ(pool.size(), allowed + 1);
        std::vector<std::atomic<int>> ran(8);
        for (int round = 0; round < 50; ++round) pool.run([&](int w) { ran[w]++; });
        for (int w = 0; w < 8; ++w) EXPECT_EQ(ran[w].load(), w < allowed + 1 ? 50 : 0) << allowed << " " << w;
    }
}

// The workers spin a while for the next job before they sleep, and run()
// for the last worker before it sleeps: jobs that follow each other at once
// (the spin), after pauses longer than the spin (the workers asleep), and
// jobs whose other workers take longer than it (run() asleep) each run
// exactly once on every worker, and what a job wrote is seen after run().
TEST(WorkerPool, EveryJobRunsOnceOnEveryWorkerWhetherTheyWaitedSpinningOrAsleep) {
    WorkerPool pool(3);
    ASSERT_EQ(pool.size(), 3);
    std::vector<long> done(3, 0);  // plain longs: run() must order the workers' writes before its return
    long expected = 0;
    for (int round = 0; round < 5000; ++round) {
        const bool slow = round % 500 == 250;
        pool.run([&](int w) {
            if (slow && w > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
            done[w] += round;
        });
        expected += round;
        if (round % 500 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        for (int w = 0; w < 3; ++w) ASSERT_EQ(done[w], expected) << "round " << round << ", worker " << w;
    }
}

TEST(World, ThreadsOutOfRangeAreRefused) {
    EXPECT_THROW(World(hover_scene(1, 0.1), -1), SceneError);
    EXPECT_THROW(World(hover_scene(1, 0.1), kMaxThreads + 1), SceneError);
    EXPECT_EQ(World(hover_scene(3, 0.1), 1000).threads(), 3);  // never more than dragonflies
}

TEST(World, ARunThatLeavesTheEnvelopeStopsNamingTheDragonflyAndTheTime) {
    Scene s = hover_scene(2, 0.5);
    s.dragonflies[1].overrides.push_back({"mass", 1e-7});  // lift a thousand times the weight
    s.dragonflies[1].route.clear();                         // open loop: nothing takes power off
    try {
        simulate(s);
        FAIL() << "the run went on";
    } catch (const SceneError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("dragonflies[1] ('d1'): at t = ", 0), 0u) << what;
        EXPECT_TRUE(one_printable_line(what));
    }
}

TEST(FastMath, SinCosOfAbsurdAnglesIsDefined) {
    // NaN and 1e30 took the quadrant's cast to long out of range (UBSan).
    const fast::SinCos nan = fast::sincos(std::nan(""));
    EXPECT_TRUE(std::isnan(nan.sin) && std::isnan(nan.cos));
    const fast::SinCos big = fast::sincos(1e30);
    EXPECT_EQ(big.sin, std::sin(1e30));
    EXPECT_EQ(big.cos, std::cos(1e30));
    // Below the switch the fast path is as before: within 2^-52 of libm.
    for (double x : {0.3, -2.0, 100.0, 1e6})
        EXPECT_NEAR(fast::sincos(x).sin, std::sin(x), 1e-12 * std::max(1.0, std::fabs(x)));
}

TEST(Swarm, NeighboursOfCoordinatesFarOutAreDefined) {
    std::vector<Vec3> at = {Vec3(1e19, 0, 0), Vec3(-1e300, 1e300, 0), Vec3(std::nan(""), 0, 0), Vec3(0, 0, 1)};
    NeighbourGrid grid;
    grid.build(at, 0.5);
    int found = 0;
    grid.for_each_near(Vec3(0, 0, 1), 0.5, [&](int) { ++found; });
    EXPECT_EQ(found, 1);
}

TEST(Budget, NamesTheFieldAndRefusesBeforeAllocating) {
    Scene s = hover_scene(1, 3600.0);
    s.fps = 12000.0;
    Budget b;
    b.memory_available = 8e9;
    const std::string problem = check_budget(s, b);
    EXPECT_EQ(problem.rfind("fps: 3600 s at 12000 fps for 1 dragonfly", 0), 0u) << problem;
    // 43.2 million samples x 240 bytes (232 recorded per dragonfly, 8 of time)
    EXPECT_NEAR(run_bytes(s), 43200001.0 * 241.0 + kBytesPerDragonfly, 1.0);
    b.memory_available = 20e9;
    EXPECT_EQ(check_budget(s, b), "");
}

// The fuzz: documents built at random from a scene's field names and
// values of every type and size, and mutated good scenes.
namespace {

Value random_value(std::mt19937_64& rng, int depth);

Value random_number(std::mt19937_64& rng) {
    static const double pool[] = {0.0, -0.0, 1.0, -1.0, 0.5, 24.0, 1e-20, 1e-7, 1e6, 1e19, 1e300, -1e300,
                                  HUGE_VAL, -HUGE_VAL, std::nan(""), 5000.0, 0.1, 3.0};
    if (rng() % 4 == 0) {
        const bool negative = rng() % 2;
        const std::uint64_t magnitude = rng();
        return Value::of_integer(negative, magnitude, rng() % 2, (negative ? -1.0 : 1.0) * static_cast<double>(magnitude));
    }
    return Value::of_number(pool[rng() % (sizeof pool / sizeof pool[0])]);
}

Value random_string(std::mt19937_64& rng) {
    static const char* pool[] = {"", "a", "waypoint", "hover", "perch", "prone", "hanging", "sympetrum_frequens",
                                 "mass", "a\n", "\xED\xA0\x80", "\xFF", "forward", "auto", "prey", "curve",
                                 "float32", "sphere", "tube"};
    std::string s = pool[rng() % (sizeof pool / sizeof pool[0])];
    if (rng() % 8 == 0) s += std::string(rng() % 300, static_cast<char>(rng() % 256));
    return Value::of_string(s);
}

Value random_value(std::mt19937_64& rng, int depth) {
    static const char* keys[] = {"version", "seed", "duration", "fps", "dt", "dragonflies", "targets", "name",
                                 "position", "velocity", "heading_deg", "pitch_deg", "bank_deg", "attitude",
                                 "species", "params", "tethered", "cruise", "route", "kind", "duration", "style",
                                 "target", "time", "start_delay", "route_offset", "mass", "frequency", "x\ny",
                                 "precision", "wind", "gust_intensity", "sources", "obstacles", "cell", "dims",
                                 "values", "loop", "points", "normal"};
    switch (depth > 4 ? rng() % 4 : rng() % 7) {
        case 0: return Value::null();
        case 1: return Value::of_bool(rng() % 2);
        case 2: return random_number(rng);
        case 3: return random_string(rng);
        case 4: {
            Value a = Value::array();
            const int n = static_cast<int>(rng() % 5);
            for (int i = 0; i < n; ++i) a.items.push_back(random_value(rng, depth + 1));
            return a;
        }
        default: {
            Value o = Value::object();
            const int n = static_cast<int>(rng() % 6);
            for (int i = 0; i < n; ++i)
                o.members.emplace_back(keys[rng() % (sizeof keys / sizeof keys[0])], random_value(rng, depth + 1));
            return o;
        }
    }
}

Value good_document() {
    Value d = Value::object();
    d.members.emplace_back("name", Value::of_string("a"));
    Value p = Value::array();
    for (double x : {0.0, 0.0, 1.0}) p.items.push_back(Value::of_number(x));
    d.members.emplace_back("position", p);
    Value item = Value::object();
    item.members.emplace_back("kind", Value::of_string("hover"));
    Value q = p;
    q.items[0] = Value::of_number(0.3);
    item.members.emplace_back("position", q);
    Value route = Value::array();
    route.items.push_back(item);
    d.members.emplace_back("route", route);
    Value doc = Value::object();
    doc.members.emplace_back("version", Value::of_number(1));
    doc.members.emplace_back("duration", Value::of_number(0.05));
    doc.members.emplace_back("fps", Value::of_number(24));
    Value flies = Value::array();
    flies.items.push_back(d);
    doc.members.emplace_back("dragonflies", flies);
    return doc;
}

// Replaces one value somewhere in v (its own path picked at random).
void mutate(Value& v, std::mt19937_64& rng) {
    std::vector<Value*> all;
    std::vector<Value*> stack = {&v};
    while (!stack.empty()) {
        Value* x = stack.back();
        stack.pop_back();
        all.push_back(x);
        for (auto& item : x->items) stack.push_back(&item);
        for (auto& m : x->members) stack.push_back(&m.second);
    }
    *all[rng() % all.size()] = random_value(rng, 3);
}

}  // namespace

TEST(SceneFuzz, EveryDocumentIsAOneLineErrorOrAFiniteRun) {
    std::mt19937_64 rng(20261212);
    int ran = 0, refused = 0;
    for (int trial = 0; trial < 6000; ++trial) {
        Value doc = trial % 3 == 0 ? random_value(rng, 0) : good_document();
        if (trial % 3 != 0) mutate(doc, rng);
        try {
            const Scene s = parse_scene(doc);
            // (A valid scene of minutes is run only up to its budget check:
            // the fuzz is of inputs, and has seconds.)
            if (s.duration * static_cast<double>(s.dragonflies.size()) > 0.2) {
                EXPECT_EQ(check_budget(s).find('\n'), std::string::npos);
                ++ran;
                continue;
            }
            RunOptions o;
            o.threads = 1;
            const Recording r = simulate(s, o);
            for (double x : r.position) ASSERT_TRUE(std::isfinite(x)) << trial;
            for (double x : r.quaternion) ASSERT_TRUE(std::isfinite(x)) << trial;
            ++ran;
        } catch (const SceneError& e) {
            ASSERT_TRUE(one_printable_line(e.what())) << trial << ": " << e.what();
            ASSERT_LT(std::string(e.what()).size(), 1000u) << trial;
            ++refused;
        }
    }
    EXPECT_GT(ran, 100);  // the mutations keep many scenes valid: the runs are fuzzed too
    EXPECT_GT(refused, 3000);
}

TEST(Math, WrapAngleIsFmodsWrapBitForBit) {
    // The fast path must give exactly what fmod gives, everywhere.
    const auto by_fmod = [](double a) {
        a = std::fmod(a + kPi, kTwoPi);
        if (a < 0.0) a += kTwoPi;
        return a - kPi;
    };
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> near(-20.0, 20.0), far(-1e6, 1e6);
    for (int i = 0; i < 200000; ++i) {
        const double a = i % 2 ? near(rng) : far(rng);
        ASSERT_EQ(wrap_angle(a), by_fmod(a)) << a;
    }
    for (double a : {0.0, -0.0, kPi, -kPi, kTwoPi, -kTwoPi, kPi - 1e-16, 3 * kPi, -3 * kPi})
        EXPECT_EQ(wrap_angle(a), by_fmod(a)) << a;
}
