// The model: frames rate-limited whatever the input rate, other robots ignored, bounded traces,
// snapshots for new pages; and the log replay built on it.

#include "p3dx/view/view_model.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "p3dx/view/log_replay.hpp"
#include "p3dx/view/view_fleet.hpp"

namespace p3dx::view {
namespace {

using nlohmann::json;

p3dx::state_t state(std::int64_t utime, double x) {
  p3dx::state_t s{};
  s.utime = utime;
  s.pose_x = s.odom_x = x;
  s.has_truth = true;
  s.true_x = x;
  return s;
}

template <class Model, class Msg>
bool feed(Model& m, const std::string& channel, const Msg& msg) {
  const std::vector<std::uint8_t> b = telemetry::encode(msg);
  return m.ingest(channel, b.data(), b.size());
}

std::vector<json> typed(const std::vector<std::string>& frames, const std::string& type) {
  std::vector<json> out;
  for (const std::string& f : frames) {
    json j = json::parse(f);
    if (j["type"] == type) out.push_back(j);
  }
  return out;
}

TEST(Throttle, AllowsOncePerInterval) {
  Throttle t(50000);
  EXPECT_TRUE(t.allow(0));
  EXPECT_FALSE(t.allow(49999));
  EXPECT_TRUE(t.allow(50000));
  EXPECT_FALSE(t.allow(60000));
  EXPECT_TRUE(t.allow(200000));
}

// 2 s of a daemon publishing state and sonar at 1 kHz: the page gets at most 20 Hz.
TEST(ViewModel, StateFramesAtMost20HzWhateverTheInputRate) {
  ViewModel m("p3dx");
  int frames = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::int64_t t_us = i * 1000;
    ASSERT_TRUE(feed(m, "P3DX_STATE", state(t_us, i * 0.001)));
    p3dx::sonar_t s{};
    s.utime = t_us;
    ASSERT_TRUE(feed(m, "P3DX_SONAR", s));
    frames += static_cast<int>(typed(m.due(t_us), "state").size());
  }
  EXPECT_LE(frames, 40);
  EXPECT_GE(frames, 39);  // and no slower: every 50 ms one goes
  // The last state is not lost: it goes at the next due time.
  const std::vector<json> last = typed(m.due(2000000), "state");
  ASSERT_EQ(last.size(), 1u);
  EXPECT_DOUBLE_EQ(last[0]["pose"][0].get<double>(), 1.999);
  EXPECT_TRUE(m.due(3000000).empty());  // nothing new, nothing sent
}

// A real-time daemon's loop clock is steady time (hours since boot): the page shows the time
// since the first state, and a clock that runs back (a restarted daemon) starts it again.
TEST(ViewModel, ElapsedCountsFromTheFirstState) {
  ViewModel m("p3dx");
  feed(m, "P3DX_STATE", state(24000000000, 0.0));
  EXPECT_EQ(typed(m.due(0), "state").at(0)["elapsed"], 0.0);
  feed(m, "P3DX_STATE", state(24002500000, 0.0));
  EXPECT_EQ(typed(m.due(1000000), "state").at(0)["elapsed"], 2.5);
  feed(m, "P3DX_STATE", state(1000000, 0.0));
  EXPECT_EQ(typed(m.due(2000000), "state").at(0)["elapsed"], 0.0);
}

TEST(ViewModel, PlanAtMost2HzAndStatusPassesWhenNew) {
  ViewModel m("p3dx");
  p3dx::plan_t p{};
  p.n = 2;
  p.t = p.x = p.y = p.theta = p.v = p.omega = p.s = {0.0, 1.0};
  p.n_waypoints = 0;
  p3dx::status_t st{};
  st.mode = p3dx::status_t::MODE_TRACKING;
  int plans = 0, statuses = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s at 100 Hz
    feed(m, "P3DX_PLAN", p);
    if (i % 50 == 0) feed(m, "P3DX_STATUS", st);
    const std::vector<std::string> f = m.due(i * 10000);
    plans += static_cast<int>(typed(f, "plan").size());
    for (const json& j : typed(f, "status")) {
      EXPECT_EQ(j["mode"], "tracking");
      ++statuses;
    }
  }
  EXPECT_EQ(plans, 2);
  EXPECT_EQ(statuses, 2);
}

TEST(ViewModel, OtherRobotsAndBadBytesIgnored) {
  ViewModel m("alpha");
  EXPECT_EQ(m.channelRegex(),
            "ALPHA_(STATE|SONAR|PLAN|STATUS|REPLY|AVOIDANCE|SIM_TRUTH|PARTICLES)");
  EXPECT_FALSE(feed(m, "P3DX_STATE", state(1, 5.0)));
  EXPECT_FALSE(feed(m, "ALPHA_COMMAND", state(1, 5.0)));
  const char junk[3] = {1, 2, 3};
  EXPECT_TRUE(m.ingest("ALPHA_STATE", junk, sizeof(junk)));
  EXPECT_EQ(m.badMessages(), 1);
  EXPECT_TRUE(m.due(0).empty());
  EXPECT_THROW(ViewModel("Not A Name"), std::invalid_argument);
  ViewModelOptions o;
  o.max_state_hz = 0.0;
  EXPECT_THROW(ViewModel("p3dx", o), std::invalid_argument);
}

TEST(ViewModel, SnapshotHasHelloMapPlanTraceAndState) {
  ViewModelOptions o;
  o.max_trace_points = 100;
  ViewModel m("p3dx", o);
  for (int i = 0; i < 1000; ++i) feed(m, "P3DX_STATE", state(i, i * 0.05));  // 50 m of trace
  ViewHello h;
  h.robots = {"p3dx"};
  h.commands = true;
  h.map = MapInfo{10, 20, 0.05, -1.0, -2.0};
  const json hello = json::parse(helloFrame(h));
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["robots"], json::array({"p3dx"}));
  EXPECT_EQ(hello["commands"], true);
  EXPECT_EQ(hello["map"]["url"], "map.png");
  EXPECT_DOUBLE_EQ(hello["map"]["origin"][1].get<double>(), -2.0);
  const std::vector<std::string> snap = m.snapshot();
  ASSERT_EQ(snap.size(), 2u);  // trace, state (no plan or status yet)
  const json trace = json::parse(snap[0]);
  EXPECT_EQ(trace["robot"], "p3dx");
  ASSERT_EQ(trace["type"], "trace");
  const std::size_t n = trace["pose"].size() / 2;
  EXPECT_LE(n, 101u);  // bounded ...
  EXPECT_GE(n, 50u);
  EXPECT_DOUBLE_EQ(trace["pose"][0].get<double>(), 0.0);  // ... and still from the start
  EXPECT_GT(trace["truth"][trace["truth"].size() - 2].get<double>(), 40.0);  // to the end
  EXPECT_EQ(json::parse(snap[1])["truth"][0], 49.95);
  m.reset();
  EXPECT_EQ(m.snapshot().size(), 1u);  // an empty trace
}

// Several robots on one page: each message goes to its robot's model, every frame names its
// robot, a new page gets one hello and then each robot's frames.
TEST(ViewFleet, RoutesEachRobotsChannelsAndTagsItsFrames) {
  ViewFleet f({"alpha", "bravo"});
  EXPECT_EQ(f.channelRegex(),
            "(ALPHA|BRAVO)_(STATE|SONAR|PLAN|STATUS|REPLY|AVOIDANCE|SIM_TRUTH|PARTICLES)");
  EXPECT_TRUE(f.has("bravo"));
  EXPECT_FALSE(f.has("p3dx"));
  EXPECT_TRUE(feed(f, "ALPHA_STATE", state(1, 1.0)));
  EXPECT_TRUE(feed(f, "BRAVO_STATE", state(1, 2.0)));
  EXPECT_FALSE(feed(f, "P3DX_STATE", state(1, 3.0)));
  std::vector<json> states = typed(f.due(0), "state");
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[0]["robot"], "alpha");
  EXPECT_EQ(states[0]["pose"][0], 1.0);
  EXPECT_EQ(states[1]["robot"], "bravo");
  EXPECT_EQ(states[1]["pose"][0], 2.0);
  // One robot's rate does not hold back the other's.
  EXPECT_TRUE(feed(f, "BRAVO_STATE", state(2, 2.5)));
  states = typed(f.due(60000), "state");
  ASSERT_EQ(states.size(), 1u);
  EXPECT_EQ(states[0]["robot"], "bravo");
  const char junk[3] = {1, 2, 3};
  EXPECT_TRUE(f.ingest("BRAVO_PLAN", junk, sizeof(junk)));
  EXPECT_EQ(f.badMessages(), 1);

  ViewHello h;
  h.robots = f.robots();
  const std::vector<std::string> snap = f.snapshot(h);
  ASSERT_EQ(snap.size(), 5u);  // hello, then a trace and a state of each
  EXPECT_EQ(json::parse(snap[0])["robots"], json::array({"alpha", "bravo"}));
  EXPECT_EQ(json::parse(snap[1])["robot"], "alpha");
  EXPECT_EQ(json::parse(snap[3])["robot"], "bravo");
  EXPECT_EQ(json::parse(snap[4])["type"], "state");
  f.reset();
  EXPECT_EQ(f.snapshot(h).size(), 3u);  // hello and two empty traces

  EXPECT_EQ(ViewFleet({"p3dx"}).channelRegex(),
            "P3DX_(STATE|SONAR|PLAN|STATUS|REPLY|AVOIDANCE|SIM_TRUTH|PARTICLES)");
  EXPECT_THROW(ViewFleet({}), std::invalid_argument);
  EXPECT_THROW(ViewFleet({"alpha", "alpha"}), std::invalid_argument);
  EXPECT_THROW(ViewFleet({"alpha", "Bad Name"}), std::invalid_argument);
}

// The avoidance step's layer, stop zone and detour, and the simulator's people and boxes, go to
// the page (named, flat arrays), at most 5 and 10 times a second, and in a new page's snapshot.
TEST(ViewModel, AvoidanceAndSimulationTruthFrames) {
  ViewModel m("p3dx");
  p3dx::avoidance_t a{};
  a.mode = p3dx::avoidance_t::MODE_WAITING;
  a.zone = p3dx::avoidance_t::ZONE_STOP;
  a.detour = p3dx::avoidance_t::DETOUR_ROUND;
  a.held_s = 2.5;
  a.n_returns = 1;
  a.return_x = {1.0};
  a.return_y = {2.0};
  a.cell_size = 0.1;
  a.n_cells = 2;
  a.cell_x = {3.05, 3.15};
  a.cell_y = {4.05, 4.05};
  a.cell_static = {1, 0};
  a.n_detour = 2;
  a.detour_x = {5.0, 6.0};
  a.detour_y = {7.0, 8.0};
  p3dx::sim_truth_t t{};
  t.n_people = 1;
  t.person_x = {10.0};
  t.person_y = {11.0};
  t.person_radius = {0.25};
  t.n_boxes = 1;
  t.box_x = {20.0};
  t.box_y = {19.5};
  t.box_yaw = {0.5};
  t.box_length = {0.4};
  t.box_width = {1.9};
  t.n_discs = 0;
  int avoidance_frames = 0, sim_frames = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s at 100 Hz
    ASSERT_TRUE(feed(m, "P3DX_AVOIDANCE", a));
    ASSERT_TRUE(feed(m, "P3DX_SIM_TRUTH", t));
    const std::vector<std::string> f = m.due(i * 10000);
    for (const json& j : typed(f, "avoidance")) {
      ++avoidance_frames;
      EXPECT_EQ(j["robot"], "p3dx");
      EXPECT_EQ(j["mode"], "waiting");
      EXPECT_EQ(j["zone"], "stop");
      EXPECT_EQ(j["detour"], "round");
      EXPECT_EQ(j["held_s"], 2.5);
      EXPECT_EQ(j["returns"], json::array({1.0, 2.0}));
      EXPECT_EQ(j["cells"], json::array({3.05, 4.05, 3.15, 4.05}));
      EXPECT_EQ(j["static"], json::array({1, 0}));
      EXPECT_EQ(j["detour_xy"], json::array({5.0, 7.0, 6.0, 8.0}));
    }
    for (const json& j : typed(f, "sim")) {
      ++sim_frames;
      EXPECT_EQ(j["people"], json::array({10.0, 11.0, 0.25}));
      EXPECT_EQ(j["boxes"], json::array({20.0, 19.5, 0.5, 0.4, 1.9}));
      EXPECT_EQ(j["discs"], json::array());
    }
  }
  EXPECT_EQ(avoidance_frames, 5);
  EXPECT_EQ(sim_frames, 10);
  const std::vector<std::string> snap = m.snapshot();
  EXPECT_EQ(typed(snap, "avoidance").size(), 1u);
  EXPECT_EQ(typed(snap, "sim").size(), 1u);
  // Giving way has a mode and a detour name of its own.
  a.mode = p3dx::avoidance_t::MODE_GIVING_WAY;
  a.detour = p3dx::avoidance_t::DETOUR_GIVE_WAY;
  ASSERT_TRUE(feed(m, "P3DX_AVOIDANCE", a));
  const auto giving = typed(m.snapshot(), "avoidance");
  ASSERT_EQ(giving.size(), 1u);
  EXPECT_EQ(giving[0]["mode"], "giving way");
  EXPECT_EQ(giving[0]["detour"], "give way");
  m.reset();
  EXPECT_TRUE(typed(m.snapshot(), "sim").empty());
}

// The particle filter's thinned belief goes to the page as flat [x, y, theta, ...] with the
// set's size, at most twice a second, and in a new page's snapshot.
TEST(ViewModel, ParticleFrames) {
  ViewModel m("p3dx");
  p3dx::particles_t c{};
  c.total = 900;
  c.n = 2;
  c.x = {1.25f, 2.5f};
  c.y = {3.0f, 4.0f};
  c.theta = {0.5f, -1.5f};
  c.weight = {0.001f, 0.001f};
  int frames = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s at 100 Hz
    ASSERT_TRUE(feed(m, "P3DX_PARTICLES", c));
    for (const json& j : typed(m.due(i * 10000), "particles")) {
      ++frames;
      EXPECT_EQ(j["robot"], "p3dx");
      EXPECT_EQ(j["total"], 900);
      EXPECT_EQ(j["poses"], json::array({1.25, 3.0, 0.5, 2.5, 4.0, -1.5}));
    }
  }
  EXPECT_EQ(frames, 2);
  EXPECT_EQ(typed(m.snapshot(), "particles").size(), 1u);
  m.reset();
  EXPECT_TRUE(typed(m.snapshot(), "particles").empty());
}

std::string writeLog(const std::string& name) {
  const std::string path = testing::TempDir() + name;
  telemetry::LogWriter w(path);
  p3dx::plan_t p{};
  p.n = 0;
  p.n_waypoints = 0;
  const std::vector<std::uint8_t> pb = telemetry::encode(p);
  w.write(1000000, "P3DX_PLAN", pb.data(), pb.size());
  for (int i = 0; i <= 100; ++i) {  // 10 s at 10 Hz, x = t
    const std::vector<std::uint8_t> b = telemetry::encode(state(i * 100000, i * 0.1));
    w.write(1000000 + i * 100000, "P3DX_STATE", b.data(), b.size());
    w.write(1000000 + i * 100000, "OTHER_STATE", b.data(), b.size());
  }
  EXPECT_TRUE(w.close());
  return path;
}

double lastX(ViewFleet& m, std::int64_t now_us) {
  for (const json& j : typed(m.due(now_us), "state")) return j["pose"][0].get<double>();
  return -1.0;
}

TEST(LogReplay, PlaysPausesSeeksAndStopsAtTheEnd) {
  ViewFleet m({"p3dx"});
  LogReplay r(writeLog("/view_replay.lcmlog"), m);
  EXPECT_DOUBLE_EQ(r.duration(), 10.0);
  EXPECT_TRUE(r.playing());
  EXPECT_FALSE(r.advance(1.0));
  EXPECT_DOUBLE_EQ(lastX(m, 0), 1.0);
  r.control({false, std::nullopt, std::nullopt});
  r.advance(5.0);
  EXPECT_DOUBLE_EQ(r.position(), 1.0);  // paused
  r.control({std::nullopt, std::nullopt, 7.5});
  EXPECT_TRUE(r.advance(0.0));  // rebuilt: the server resends snapshots
  EXPECT_DOUBLE_EQ(lastX(m, 1000000), 7.5);
  r.control({true, 10.0, std::nullopt});
  r.advance(1.0);  // 10 s of log at 10x: past the end
  EXPECT_FALSE(r.playing());
  EXPECT_DOUBLE_EQ(r.position(), 10.0);
  EXPECT_DOUBLE_EQ(lastX(m, 2000000), 10.0);
  const json pos = json::parse(r.positionFrame());
  EXPECT_EQ(pos["playing"], false);
  EXPECT_EQ(pos["speed"], 10.0);
  r.control({true, std::nullopt, std::nullopt});  // play at the end: from the start again
  EXPECT_TRUE(r.advance(0.0));
  EXPECT_DOUBLE_EQ(r.position(), 0.0);
}

TEST(LogReplay, MissingOrForeignLogIsAClearError) {
  ViewFleet m({"alpha"});
  EXPECT_THROW(LogReplay(testing::TempDir() + "/no_such.lcmlog", m), std::runtime_error);
  EXPECT_THROW(LogReplay(writeLog("/view_foreign.lcmlog"), m), std::runtime_error);
}

}  // namespace
}  // namespace p3dx::view
