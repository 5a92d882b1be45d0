// Each steering law alone (docs/steering.md; the paper's eq. 16 to 25).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "route.hpp"
#include "steering.hpp"
#include "swarm.hpp"

using namespace dragonfly;

TEST(TurnRate, Equation19) {
    const TurnLaw law{radians(60), radians(600), 2.0};
    const double dt = 1e-4;
    // omega = -sgn(phi) { R + |phi/pi|^n (Rmax - R) }
    EXPECT_NEAR(turn_rate(radians(90), law, dt), -(radians(60) + 0.25 * radians(540)), 1e-12);
    EXPECT_NEAR(turn_rate(-radians(180), law, dt), radians(600), 1e-12);
    EXPECT_NEAR(turn_rate(radians(18), law, dt), -(radians(60) + 0.01 * radians(540)), 1e-12);
}

TEST(TurnRate, Equation16IsTheConstantRateCase) {
    const TurnLaw law{radians(90), radians(90), 3.0};
    EXPECT_NEAR(turn_rate(radians(5), law, 1e-4), -radians(90), 1e-12);
    EXPECT_NEAR(turn_rate(-radians(170), law, 1e-4), radians(90), 1e-12);
}

TEST(TurnRate, LandsOnTheGoalInsteadOfOvershooting) {
    const TurnLaw law{radians(60), radians(600), 1.0};
    const double dt = 1e-3, phi = radians(0.01);
    EXPECT_NEAR(turn_rate(phi, law, dt) * dt, -phi, 1e-15);
    EXPECT_EQ(turn_rate(0.0, law, dt), 0.0);
}

TEST(SegmentHeight, Equation20) {
    const Vec3 from(0, 0, 1), to(4, 0, 2);
    // yp' = yp - (yp - y0) di / dp
    EXPECT_NEAR(segment_height(from, to, Vec3(0, 0, 0)), 1.0, 1e-15);
    EXPECT_NEAR(segment_height(from, to, Vec3(2, 0, 5)), 1.5, 1e-15);
    EXPECT_NEAR(segment_height(from, to, Vec3(3, 0, 0)), 1.75, 1e-15);
    // only the horizontal distance counts; beyond either end it holds
    EXPECT_NEAR(segment_height(from, to, Vec3(2, 1e-9, -3)), 1.5, 1e-8);
    EXPECT_NEAR(segment_height(from, to, Vec3(-2, 0, 0)), 1.0, 1e-15);
    // a vertical segment: the point's own height
    EXPECT_NEAR(segment_height(Vec3(1, 1, 0), Vec3(1, 1, 3), Vec3(1.5, 1, 1)), 3.0, 1e-15);
    // its rate while moving towards `to` at 1 m/s: (2 - 1)/4 per metre
    EXPECT_NEAR(segment_height_rate(from, to, Vec3(2, 0, 0), Vec3(1, 0, 0)), 0.25, 1e-15);
}

TEST(Anticipation, PredictsTheErrorAhead) {
    // error 0.3 m, closing at 1 m/s, decelerating at 2 m/s^2: in 0.25 s
    EXPECT_NEAR(anticipated(0.3, 1.0, -2.0, 0.25), 0.3 - 0.25 + 0.0625, 1e-15);
    EXPECT_EQ(anticipated(0.3, 1.0, -2.0, 0.0), 0.3);  // tau = 0: the paper's error alone
    EXPECT_EQ(ramp(0.2, 0.05), 1.0);
    EXPECT_EQ(ramp(-0.2, 0.05), -1.0);
    EXPECT_NEAR(ramp(0.01, 0.05), 0.2, 1e-15);
}

TEST(Avoidance, Equation24) {
    const double r = 0.4;
    // One neighbour straight ahead at r/2: push straight back with |Q|(1 - |Q|/r) = r/4,
    // i.e. 1 in units of r/4; no side part when side_share is 0.
    const Vec3 push = avoidance_term(Vec3(r / 2, 0, 0), r, 0.0);
    EXPECT_NEAR(push.x, -1.0, 1e-15);
    EXPECT_NEAR(glm::length(push), 1.0, 1e-15);
    // nothing outside r, nothing for a neighbour in the same spot
    EXPECT_EQ(glm::length(avoidance_term(Vec3(r, 0, 0), r, 1.0)), 0.0);
    EXPECT_EQ(glm::length(avoidance_term(Vec3(0.0), r, 1.0)), 0.0);
    // the side part: to the right of the line to the neighbour (-y for +x)
    const Vec3 swerve = avoidance_term(Vec3(r / 2, 0, 0), r, 1.0);
    EXPECT_NEAR(swerve.y, -1.0, 1e-15);
    // the sum over neighbours
    const Vec3 others[2] = {Vec3(0.1, 0, 0), Vec3(-0.1, 0, 0)};
    EXPECT_LT(glm::length(avoidance_push(Vec3(0.0), others, 2, r, 0.0)), 1e-15);
}

TEST(Bank, CoordinatedTurn) {
    // tan(bank) = v omega / g; a right turn (negative yaw rate) lowers the right wing (positive bank)
    EXPECT_NEAR(turn_bank(1.0, -radians(90), 9.8, radians(30)), std::atan(radians(90) / 9.8), 1e-12);
    EXPECT_NEAR(turn_bank(2.0, radians(300), 9.8, radians(24)), -radians(24), 1e-15);
    EXPECT_EQ(turn_bank(0.0, radians(300), 9.8, radians(24)), 0.0);
}

TEST(Cruise, SubPointsFollowEquations22And23) {
    Parameters p = species_parameters(kDefaultSpecies);
    p.cruise_vertical_share = 1.0;  // the paper's round cone
    Random rng(7, 0);
    const Vec3 to(10, 0, 1);
    Vec3 from(0, 0, 1), sub;
    int count = 0;
    while (cruise_sub_point(from, to, p, rng, sub)) {
        const double run = glm::length(sub - from);
        EXPECT_GE(run, p.cruise_run_min - 1e-12);
        EXPECT_LE(run, p.cruise_run_max + 1e-12);
        const double off_axis = degrees(std::acos(glm::dot(glm::normalize(sub - from), glm::normalize(to - from))));
        EXPECT_GE(off_axis, p.cruise_angle_min_deg - 1e-6);
        EXPECT_LE(off_axis, p.cruise_angle_max_deg + 1e-6);
        from = sub;
        ASSERT_LT(++count, 1000);
    }
    EXPECT_GE(count, 5);
    EXPECT_LE(glm::length(to - from), p.cruise_run_max);  // stops within h of the target
}

TEST(Cruise, VerticalShareFlattensTheZigzag) {
    Parameters p = species_parameters(kDefaultSpecies);
    p.cruise_vertical_share = 0.0;
    Random rng(3, 0);
    Vec3 sub;
    for (int i = 0; i < 50; ++i) {
        ASSERT_TRUE(cruise_sub_point(Vec3(0, 0, 2), Vec3(50, 0, 2), p, rng, sub));
        EXPECT_NEAR(sub.z, 2.0, 1e-12);
    }
}

TEST(Cruise, SeedDecidesThePlan) {
    const Parameters p = species_parameters(kDefaultSpecies);
    const std::vector<RouteItem> route = {{RouteKind::Waypoint, Vec3(6, 0, 1), std::nullopt, PerchStyle::None}};
    auto plan = [&](std::uint64_t seed) {
        Random rng(seed, 0);
        return plan_route(route, Vec3(0, 0, 1), true, p, rng);
    };
    const RoutePlan a = plan(1), b = plan(1), c = plan(2);
    ASSERT_EQ(a.targets.size(), b.targets.size());
    for (std::size_t i = 0; i < a.targets.size(); ++i) EXPECT_EQ(a.targets[i].position, b.targets[i].position);
    EXPECT_NE(a.targets[0].position, c.targets[0].position);
    EXPECT_EQ(a.targets.back().role, TargetRole::Control);
}

TEST(Plan, PerchApproachPoints) {
    const Parameters p = species_parameters(kDefaultSpecies);
    Random rng(0, 0);
    const std::vector<RouteItem> route = {
        {RouteKind::Perch, Vec3(2, 0, 0.5), 1.0, PerchStyle::Prone},
        {RouteKind::Perch, Vec3(2, 3, 0.5), std::nullopt, PerchStyle::Hanging},
    };
    const RoutePlan plan = plan_route(route, Vec3(0, 0, 1), false, p, rng);
    ASSERT_EQ(plan.targets.size(), 4u);
    // prone: straight above
    EXPECT_EQ(plan.targets[0].role, TargetRole::PerchSub);
    EXPECT_LT(glm::length(plan.targets[0].position - Vec3(2, 0, 0.5 + p.perch_approach_distance)), 1e-12);
    // hanging: in front, on the side it comes from (from (2, 0), going +y), at the perch's height
    EXPECT_LT(glm::length(plan.targets[2].position - Vec3(2, 3 - p.perch_approach_distance, 0.5)), 1e-12);
    EXPECT_EQ(plan.targets[3].role, TargetRole::Control);
    EXPECT_EQ(plan.targets[3].item, 1);
}

TEST(NeighbourGrid, FindsExactlyTheNeighboursWithinTheRadius) {
    Random rng(11, 0);
    std::vector<Vec3> points(500);
    for (auto& q : points) q = Vec3(8 * rng.uniform() - 4, 8 * rng.uniform() - 4, 2 * rng.uniform());
    NeighbourGrid grid;
    const double radius = 0.5;
    grid.build(points, radius);
    for (int i = 0; i < 500; i += 7) {
        std::set<int> found, expected;
        grid.for_each_near(points[i], radius, [&](int j) { found.insert(j); });
        for (int j = 0; j < 500; ++j)
            if (glm::length(points[j] - points[i]) < radius) expected.insert(j);
        EXPECT_EQ(found, expected) << i;
    }
}

// The neighbours come cell by cell (x, then y, then z), each cell's by
// index: the order eq. 24's sum takes them in, which its bits depend on.
TEST(NeighbourGrid, VisitsNeighboursCellByCellThenByIndex) {
    Random rng(12, 0);
    std::vector<Vec3> points(600);
    for (auto& q : points) q = Vec3(3 * rng.uniform() - 1.5, 3 * rng.uniform() - 1.5, 1.5 * rng.uniform());
    const double cell = 0.5;
    NeighbourGrid grid;
    grid.build(points, cell);
    for (double radius : {0.5, 0.3}) {
        for (int i = 0; i < 600; i += 11) {
            std::vector<int> found;
            grid.for_each_near(points[i], radius, [&](int j) { found.push_back(j); });
            std::vector<std::array<double, 4>> expected;
            for (int j = 0; j < 600; ++j)
                if (glm::length(points[j] - points[i]) < radius)
                    expected.push_back({std::floor(points[j].x / cell), std::floor(points[j].y / cell),
                                        std::floor(points[j].z / cell), double(j)});
            std::sort(expected.begin(), expected.end());
            ASSERT_EQ(found.size(), expected.size()) << i;
            for (std::size_t k = 0; k < found.size(); ++k) EXPECT_EQ(found[k], int(expected[k][3])) << i << " " << k;
        }
    }
}

TEST(Random, SameSeedSameStream) {
    Random a(42, 3), b(42, 3), c(42, 4);
    for (int i = 0; i < 10; ++i) {
        const double x = a.uniform();
        EXPECT_EQ(x, b.uniform());
        EXPECT_NE(x, c.uniform());
        EXPECT_GE(x, 0.0);
        EXPECT_LT(x, 1.0);
    }
}
