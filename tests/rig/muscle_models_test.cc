#include "facies/rig/muscle_models.h"

#include <gtest/gtest.h>

#include <cmath>

namespace facies {
namespace {

constexpr float kPi = static_cast<float>(M_PI);
const float kCosQuarterPi = std::cos(kPi / 4);  // cos(pi/4) = 0.7071

// Bone at the origin, skin end at (1, 0, 0), Omega = 30 degrees, Rs = 1, Rf = 2.
LinearMuscleGeometry Muscle() {
  LinearMuscleGeometry m;
  m.bone = Vec3f::Zero();
  m.skin = Vec3f(1, 0, 0);
  m.omega = kPi / 6;
  m.rs = 1.0f;
  m.rf = 2.0f;
  return m;
}

Vec3f AtAngle(float degrees, float distance) {
  const float r = degrees * kPi / 180;
  return distance * Vec3f(std::cos(r), std::sin(r), 0);
}

TEST(WatersLinearTest, FactorOnTheAxis) {
  const LinearMuscleGeometry m = Muscle();
  EXPECT_NEAR(WatersLinearFactor(m, Vec3f(1, 0, 0)), 1.0f, 1e-6f);  // at Rs: A = R = 1
  EXPECT_NEAR(WatersLinearFactor(m, Vec3f(0.5f, 0, 0)), kCosQuarterPi,
              1e-6f);  // cos((1 - 0.5) pi/2)
  EXPECT_NEAR(WatersLinearFactor(m, Vec3f(1.5f, 0, 0)), kCosQuarterPi,
              1e-6f);                                                  // cos(0.5 / 1 * pi/2)
  EXPECT_NEAR(WatersLinearFactor(m, Vec3f(2.0f, 0, 0)), 0.0f, 1e-6f);  // at Rf: cos(pi/2)
  EXPECT_EQ(WatersLinearFactor(m, Vec3f(2.01f, 0, 0)), 0.0f);          // beyond Rf
  EXPECT_EQ(WatersLinearFactor(m, Vec3f(-1, 0, 0)), 0.0f);             // behind the bone
  EXPECT_EQ(WatersLinearFactor(m, Vec3f::Zero()), 0.0f);               // the bony end
}

TEST(WatersLinearTest, FactorAcrossTheZone) {
  const LinearMuscleGeometry m = Muscle();
  EXPECT_NEAR(WatersLinearFactor(m, AtAngle(15, 1)), kCosQuarterPi, 1e-5f);  // mu = Omega / 2
  EXPECT_NEAR(WatersLinearFactor(m, AtAngle(30, 1)), 0.0f, 1e-5f);           // on the zone edge
  EXPECT_EQ(WatersLinearFactor(m, AtAngle(31, 1)), 0.0f);                    // outside the cone
  // Both factors: mu = 15 degrees (A = 0.7071) at D = 0.5 (R = 0.7071).
  EXPECT_NEAR(WatersLinearFactor(m, AtAngle(15, 0.5f)), 0.5f, 1e-5f);
}

TEST(WatersLinearTest, DisplacementPointsToTheBone) {
  const LinearMuscleGeometry m = Muscle();
  const Vec3f d = WatersLinearDisplacement(m, Vec3f(1, 0, 0), 0.5f, 2.0f);  // K A R max_pull = 1
  EXPECT_TRUE(d.isApprox(Vec3f(-1, 0, 0), 1e-6f)) << d.transpose();
  const Vec3f p = AtAngle(15, 0.5f);
  const Vec3f off_axis = WatersLinearDisplacement(m, p, 1.0f, 1.0f);
  EXPECT_NEAR(off_axis.norm(), 0.5f, 1e-5f);
  EXPECT_NEAR(off_axis.normalized().dot(-p.normalized()), 1.0f, 1e-6f);
  EXPECT_EQ(WatersLinearDisplacement(m, p, 0.0f, 1.0f), Vec3f::Zero());
}

SphincterGeometry Sphincter() {
  SphincterGeometry s;
  s.centre = Vec3f(1, 2, 3);
  s.a = 2.0f;
  s.b = 1.0f;
  return s;
}

TEST(WatersSphincterTest, EllipticFallOff) {
  const SphincterGeometry s = Sphincter();
  EXPECT_EQ(WatersSphincterFactor(s, s.centre), 1.0f);
  EXPECT_NEAR(WatersSphincterFactor(s, s.centre + Vec3f(1, 0, 0)), 0.5f,
              1e-6f);  // e = 0.5: cos^2(pi/4)
  EXPECT_NEAR(WatersSphincterFactor(s, s.centre + Vec3f(0, 0.5f, 0)), 0.5f,
              1e-6f);                                                        // same e along b
  EXPECT_EQ(WatersSphincterFactor(s, s.centre + Vec3f(2.01f, 0, 0)), 0.0f);  // outside
  EXPECT_EQ(WatersSphincterFactor(s, s.centre + Vec3f(0, 1.0f, 0)), 0.0f);   // on the rim
  // Out of the plane counts only by its in-plane offset.
  EXPECT_NEAR(WatersSphincterFactor(s, s.centre + Vec3f(1, 0, 5)), 0.5f, 1e-6f);
}

TEST(WatersSphincterTest, PullsTowardTheCentreAndPushesOut) {
  const SphincterGeometry s = Sphincter();
  EXPECT_EQ(WatersSphincterDisplacement(s, s.centre, 1.0f, 0.4f, 0.0f),
            Vec3f::Zero());  // the centre stays
  const Vec3f d = WatersSphincterDisplacement(s, s.centre + Vec3f(1, 0, 0), 1.0f, 0.4f, 0.0f);
  EXPECT_TRUE(d.isApprox(Vec3f(-0.2f, 0, 0), 1e-6f))
      << d.transpose();  // K f squeeze x = 0.5 * 0.4 * 1
  const Vec3f out = WatersSphincterDisplacement(s, s.centre + Vec3f(1, 0, 0), 0.5f, 0.0f, 2.0f);
  EXPECT_TRUE(out.isApprox(Vec3f(0, 0, 0.5f), 1e-6f)) << out.transpose();  // along u x v = +z
}

TEST(LeeModelTest, MatchesTheFormula) {
  // f = (|m_F - x| / |m_A - m_F|)^k = (1 / 2)^2; m = (m_F - m_A) / |.| = -x.
  const Vec3f d =
      LeeDisplacement(Vec3f::Zero(), Vec3f(2, 0, 0), Vec3f(1, 0, 0), 2.0f, 0.5f, 1.0f, 1.0f);
  EXPECT_TRUE(d.isApprox(Vec3f(-0.125f, 0, 0), 1e-6f)) << d.transpose();
  EXPECT_EQ(LeeDisplacement(Vec3f::Zero(), Vec3f(2, 0, 0), Vec3f(1, 0, 0), 2.0f, 0.5f, 0.0f, 1.0f),
            Vec3f::Zero());
  const Vec3f half =
      LeeDisplacement(Vec3f::Zero(), Vec3f(2, 0, 0), Vec3f(2, 0, 0), 1.0f, 0.5f, 1.0f, 0.5f);
  EXPECT_TRUE(half.isApprox(Vec3f(-0.25f, 0, 0), 1e-6f));  // at the attachment f = 1
}

}  // namespace
}  // namespace facies

namespace facies {
namespace {

// The factor's slope across the zone edge (angle) and across Rf (distance), by one-sided
// differences just inside: Waters' 1987 cosines reach 0 with a slope (a crease in the
// shading), any power above 1 with none (C1).
float EdgeSlope(float power, bool radial) {
  LinearMuscleGeometry m;
  m.bone = Vec3f::Zero();
  m.skin = Vec3f(1, 0, 0);
  m.omega = static_cast<float>(M_PI) / 6;
  m.rs = 1.0f;
  m.rf = 2.0f;
  m.angular_power = m.radial_power = power;
  const float h = 1e-3f;
  auto at = [&](float t) {
    return radial ? Vec3f(m.rf - t, 0, 0)
                  : Vec3f(std::cos(m.omega - t), std::sin(m.omega - t), 0);  // at D = rs
  };
  return (WatersLinearFactor(m, at(2 * h)) - WatersLinearFactor(m, at(h))) / h;
}

TEST(WatersLinearTest, DefaultFallOffIsC1WhereWaters1987Creases) {
  for (bool radial : {false, true}) {
    EXPECT_GT(std::abs(EdgeSlope(1.0f, radial)), 0.5f) << radial;   // Waters 1987: a crease
    EXPECT_LT(std::abs(EdgeSlope(2.0f, radial)), 0.05f) << radial;  // the rig files' default
  }
  // The powers leave the factor at 1 on the axis at Rs and 0 outside.
  LinearMuscleGeometry m;
  m.skin = Vec3f(1, 0, 0);
  m.angular_power = m.radial_power = 2.0f;
  EXPECT_NEAR(WatersLinearFactor(m, Vec3f(1, 0, 0)), 1.0f, 1e-6f);
  EXPECT_EQ(WatersLinearFactor(m, Vec3f(3, 0, 0)), 0.0f);
}

TEST(SlideAndBulgeTest, SlidesOffTheNormalAndBulgesOut) {
  const Vec3f n = Vec3f::UnitZ();
  const Vec3f pull(1.0f, 0.0f, -0.5f);  // toward a bone deeper in the head
  EXPECT_TRUE(SlideAndBulge(pull, n, 0.5f, 1.0f, 0.0f, 0.0f).isApprox(pull));
  EXPECT_TRUE(SlideAndBulge(pull, n, 0.5f, 1.0f, 1.0f, 0.0f).isApprox(Vec3f(1.0f, 0.0f, 0.0f)));
  // The bulge: contraction * factor * bulge along the normal.
  EXPECT_TRUE(SlideAndBulge(pull, n, 0.5f, 0.8f, 1.0f, 0.2f).isApprox(Vec3f(1.0f, 0.0f, 0.08f)));
}

}  // namespace
}  // namespace facies

namespace facies {
namespace {

TEST(WatersSheetTest, MovesItsWholeZoneOneWay) {
  SheetMuscleGeometry s;
  s.centre = Vec3f(0, 0, 0);
  s.direction = Vec3f(0, 1, 0);
  s.a = 2.0f;  // across (x) and in depth (z)
  s.b = 1.0f;  // along (y)
  EXPECT_EQ(WatersSheetFactor(s, s.centre), 1.0f);
  EXPECT_NEAR(WatersSheetFactor(s, Vec3f(1, 0, 0)), 0.5f, 1e-6f);     // e = 0.5 across
  EXPECT_NEAR(WatersSheetFactor(s, Vec3f(0, 0.5f, 0)), 0.5f, 1e-6f);  // e = 0.5 along
  EXPECT_EQ(WatersSheetFactor(s, Vec3f(0, 1.01f, 0)), 0.0f);
  // Every point moves along the fibres, by K * f * max_pull.
  const Vec3f d = WatersSheetDisplacement(s, Vec3f(1, 0, 0), 0.5f, 2.0f);
  EXPECT_TRUE(d.isApprox(Vec3f(0, 0.5f, 0), 1e-6f)) << d.transpose();
}

}  // namespace
}  // namespace facies

namespace facies {
namespace {

TEST(RollMuscleTest, TurnsItsZoneAboutTheAxis) {
  RollMuscleGeometry r;
  r.centre = Vec3f::Zero();
  r.axis = Vec3f::UnitX();
  r.a = 2.0f;
  r.b = 1.0f;
  EXPECT_NEAR(RollFactor(r, Vec3f(1, 0, 0)), 0.5f, 1e-6f);  // e = 0.5 along the axis
  EXPECT_EQ(RollFactor(r, Vec3f(0, 0, 1.0f)), 0.0f);        // on the rim
  // A point 0.5 in front of the axis (f = 0.5) turns by half the angle, keeping its distance.
  const Vec3f p(0, 0, 0.5f);
  const Vec3f moved = p + RollDisplacement(r, p, 1.0f, static_cast<float>(M_PI) / 2);
  EXPECT_NEAR(moved.norm(), 0.5f, 1e-6f);
  // +x by the right-hand rule turns +z toward -y (the front down).
  EXPECT_NEAR(moved.y(), -0.5f * std::sin(static_cast<float>(M_PI) / 4), 1e-5f);
  EXPECT_NEAR(moved.z(), 0.5f * std::cos(static_cast<float>(M_PI) / 4), 1e-5f);
  EXPECT_EQ(RollDisplacement(r, p, 0.0f, 1.0f), Vec3f::Zero());
}

}  // namespace
}  // namespace facies
