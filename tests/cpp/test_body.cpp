// The body's integration (eq. 14, 15) and the scene's attitude angles.
#include <gtest/gtest.h>

#include "body.hpp"

using namespace dragonfly;

TEST(Body, ConstantForceGivesTheExactParabola) {
    BodyState b;
    b.velocity = Vec3(0.3, -0.1, 0.2);
    const double mass = 2e-4, g = 9.81, dt = 1e-3;
    const Vec3 force(1e-4, 2e-4, 3e-3);
    const Vec3 a = force / mass + Vec3(0, 0, -g);
    for (int i = 0; i < 1000; ++i) integrate_body(b, force, mass, g, dt);
    const double t = 1.0;
    const Vec3 expected = Vec3(0.3, -0.1, 0.2) * t + 0.5 * a * t * t;
    EXPECT_LT(glm::length(b.position - expected), 1e-12);
    EXPECT_LT(glm::length(b.velocity - (Vec3(0.3, -0.1, 0.2) + a * t)), 1e-12);
}

TEST(Body, AnglesRoundTrip) {
    for (double h : {-170.0, -30.0, 0.0, 45.0, 135.0})
        for (double p : {-60.0, -10.0, 0.0, 10.0, 40.0})
            for (double r : {-24.0, 0.0, 5.0, 24.0}) {
                const Attitude a = angles_from_attitude(attitude_from_angles(radians(h), radians(p), radians(r)));
                EXPECT_NEAR(degrees(a.heading), h, 1e-9);
                EXPECT_NEAR(degrees(a.pitch), p, 1e-9);
                EXPECT_NEAR(degrees(a.bank), r, 1e-9);
            }
}

// The body-frame angular velocity is 2 q^-1 dq/dt of the attitude the angles
// make (an independent computation: central differences of the quaternion).
TEST(Body, KinematicAngularVelocityIsTheAttitudesRate) {
    const AttitudeRates rates{0.7, -1.3, 2.1};
    const double dt = 1e-6;
    for (double h : {-150.0, 0.0, 60.0})
        for (double p : {-50.0, 0.0, 12.0, 70.0})
            for (double r : {-40.0, 0.0, 24.0}) {
                const Attitude a{radians(h), radians(p), radians(r)};
                auto at = [&](double t) {
                    return attitude_from_angles(a.heading + rates.heading * t, a.pitch + rates.pitch * t,
                                                a.bank + rates.bank * t);
                };
                const Quat dq = (at(dt) - at(-dt)) * (1.0 / (2.0 * dt));
                const Quat w = 2.0 * (glm::conjugate(at(0.0)) * dq);
                const Vec3 omega = kinematic_angular_velocity(a, rates);
                EXPECT_NEAR(omega.x, w.x, 1e-8);
                EXPECT_NEAR(omega.y, w.y, 1e-8);
                EXPECT_NEAR(omega.z, w.z, 1e-8);
            }
}

TEST(Body, SceneAngleConventions) {
    // heading 90 faces +y; pitch raises the head; bank lowers the right wing (-y).
    EXPECT_NEAR(body_x(attitude_from_angles(radians(90), 0, 0)).y, 1.0, 1e-15);
    EXPECT_GT(body_x(attitude_from_angles(0, radians(10), 0)).z, 0.0);
    EXPECT_LT((-body_y(attitude_from_angles(0, 0, radians(20)))).z, 0.0);
}

TEST(Body, TurnsAtTheCommandedRate) {
    BodyState b;
    b.angular_velocity = Vec3(0, 0, radians(90));  // yaw left at 90 deg/s
    for (int i = 0; i < 12000; ++i) integrate_body(b, Vec3(0), 1.0, 0.0, 1.0 / 12000.0);
    EXPECT_NEAR(degrees(angles_from_attitude(b.attitude).heading), 90.0, 1e-9);
}
