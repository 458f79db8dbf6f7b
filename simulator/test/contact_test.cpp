#include "simulator/contact.hpp"

#include <gtest/gtest.h>

#include <random>

namespace tiago::sim {
namespace {

Primitive box(Eigen::Vector3d centre, Eigen::Vector3d half, double yaw = 0, double roll = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(centre);
  T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  return {Primitive::Shape::kBox, T, half, 0};
}

Primitive cylinder(Eigen::Vector3d centre, double radius, double half_height, double roll = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(centre);
  T.rotate(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  return {Primitive::Shape::kCylinder, T, Eigen::Vector3d(radius, radius, half_height), 0};
}

Primitive sphere(Eigen::Vector3d centre, double radius) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(centre);
  return {Primitive::Shape::kSphere, T, Eigen::Vector3d::Constant(radius), 0};
}

bool inside(const Primitive& p, const Eigen::Vector3d& x) {
  const Eigen::Vector3d l = p.pose.inverse() * x;
  switch (p.shape) {
    case Primitive::Shape::kBox: return (l.cwiseAbs().array() <= p.half.array()).all();
    case Primitive::Shape::kCylinder: return l.head<2>().norm() <= p.half.x() && std::abs(l.z()) <= p.half.z();
    case Primitive::Shape::kSphere: return l.norm() <= p.half.x();
  }
  return false;
}

TEST(Contact, BoxesThatShareAVolumeOverlapAndBoxesApartDoNot) {
  const auto a = box({0, 0, 0}, {0.5, 0.5, 0.5});
  EXPECT_TRUE(overlap(a, box({0.9, 0, 0}, {0.5, 0.5, 0.5})));
  EXPECT_FALSE(overlap(a, box({1.1, 0, 0}, {0.5, 0.5, 0.5})));
  // Turned 45 degrees, its corner reaches 0.707 from its centre.
  EXPECT_TRUE(overlap(a, box({1.15, 0, 0}, {0.5, 0.5, 0.5}, M_PI / 4)));
  EXPECT_FALSE(overlap(a, box({1.25, 0, 0}, {0.5, 0.5, 0.5}, M_PI / 4)));
  EXPECT_TRUE(overlap(a, box({0, 0, 0}, {0.1, 0.1, 0.1}))) << "one inside the other";
}

TEST(Contact, ACylinderBesideABoxCornerIsApartThoughTheirBoundsMeet) {
  const auto corner = box({0, 0, 0}, {0.5, 0.5, 0.5});
  // Its axis 0.1 m from the box's vertical edge along the diagonal, radius 0.09.
  const double d = 0.5 + 0.1 / std::sqrt(2.0);
  EXPECT_FALSE(overlap(corner, cylinder({d, d, 0}, 0.09, 0.5)));
  EXPECT_TRUE(overlap(corner, cylinder({d, d, 0}, 0.11, 0.5)));
  // A jar lying on its side along the box's top edge, its axis 4.2 cm from it.
  EXPECT_TRUE(overlap(corner, cylinder({0.53, 0, 0.53}, 0.045, 0.06, M_PI / 2)));
  EXPECT_FALSE(overlap(corner, cylinder({0.535, 0, 0.535}, 0.045, 0.06, M_PI / 2))) << "4.9 cm";
}

TEST(Contact, ShapesRestingFaceToFaceDoNotCountWithAMargin) {
  const auto top = box({0, 0, 0.86}, {0.35, 1.2, 0.03});
  const auto jar = cylinder({0, 0, 0.89 + 0.0575 - 0.0005}, 0.045, 0.0575);  // sunk 0.5 mm
  EXPECT_TRUE(overlap(top, jar));
  EXPECT_FALSE(overlap(top, jar, 0.002));
  const auto deep = cylinder({0, 0, 0.89 + 0.0575 - 0.01}, 0.045, 0.0575);
  EXPECT_TRUE(overlap(top, deep, 0.002)) << "1 cm into the worktop";
  EXPECT_TRUE(overlap(sphere({0, 0, 0.95}, 0.07), top, 0.002));
  EXPECT_FALSE(overlap(sphere({0, 0, 0.97}, 0.07), top, 0.002));
}

TEST(Contact, AgreesWithSampledPointsOnRandomPairs) {
  // Where a sampled point lies in both, they must overlap; where the test
  // says they overlap, a point of both must turn up among enough samples.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1), size(0.05, 0.5), angle(-M_PI, M_PI);
  auto random_shape = [&](int kind) {
    const Eigen::Vector3d c(0.6 * u(rng), 0.6 * u(rng), 0.6 * u(rng));
    Primitive p = kind == 0 ? box(c, {size(rng), size(rng), size(rng)}, angle(rng), angle(rng))
                  : kind == 1 ? cylinder(c, size(rng), size(rng), angle(rng))
                              : sphere(c, size(rng));
    return p;
  };
  int overlapping = 0, apart = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Primitive a = random_shape(trial % 3), b = random_shape((trial / 3) % 3);
    const bool said = overlap(a, b);
    bool common = false;
    const Aabb bounds = a.bounds();
    for (int s = 0; s < 20000 && !common; ++s) {
      const Eigen::Vector3d x(bounds.lo.x() + (bounds.hi.x() - bounds.lo.x()) * (u(rng) + 1) / 2,
                              bounds.lo.y() + (bounds.hi.y() - bounds.lo.y()) * (u(rng) + 1) / 2,
                              bounds.lo.z() + (bounds.hi.z() - bounds.lo.z()) * (u(rng) + 1) / 2);
      common = inside(a, x) && inside(b, x);
    }
    if (common) {
      EXPECT_TRUE(said) << "trial " << trial << ": a point lies in both";
    }
    // A shallow overlap can hide from the samples, a deep one cannot.
    if (!common) {
      EXPECT_FALSE(overlap(a, b, 0.06)) << "trial " << trial << ": the samples found no point of both";
    }
    (said ? overlapping : apart)++;
  }
  EXPECT_GT(overlapping, 100);
  EXPECT_GT(apart, 100);
}

TEST(ContactLog, APairIsReportedWhenItStartsToTouchNotWhileItStays) {
  ContactLog log;
  const std::vector<ContactLog::Body> world{{"worktop", box({0, 0, 0.86}, {0.35, 1.2, 0.03})}};
  auto arm_at = [](double z) { return std::vector<ContactLog::Body>{{"arm_5_link", sphere({0, 0, z}, 0.05)}}; };
  auto none = [](std::size_t, std::size_t) { return false; };
  EXPECT_TRUE(log.update(0.0, arm_at(1.0), world, none, 0.002).empty());
  const auto e = log.update(0.1, arm_at(0.9), world, none, 0.002);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].robot_part, "arm_5_link");
  EXPECT_EQ(e[0].other, "worktop");
  EXPECT_DOUBLE_EQ(e[0].time_s, 0.1);
  EXPECT_NEAR(e[0].where.z(), 0.87, 0.03);
  EXPECT_TRUE(log.update(0.2, arm_at(0.88), world, none, 0.002).empty()) << "still touching";
  EXPECT_TRUE(log.update(0.3, arm_at(1.0), world, none, 0.002).empty());
  EXPECT_TRUE(log.update(0.4, arm_at(0.9), world, none, 0.002).empty()) << "parted for a moment only";
  EXPECT_TRUE(log.update(1.0, arm_at(1.0), world, none, 0.002).empty());
  EXPECT_EQ(log.update(1.1, arm_at(0.9), world, none, 0.002).size(), 1u) << "touching again after 0.7 s apart";
  EXPECT_EQ(log.events().size(), 2u);
  auto exempt = [](std::size_t, std::size_t) { return true; };
  ContactLog other;
  EXPECT_TRUE(other.update(0.0, arm_at(0.9), world, exempt, 0.002).empty());
}

// A chair held against the base touches it on and off as the push goes on
// and the robot edges away: one meeting, not one per touch.
TEST(ContactLog, ATouchFoundElsewhereCountsOnceWhileItGoesOnAsAPairDoes) {
  ContactLog log;
  const auto leg = [](double t) { return ContactEvent{t, "base", "chair_3_leg_1", {0.5, -0.4, 0}}; };
  EXPECT_TRUE(log.touch(leg(14.1)));
  EXPECT_FALSE(log.touch(leg(14.2)));
  EXPECT_FALSE(log.touch(leg(14.6))) << "0.4 s apart";
  EXPECT_TRUE(log.touch({14.6, "base", "chair_3_leg_2", {0.5, -0.4, 0}})) << "another leg";
  EXPECT_TRUE(log.touch(leg(15.2))) << "0.6 s apart";
  ASSERT_EQ(log.events().size(), 3u);
  EXPECT_DOUBLE_EQ(log.events()[2].time_s, 15.2);
  // The pairs update() finds and the ones told are one record.
  const std::vector<ContactLog::Body> chair{{"chair_3_leg_1", box({0.5, -0.4, 0.2}, {0.02, 0.02, 0.2})}};
  const std::vector<ContactLog::Body> base{{"base", sphere({0.5, -0.4, 0.2}, 0.1)}};
  EXPECT_TRUE(log.update(15.3, base, chair, [](std::size_t, std::size_t) { return false; }, 0.002).empty());
}

}  // namespace
}  // namespace tiago::sim
