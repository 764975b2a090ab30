#include "p3dx/telemetry/messages.hpp"
#include "p3dx/telemetry/message_json.hpp"

#include <gtest/gtest.h>

namespace p3dx::telemetry {
namespace {

p3dx::state_t makeState() {
  p3dx::state_t s{};
  s.utime = 1234567;
  s.odom_x = 1.5;
  s.odom_y = -2.25;
  s.odom_theta = 0.5;
  s.pose_x = 1.6;
  s.pose_y = -2.2;
  s.pose_theta = 0.45;
  s.has_truth = true;
  s.true_x = 1.55;
  s.true_y = -2.3;
  s.true_theta = 0.48;
  s.has_estimate = true;
  s.est_std_x = 0.05;
  s.est_std_y = 0.04;
  s.est_std_theta = 0.01;
  s.est_confidence = 1;
  s.est_radius = 0.3;
  s.est_cluster_weight = 0.8;
  s.est_likelihood = 0.45;
  s.est_w_slow = 0.5;
  s.est_w_fast = 0.4;
  s.est_n_eff = 0.6;
  s.est_particles = 500;
  s.speed_scale = 0.5;
  s.ref_x = 1.7;
  s.ref_y = -2.1;
  s.ref_theta = 0.4;
  s.ref_index = 42;
  s.ref_s = 12.5;
  s.ref_t = 25.0;
  s.e_x = 0.1;
  s.e_y = -0.02;
  s.e_theta = -0.05;
  s.v_ref = 0.5;
  s.omega_ref = 0.1;
  s.v_cmd = 0.45;
  s.omega_cmd = 0.12;
  s.v_meas = 0.44;
  s.omega_meas = 0.11;
  s.danger_level = 2;
  s.sonar_adjust = -0.3;
  return s;
}

TEST(Messages, StateRoundTripsWithEveryField) {
  const p3dx::state_t in = makeState();
  const std::vector<std::uint8_t> bytes = encode(in);
  ASSERT_FALSE(bytes.empty());
  p3dx::state_t out{};
  ASSERT_TRUE(decode(bytes, out));
  EXPECT_EQ(out.utime, in.utime);
  EXPECT_EQ(out.odom_x, in.odom_x);
  EXPECT_EQ(out.odom_y, in.odom_y);
  EXPECT_EQ(out.odom_theta, in.odom_theta);
  EXPECT_EQ(out.pose_x, in.pose_x);
  EXPECT_EQ(out.pose_y, in.pose_y);
  EXPECT_EQ(out.pose_theta, in.pose_theta);
  EXPECT_EQ(out.has_truth, in.has_truth);
  EXPECT_EQ(out.true_x, in.true_x);
  EXPECT_EQ(out.true_y, in.true_y);
  EXPECT_EQ(out.true_theta, in.true_theta);
  EXPECT_EQ(out.has_estimate, in.has_estimate);
  EXPECT_EQ(out.est_std_x, in.est_std_x);
  EXPECT_EQ(out.est_std_y, in.est_std_y);
  EXPECT_EQ(out.est_std_theta, in.est_std_theta);
  EXPECT_EQ(out.est_confidence, in.est_confidence);
  EXPECT_EQ(out.est_radius, in.est_radius);
  EXPECT_EQ(out.est_cluster_weight, in.est_cluster_weight);
  EXPECT_EQ(out.est_likelihood, in.est_likelihood);
  EXPECT_EQ(out.est_w_slow, in.est_w_slow);
  EXPECT_EQ(out.est_w_fast, in.est_w_fast);
  EXPECT_EQ(out.est_n_eff, in.est_n_eff);
  EXPECT_EQ(out.est_particles, in.est_particles);
  EXPECT_EQ(out.speed_scale, in.speed_scale);
  EXPECT_EQ(out.ref_x, in.ref_x);
  EXPECT_EQ(out.ref_y, in.ref_y);
  EXPECT_EQ(out.ref_theta, in.ref_theta);
  EXPECT_EQ(out.ref_index, in.ref_index);
  EXPECT_EQ(out.ref_s, in.ref_s);
  EXPECT_EQ(out.ref_t, in.ref_t);
  EXPECT_EQ(out.e_x, in.e_x);
  EXPECT_EQ(out.e_y, in.e_y);
  EXPECT_EQ(out.e_theta, in.e_theta);
  EXPECT_EQ(out.v_ref, in.v_ref);
  EXPECT_EQ(out.omega_ref, in.omega_ref);
  EXPECT_EQ(out.v_cmd, in.v_cmd);
  EXPECT_EQ(out.omega_cmd, in.omega_cmd);
  EXPECT_EQ(out.v_meas, in.v_meas);
  EXPECT_EQ(out.omega_meas, in.omega_meas);
  EXPECT_EQ(out.danger_level, in.danger_level);
  EXPECT_EQ(out.sonar_adjust, in.sonar_adjust);
}

TEST(Messages, SonarRoundTrips) {
  p3dx::sonar_t in{};
  in.utime = 99;
  for (int i = 0; i < 8; ++i) {
    in.range[i] = 0.3 + 0.5 * i;
    in.range_utime[i] = 1000 * i - 1;
    in.angle[i] = 1.57 - 0.4 * i;
    in.danger[i] = static_cast<std::int8_t>(i % 3);
  }
  in.danger_level = 2;
  p3dx::sonar_t out{};
  ASSERT_TRUE(decode(encode(in), out));
  EXPECT_EQ(out.utime, 99);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(out.range[i], in.range[i]) << i;
    EXPECT_EQ(out.range_utime[i], in.range_utime[i]) << i;
    EXPECT_EQ(out.angle[i], in.angle[i]) << i;
    EXPECT_EQ(out.danger[i], in.danger[i]) << i;
  }
  EXPECT_EQ(out.danger_level, 2);
}

TEST(Messages, PlanRoundTripsWithItsArrays) {
  p3dx::plan_t in{};
  in.utime = 5;
  in.n = 3;
  in.t = {0.0, 1.0, 2.0};
  in.x = {0.0, 0.5, 1.0};
  in.y = {0.0, 0.1, 0.2};
  in.theta = {0.0, 0.1, 0.2};
  in.v = {0.5, 0.5, 0.0};
  in.omega = {0.0, 0.1, 0.0};
  in.s = {0.0, 0.51, 1.02};
  in.n_waypoints = 2;
  in.waypoint_x = {0.0, 1.0};
  in.waypoint_y = {0.0, 0.2};
  p3dx::plan_t out{};
  ASSERT_TRUE(decode(encode(in), out));
  EXPECT_EQ(out.utime, 5);
  EXPECT_EQ(out.n, 3);
  EXPECT_EQ(out.t, in.t);
  EXPECT_EQ(out.x, in.x);
  EXPECT_EQ(out.y, in.y);
  EXPECT_EQ(out.theta, in.theta);
  EXPECT_EQ(out.v, in.v);
  EXPECT_EQ(out.omega, in.omega);
  EXPECT_EQ(out.s, in.s);
  EXPECT_EQ(out.n_waypoints, 2);
  EXPECT_EQ(out.waypoint_x, in.waypoint_x);
  EXPECT_EQ(out.waypoint_y, in.waypoint_y);
}

TEST(Messages, StatusRoundTripsWithItsFaultString) {
  p3dx::status_t in{};
  in.utime = 77;
  in.mode = p3dx::status_t::MODE_FAULT;
  in.fault = "no progress for 10 s";
  in.progress = 0.75;
  in.period = 0.1;
  in.lateness_p50 = 1e-5;
  in.lateness_p99 = 2e-4;
  in.lateness_max = 3e-3;
  in.compute_p99 = 1.5e-5;
  in.overruns = 3;
  in.telemetry_dropped = 4;
  in.telemetry_errors = 5;
  in.cycles = 6000;
  p3dx::status_t out{};
  ASSERT_TRUE(decode(encode(in), out));
  EXPECT_EQ(out.utime, 77);
  EXPECT_EQ(out.mode, p3dx::status_t::MODE_FAULT);
  EXPECT_EQ(out.fault, in.fault);
  EXPECT_EQ(out.progress, 0.75);
  EXPECT_EQ(out.period, 0.1);
  EXPECT_EQ(out.lateness_p50, in.lateness_p50);
  EXPECT_EQ(out.lateness_p99, in.lateness_p99);
  EXPECT_EQ(out.lateness_max, in.lateness_max);
  EXPECT_EQ(out.compute_p99, in.compute_p99);
  EXPECT_EQ(out.overruns, 3);
  EXPECT_EQ(out.telemetry_dropped, 4);
  EXPECT_EQ(out.telemetry_errors, 5);
  EXPECT_EQ(out.cycles, 6000);
  EXPECT_STREQ(modeName(out.mode), "fault");
}

p3dx::avoidance_t makeAvoidance() {
  p3dx::avoidance_t in{};
  in.utime = 123;
  in.mode = p3dx::avoidance_t::MODE_WAITING;
  in.held_s = 1.5;
  in.pose_x = 20.0;
  in.pose_y = 19.5;
  in.pose_theta = 3.1;
  in.footprint_front = 0.2;
  in.footprint_rear = 0.3;
  in.footprint_width = 0.4;
  in.side_margin = 0.05;
  in.stop_distance = 0.25;
  in.v_in = 0.4;
  in.omega_in = -0.1;
  in.zone = p3dx::avoidance_t::ZONE_STOP;
  in.travel_to_contact = 0.2;
  in.wait_s = 7.0;
  in.replans = 1;
  in.detours = 2;
  in.bumps = 3;
  in.n_returns = 2;
  in.return_x = {1.0, 2.0};
  in.return_y = {3.0, 4.0};
  in.cell_size = 0.1;
  in.n_cells = 3;
  in.cell_x = {0.05, 0.15, 0.25};
  in.cell_y = {1.05, 1.15, 1.25};
  in.cell_static = {1, 0, 1};
  in.detour = p3dx::avoidance_t::DETOUR_ROUND;
  in.n_detour = 2;
  in.detour_x = {5.0, 6.0};
  in.detour_y = {7.0, 8.0};
  return in;
}

TEST(Messages, AvoidanceRoundTripsWithItsArrays) {
  const p3dx::avoidance_t in = makeAvoidance();
  p3dx::avoidance_t out{};
  ASSERT_TRUE(decode(encode(in), out));
  EXPECT_EQ(out.utime, 123);
  EXPECT_EQ(out.mode, p3dx::avoidance_t::MODE_WAITING);
  EXPECT_EQ(out.held_s, 1.5);
  EXPECT_EQ(out.pose_theta, 3.1);
  EXPECT_EQ(out.footprint_width, 0.4);
  EXPECT_EQ(out.omega_in, -0.1);
  EXPECT_EQ(out.zone, p3dx::avoidance_t::ZONE_STOP);
  EXPECT_EQ(out.travel_to_contact, 0.2);
  EXPECT_EQ(out.bumps, 3);
  EXPECT_EQ(out.return_x, in.return_x);
  EXPECT_EQ(out.return_y, in.return_y);
  EXPECT_EQ(out.cell_x, in.cell_x);
  EXPECT_EQ(out.cell_y, in.cell_y);
  EXPECT_EQ(out.cell_static, in.cell_static);
  EXPECT_EQ(out.detour, p3dx::avoidance_t::DETOUR_ROUND);
  EXPECT_EQ(out.detour_x, in.detour_x);
  EXPECT_EQ(out.detour_y, in.detour_y);
  // Every count claiming more than the bytes hold is refused before the decoder allocates.
  const std::vector<std::uint8_t> good = encode(in);
  const std::size_t n_returns_at = 8 + 8 + 1 + 8 + 10 * 8 + 1 + 8 + 8 + 3 * 4;
  const std::size_t n_cells_at = n_returns_at + 4 + 2 * 2 * 8 + 8;
  const std::size_t n_detour_at = n_cells_at + 4 + 3 * (2 * 8 + 1) + 1;
  for (const std::size_t at : {n_returns_at, n_cells_at, n_detour_at}) {
    for (const std::int32_t n : {-1, 1000, INT32_MAX}) {
      std::vector<std::uint8_t> bad = good;
      const auto u = static_cast<std::uint32_t>(n);
      for (int k = 0; k < 4; ++k) bad[at + k] = static_cast<std::uint8_t>(u >> (24 - 8 * k));
      p3dx::avoidance_t ignored{};
      EXPECT_FALSE(decode(bad, ignored)) << "count at " << at << " = " << n;
    }
  }
  DecodedMessage fields;
  ASSERT_TRUE(decodeFields(good.data(), good.size(), fields));
  EXPECT_EQ(fields.type, "p3dx.avoidance_t");
}

TEST(Messages, SimTruthRoundTripsAndRefusesImplausibleCounts) {
  p3dx::sim_truth_t in{};
  in.utime = 77;
  in.n_people = 2;
  in.person_x = {1.0, 2.0};
  in.person_y = {3.0, 4.0};
  in.person_radius = {0.25, 0.3};
  in.n_boxes = 1;
  in.box_x = {5.0};
  in.box_y = {6.0};
  in.box_yaw = {0.5};
  in.box_length = {1.2};
  in.box_width = {0.6};
  in.n_discs = 1;
  in.disc_x = {7.0};
  in.disc_y = {8.0};
  in.disc_radius = {0.2};
  const std::vector<std::uint8_t> good = encode(in);
  p3dx::sim_truth_t out{};
  ASSERT_TRUE(decode(good, out));
  EXPECT_EQ(out.person_y, in.person_y);
  EXPECT_EQ(out.person_radius, in.person_radius);
  EXPECT_EQ(out.box_yaw, in.box_yaw);
  EXPECT_EQ(out.box_width, in.box_width);
  EXPECT_EQ(out.disc_radius, in.disc_radius);
  const std::size_t n_people_at = 8 + 8;
  const std::size_t n_boxes_at = n_people_at + 4 + 2 * 3 * 8;
  const std::size_t n_discs_at = n_boxes_at + 4 + 1 * 5 * 8;
  for (const std::size_t at : {n_people_at, n_boxes_at, n_discs_at}) {
    for (const std::int32_t n : {-1, 1000, INT32_MAX}) {
      std::vector<std::uint8_t> bad = good;
      const auto u = static_cast<std::uint32_t>(n);
      for (int k = 0; k < 4; ++k) bad[at + k] = static_cast<std::uint8_t>(u >> (24 - 8 * k));
      p3dx::sim_truth_t ignored{};
      EXPECT_FALSE(decode(bad, ignored)) << "count at " << at << " = " << n;
    }
  }
  DecodedMessage fields;
  ASSERT_TRUE(decodeFields(good.data(), good.size(), fields));
  EXPECT_EQ(fields.type, "p3dx.sim_truth_t");
  EXPECT_STREQ(defaultChannel(Message(in)), "P3DX_SIM_TRUTH");
}

TEST(Messages, ParticlesRoundTripAndRefuseImplausibleCounts) {
  p3dx::particles_t in{};
  in.utime = 91;
  in.total = 1500;
  in.n = 2;
  in.x = {1.5f, 2.5f};
  in.y = {3.5f, 4.5f};
  in.theta = {0.25f, -3.0f};
  in.weight = {0.001f, 0.0005f};
  const std::vector<std::uint8_t> good = encode(in);
  p3dx::particles_t out{};
  ASSERT_TRUE(decode(good, out));
  EXPECT_EQ(out.total, 1500);
  EXPECT_EQ(out.y, in.y);
  EXPECT_EQ(out.theta, in.theta);
  EXPECT_EQ(out.weight, in.weight);
  const std::size_t n_at = 8 + 8 + 4;
  for (const std::int32_t n : {-1, 3, 1000, INT32_MAX}) {
    std::vector<std::uint8_t> bad = good;
    const auto u = static_cast<std::uint32_t>(n);
    for (int k = 0; k < 4; ++k) bad[n_at + k] = static_cast<std::uint8_t>(u >> (24 - 8 * k));
    p3dx::particles_t ignored{};
    EXPECT_FALSE(decode(bad, ignored)) << "n = " << n;
  }
  DecodedMessage fields;
  ASSERT_TRUE(decodeFields(good.data(), good.size(), fields));
  EXPECT_EQ(fields.type, "p3dx.particles_t");
  EXPECT_STREQ(defaultChannel(Message(in)), "P3DX_PARTICLES");
}

TEST(Messages, DecodeRejectsAnotherTypeAndTruncatedBytes) {
  const std::vector<std::uint8_t> bytes = encode(makeState());
  p3dx::sonar_t sonar{};
  EXPECT_FALSE(decode(bytes, sonar));  // fingerprint differs
  p3dx::state_t state{};
  EXPECT_FALSE(decode(bytes.data(), bytes.size() - 1, state));
  EXPECT_FALSE(decode(bytes.data(), 4, state));
}

TEST(Messages, PlanWithInconsistentLengthDoesNotEncode) {
  p3dx::plan_t plan{};
  plan.n = -1;
  std::vector<std::uint8_t> bytes;
  EXPECT_FALSE(encode(plan, bytes));
}

TEST(Messages, FingerprintMatchesTheGeneratedHash) {
  const std::vector<std::uint8_t> bytes = encode(makeState());
  EXPECT_EQ(fingerprintOf(bytes.data(), bytes.size()), p3dx::state_t::getHash());
  EXPECT_EQ(fingerprintOf(bytes.data(), 7), 0);
  EXPECT_NE(p3dx::state_t::getHash(), p3dx::sonar_t::getHash());
}

TEST(Messages, DefaultChannels) {
  EXPECT_STREQ(defaultChannel(Message{p3dx::state_t{}}), "P3DX_STATE");
  EXPECT_STREQ(defaultChannel(Message{p3dx::sonar_t{}}), "P3DX_SONAR");
  EXPECT_STREQ(defaultChannel(Message{p3dx::plan_t{}}), "P3DX_PLAN");
  EXPECT_STREQ(defaultChannel(Message{p3dx::status_t{}}), "P3DX_STATUS");
  EXPECT_STREQ(defaultChannel(Message{p3dx::avoidance_t{}}), "P3DX_AVOIDANCE");
}

}  // namespace
}  // namespace p3dx::telemetry
