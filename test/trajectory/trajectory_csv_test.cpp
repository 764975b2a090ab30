#include "p3dx/trajectory/trajectory.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

namespace p3dx::trajectory {
namespace {

std::string writeTemp(const std::string& name, const std::string& content) {
  const std::string path = testing::TempDir() + "p3dx_traj_" + name;
  std::ofstream(path) << content;
  return path;
}

// The error message of readCsv on `content`, or "" if it did not throw.
std::string readError(const std::string& name, const std::string& content) {
  try {
    readCsv(writeTemp(name, content));
  } catch (const TrajectoryError& e) {
    return e.what();
  }
  return "";
}

// The numbers are printf's "%.6f" of each value (the exact binary value rounded half to even):
// ties at the sixth decimal, negative values that round to zero, values near a carry, the
// largest a trajectory holds and beyond, and a spread of random ones.
TEST(TrajectoryCsv, NumbersArePrintfsSixDecimals) {
  std::vector<double> values = {0.0,          -0.0,         1.0 / 128, -3.0 / 128, 5.0 / 1024,
                                -1e-9,        4.9e-324,     0.9999995, -0.9999995, 999999.9999996,
                                8589934591.5, 8589934592.0, 1e15,      -1e300,     0.1,
                                -2.675,       1234.5678905};
  std::uint64_t state = 7;
  for (int i = 0; i < 20000; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double unit = static_cast<double>(state >> 11) / 9007199254740992.0;  // [0, 1)
    values.push_back((unit - 0.5) * std::pow(10.0, i % 14 - 6));
    values.push_back(std::round(unit * 4096.0) / 128.0);  // ties every 1/128
  }
  for (std::size_t i = 0; i < values.size(); i += 8) {
    Trajectory traj(1);
    Sample& s = traj[0];
    double* fields[8] = {&s.t, &s.x, &s.y, &s.theta, &s.v, &s.omega, &s.curvature, &s.s};
    std::string expected;
    for (std::size_t k = 0; k < 8; ++k) {
      *fields[k] = values[(i + k) % values.size()];
      char buf[400];
      std::snprintf(buf, sizeof buf, "%.6f%c", *fields[k], k == 7 ? '\n' : ',');
      expected += buf;
    }
    const std::string text = csvText(traj);
    ASSERT_EQ(text.substr(text.find('\n') + 1), expected);
  }
}

TEST(TrajectoryCsv, RoundTrips) {
  Trajectory traj;
  for (int i = 0; i < 5; ++i) {
    Sample s;
    s.t = 0.1 * i;
    s.x = 1.0 + 0.0123456 * i;
    s.y = -2.0 + 0.5 * i;
    s.theta = -3.0 + i;
    s.v = 0.05 * i;
    s.omega = 0.01 * i;
    s.curvature = i > 0 ? s.omega / s.v : 0.0;
    s.s = 0.2 * i;
    traj.push_back(s);
  }
  std::ostringstream os;
  writeCsv(os, traj);
  EXPECT_EQ(os.str().substr(0, os.str().find('\n')), "t,x,y,theta,v,omega,curvature,s");
  const Trajectory back = readCsv(writeTemp("roundtrip.csv", os.str()));
  ASSERT_EQ(back.size(), traj.size());
  for (std::size_t i = 0; i < traj.size(); ++i) {
    EXPECT_NEAR(back[i].t, traj[i].t, 1e-6);
    EXPECT_NEAR(back[i].x, traj[i].x, 1e-6);
    EXPECT_NEAR(back[i].y, traj[i].y, 1e-6);
    EXPECT_NEAR(back[i].theta, traj[i].theta, 1e-6);
    EXPECT_NEAR(back[i].v, traj[i].v, 1e-6);
    EXPECT_NEAR(back[i].omega, traj[i].omega, 1e-6);
    EXPECT_NEAR(back[i].curvature, traj[i].curvature, 1e-6);
    EXPECT_NEAR(back[i].s, traj[i].s, 1e-6);
  }
}

TEST(TrajectoryCsv, AcceptsTheSixRequiredColumnsOnly) {
  const Trajectory t = readCsv(writeTemp("six.csv",
                                         "t,x,y,theta,v,omega\n0,0,0,0,0,0\n"
                                         "0.1,0.3,0.4,0,0.5,0.25\n"));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_NEAR(t[1].s, 0.5, 1e-12);
  EXPECT_NEAR(t[1].curvature, 0.5, 1e-12);
}

// readCsv once read whatever it was given: a FIFO without a writer blocked p3dxd's start-up
// forever and /dev/zero grew a line until memory ran out (docs/robustness.md).
TEST(TrajectoryCsv, RefusesWhatIsNotARegularFileWithoutBlocking) {
  const std::string fifo = testing::TempDir() + "p3dx_traj_fifo.csv";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string error;
  try {
    readCsv(fifo);
  } catch (const TrajectoryError& e) {
    error = e.what();
  }
  ::unlink(fifo.c_str());
  EXPECT_NE(error.find("is a FIFO, not a regular file"), std::string::npos) << error;
  try {
    readCsv("/dev/zero");
    ADD_FAILURE() << "/dev/zero was read";
  } catch (const TrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: is a character device"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(readCsv(testing::TempDir()), TrajectoryError);
}

TEST(TrajectoryCsv, ErrorsNameTheFileAndLine) {
  EXPECT_NE(readError("missing_dir/none.csv", "").find("cannot open"), std::string::npos);
  EXPECT_NE(readError("empty.csv", "").find("empty"), std::string::npos);
  std::string e = readError("header.csv", "t,x,y,heading,v,omega\n0,0,0,0,0,0\n0.1,0,0,0,0,0\n");
  EXPECT_NE(e.find(":1:"), std::string::npos) << e;
  EXPECT_NE(e.find("heading"), std::string::npos) << e;
  e = readError("fields.csv", "t,x,y,theta,v,omega\n0,0,0,0,0,0\n0.1,0,0,0,0\n");
  EXPECT_NE(e.find("fields.csv:3:"), std::string::npos) << e;
  e = readError("number.csv", "t,x,y,theta,v,omega\n0,0,0,0,0,0\n0.1,0,abc,0,0,0\n");
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("'abc'"), std::string::npos) << e;
  e = readError("nan.csv", "t,x,y,theta,v,omega\n0,0,0,0,0,0\n0.1,0,nan,0,0,0\n");
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
  e = readError("time.csv", "t,x,y,theta,v,omega\n0,0,0,0,0,0\n0.1,0,0,0,0,0\n0.1,0,0,0,0,0\n");
  EXPECT_NE(e.find(":4:"), std::string::npos) << e;
  EXPECT_NE(e.find("increase"), std::string::npos) << e;
  e = readError("one.csv", "t,x,y,theta,v,omega\n0,0,0,0,0,0\n");
  EXPECT_NE(e.find("at least two"), std::string::npos) << e;
}

}  // namespace
}  // namespace p3dx::trajectory
