// Each stage of the master's control tick on its own, against hand-derived values (master/control/control_stages.hpp),
// and the one coupling law both sides use (common/model/coupling.hpp).
#include "master/control/control_stages.hpp"

#include <gtest/gtest.h>

#include "common/model/coupling.hpp"

namespace forcelink::master {
namespace {

protocol::EnvFeedback slave_at(const Vec3& x, const Vec3& v, const Vec3& fe = Vec3::Zero()) {
  protocol::EnvFeedback fb;
  fb.slave_position_m = to_wire(x);
  fb.slave_velocity_mps = to_wire(v);
  fb.env_force_n = to_wire(fe);
  return fb;
}

TEST(CouplingLaw, IsASpringDamperPerAxis) {
  const Vec3 k(1.0, 2.0, 4.0), b(0.1, 0.0, 0.5);
  // x: 1·(0.3 − 0.1) + 0.1·(1.5 − 0.5) = 0.3; y: 2·(−0.1 − 0) = −0.2; z: 4·0 + 0.5·(0 − 2) = −1.
  const Vec3 f = coupling_force({k, b}, {0.3, -0.1, 0.2}, {1.5, 7.0, 0.0}, {0.1, 0.0, 0.2}, {0.5, 0.0, 2.0});
  EXPECT_NEAR(f.x(), 0.3, 1e-15);
  EXPECT_NEAR(f.y(), -0.2, 1e-15);
  EXPECT_NEAR(f.z(), -1.0, 1e-15);
}

TEST(MappingStage, TheCouplingsDemandIsTheCouplingLawOfTheSlavesLastState) {
  MappingConfig c;
  c.kind = MappingKind::kCoupling;
  c.coupling_stiffness = {1.0, 2.0, 3.0};
  c.coupling_damping = {0.01, 0.02, 0.03};
  const protocol::EnvFeedback fb = slave_at({0.1, 0.2, 0.3}, {0.5, 0.0, -0.5}, {9, 9, 9});
  const StageForces f = map_handle(Mapping(c), {0.3, 0, 0}, {1.5, 0, 0}, fb);
  const Vec3 law = coupling_force({c.coupling_stiffness, c.coupling_damping}, {0.3, 0, 0}, {1.5, 0, 0},
                                  {0.1, 0.2, 0.3}, {0.5, 0.0, -0.5});
  EXPECT_EQ(f.demand, law);          // the very law the slave closes, bit for bit
  EXPECT_EQ(f.operator_force, law);  // the coupling renders F_s alone: F_e is in its spring already
}

TEST(MappingStage, AForceMappingRendersFsPlusFe) {
  MappingConfig c;
  c.kind = MappingKind::kPositionForce;
  c.stiffness_npm = 20.0;
  // Eq. 1: F_s = 20·0.01 = 0.2; eq. 2: F_m = F_s + F_e = 0.2 − 0.5.
  const StageForces f = map_handle(Mapping(c), {0.01, 0, 0}, Vec3::Zero(), slave_at(Vec3::Zero(), Vec3::Zero(), {-0.5, 0, 0}));
  EXPECT_NEAR(f.demand.x(), 0.2, 1e-15);
  EXPECT_NEAR(f.operator_force.x(), -0.3, 1e-15);
}

TEST(EngagementStage, GoesDisabledAligningEnabledAndBackOnALostLink) {
  EngagementStep s = next_engagement(Engagement::kDisabled, {true, true, false});
  EXPECT_EQ(s.state, Engagement::kAligning);
  s = next_engagement(s.state, {true, true, false});
  EXPECT_EQ(s.state, Engagement::kAligning) << "not neutral: it waits";
  s = next_engagement(s.state, {true, true, true});
  EXPECT_EQ(s.state, Engagement::kEnabled);
  EXPECT_TRUE(s.engaged);
  s = next_engagement(s.state, {true, true, false});
  EXPECT_EQ(s.state, Engagement::kEnabled) << "enabled stays enabled away from neutral";
  EXPECT_FALSE(s.engaged);
  s = next_engagement(s.state, {false, true, true});
  EXPECT_EQ(s.state, Engagement::kDisabled);
  EXPECT_TRUE(s.tripped);
  EXPECT_FALSE(next_engagement(Engagement::kDisabled, {false, true, true}).tripped) << "nothing to trip";
}

TEST(EngagementStage, ADeviceNotReadyDisablesWithoutATripAndANeutralHandleEngagesAtOnce) {
  const EngagementStep s = next_engagement(Engagement::kEnabled, {true, false, true});
  EXPECT_EQ(s.state, Engagement::kDisabled);
  EXPECT_FALSE(s.tripped);
  const EngagementStep back = next_engagement(Engagement::kDisabled, {true, true, true});
  EXPECT_EQ(back.state, Engagement::kEnabled) << "aligning ends on the tick it began, the handle neutral";
  EXPECT_TRUE(back.engaged);
}

TEST(EngagementStage, OnlyEnabledLetsTheForcesThrough) {
  const StageForces mapped{{1, 2, 3}, {4, 5, 6}};
  for (Engagement e : {Engagement::kDisabled, Engagement::kAligning}) {
    EXPECT_EQ(engaged_forces(mapped, e).demand, Vec3::Zero());
    EXPECT_EQ(engaged_forces(mapped, e).operator_force, Vec3::Zero());
  }
  EXPECT_EQ(engaged_forces(mapped, Engagement::kEnabled).operator_force, Vec3(4, 5, 6));
}

TEST(SaturationStage, CapsTheOperatorForceKeepingItsDirectionAndLeavesTheDemand) {
  StageForces f{{3, 0, 0}, {3, 4, 0}};  // |F_m| = 5
  EXPECT_TRUE(saturate(f, 2.5));
  EXPECT_NEAR(f.operator_force.x(), 1.5, 1e-15);  // (3, 4)·2.5/5
  EXPECT_NEAR(f.operator_force.y(), 2.0, 1e-15);
  EXPECT_EQ(f.demand, Vec3(3, 0, 0));  // the slave clamps the demand to its own limit
  EXPECT_FALSE(saturate(f, 2.5));
}

TEST(PassivityStage, ChannelsPassFeThroughWhileTheLinkHasTheEnergyAndCountTheForwardInput) {
  MasterPorts ports;
  StageForces f{{1, 0, 0}, {0, 0, 0}};
  const protocol::EnvFeedback fb = slave_at(Vec3::Zero(), {0.5, 0, 0}, {-0.2, 0, 0});
  // W_in = F_s·v_s·dt = 1·0.5·0.01 = 0.005 J. The backward channel lets out −F_e = 0.2 at v_m = −1: power
  // −0.2 < 0, nothing to bound: F_m = F_s − 0.2 = 0.8 (F_s + F_e).
  const double w_in = channel_passivity(ports, f, true, fb, {-1, 0, 0}, 0.01, true);
  EXPECT_NEAR(w_in, 0.005, 1e-15);
  EXPECT_NEAR(f.operator_force.x(), 0.8, 1e-15);
  EXPECT_EQ(ports.backward.alpha(), 0.0);
}

TEST(PassivityStage, ChannelsDampTheBackwardOutputBeyondTheSlavesInput) {
  MasterPorts ports;
  StageForces f{{0, 0, 0}, {0, 0, 0}};
  protocol::EnvFeedback fb = slave_at(Vec3::Zero(), Vec3::Zero(), {-2, 0, 0});
  fb.energy_in_j = 0.0;  // the slave has put nothing into the channel
  // −F_e = 2 N at v_m = 1 m/s for 0.01 s would let out 0.02 J of nothing: α = 0.02/(0.01·1²) = 2 N·s/m
  // takes it all, and F_m = F_s − (2 − 2·1) = 0.
  channel_passivity(ports, f, true, fb, {1, 0, 0}, 0.01, true);
  EXPECT_NEAR(ports.backward.alpha(), 2.0, 1e-12);
  EXPECT_NEAR(f.operator_force.x(), 0.0, 1e-12);
}

TEST(PassivityStage, TheCouplingsLinkPortDampsTheRenderedForceAndNeverRaisesIt) {
  MasterPorts ports;
  StageForces f{{0, 0, 0}, {-1.5, 0, 0}};  // the device renders −F_m = +1.5 N on the hand (after the cap)
  protocol::EnvFeedback fb;
  fb.energy_in_j = 0.0;
  // The hand moves with it at v_m = +1 m/s: the link lets out −F_m·v_m·dt = 1.5·1·0.01 = 0.015 J with none
  // put in: α = 0.015/(0.01·1²) = 1.5, F_m = −(1.5 − 1.5·1) = 0. The hand put in F_m·v_m < 0: W_in 0.
  const double w_in = link_passivity(ports, f, fb, {1, 0, 0}, 0.01, true);
  EXPECT_EQ(w_in, 0.0);
  EXPECT_NEAR(f.operator_force.x(), 0.0, 1e-12);
  EXPECT_LE(f.operator_force.norm(), 1.5);
  // Without TDPA it only observes: the force passes unchanged.
  MasterPorts observing;
  StageForces g{{0, 0, 0}, {-1.5, 0, 0}};
  link_passivity(observing, g, fb, {1, 0, 0}, 0.01, false);
  EXPECT_EQ(g.operator_force, Vec3(-1.5, 0, 0));
  EXPECT_NEAR(observing.backward.energy(), 0.015, 1e-15);
}

}  // namespace
}  // namespace forcelink::master
