#include "p3dx/trajectory/trajectory.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ostream>
#include <sstream>

#include "p3dx/io/files.hpp"

namespace p3dx::trajectory {
namespace {

std::vector<std::string> splitCommas(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream is(line);
  while (std::getline(is, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw TrajectoryError(path + ":" + std::to_string(line) + ": " + what);
}

// v with six decimals, the characters std::to_chars(fixed, 6) (and printf("%.6f")) write:
// the exact binary value rounded half to even, "-" for any negative value. Integer arithmetic
// for |v| < 2^33 (a trajectory's values), std::to_chars otherwise; 3x faster than to_chars.
char* fixed6(char* p, char* end, double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  // 2^33 (biased exponent 1023 + 33): v * 10^6 stays below 2^53, exactly an integer of 64 bits.
  if (biased >= 1023 + 33) return std::to_chars(p, end, v, std::chars_format::fixed, 6).ptr;
  if ((bits >> 63) != 0) *p++ = '-';
  // |v| = m * 2^e exactly (a subnormal: biased 0, no implicit bit).
  const std::uint64_t m =
      biased == 0 ? (bits & ((1ULL << 52) - 1)) : ((bits & ((1ULL << 52) - 1)) | (1ULL << 52));
  const int e = (biased == 0 ? 1 : biased) - 1075;
  constexpr std::uint64_t kMillion = 1000000;
  // round(|v| * 10^6) = round(m * 10^6 / 2^shift), shift >= 20 since |v| < 2^33.
  __extension__ using U128 = unsigned __int128;
  const U128 n = static_cast<U128>(m) * kMillion;  // < 2^73
  const int shift = -e;
  std::uint64_t q = 0;
  if (shift < 80) {
    q = static_cast<std::uint64_t>(n >> shift);
    const U128 rest = n - (static_cast<U128>(q) << shift);
    const U128 half = static_cast<U128>(1) << (shift - 1);
    if (rest > half || (rest == half && (q & 1) != 0)) ++q;
  }  // else below half a millionth: 0
  p = std::to_chars(p, end, q / kMillion).ptr;
  *p++ = '.';
  std::uint64_t f = q % kMillion;
  for (int i = 5; i >= 0; --i) {
    p[i] = static_cast<char>('0' + f % 10);
    f /= 10;
  }
  return p + 6;
}

}  // namespace

std::string csvText(const Trajectory& trajectory) {
  std::string text = "t,x,y,theta,v,omega,curvature,s\n";
  text.reserve(text.size() + trajectory.size() * 80);
  // Formatted as printf("%.6f") does, without parsing a format and the locale a number (a
  // 4000 x 4000 px mission has 24 000 rows).
  char buf[8 * 330];  // %.6f of the largest double is 317 characters
  for (const Sample& s : trajectory) {
    char* p = buf;
    const double values[8] = {s.t, s.x, s.y, s.theta, s.v, s.omega, s.curvature, s.s};
    for (int i = 0; i < 8; ++i) {
      p = fixed6(p, buf + sizeof buf - 1, values[i]);
      *p++ = i == 7 ? '\n' : ',';
    }
    text.append(buf, static_cast<std::size_t>(p - buf));
  }
  return text;
}

void writeCsv(std::ostream& out, const Trajectory& trajectory) {
  out << csvText(trajectory);
}

Trajectory readCsv(const std::string& path) {
  // A regular file of bounded size, like every other input (docs/robustness.md): a FIFO or
  // /dev/zero is refused without blocking and without reading it into memory.
  std::string text;
  try {
    text = io::readFile(path, kMaxCsvBytes);
  } catch (const io::FileError& e) {
    throw TrajectoryError(std::string(e.what()) + " (cannot open the trajectory file)");
  }
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  if (!std::getline(in, line)) throw TrajectoryError(path + ":1: empty file, expected a header");
  ++line_no;
  const std::vector<std::string> header = splitCommas(line);
  static const char* kRequired[] = {"t", "x", "y", "theta", "v", "omega"};
  if (header.size() < 6) fail(path, line_no, "header needs columns t,x,y,theta,v,omega");
  for (std::size_t i = 0; i < 6; ++i) {
    if (trim(header[i]) != kRequired[i]) {
      fail(path, line_no,
           "header column " + std::to_string(i + 1) + " is '" + trim(header[i]) + "', expected '" +
               kRequired[i] + "'");
    }
  }
  int curvature_col = -1;
  int s_col = -1;
  for (std::size_t i = 6; i < header.size(); ++i) {
    if (trim(header[i]) == "curvature") curvature_col = static_cast<int>(i);
    if (trim(header[i]) == "s") s_col = static_cast<int>(i);
  }
  Trajectory traj;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const std::vector<std::string> fields = splitCommas(line);
    if (fields.size() != header.size()) {
      fail(path, line_no,
           std::to_string(fields.size()) + " fields, the header has " +
               std::to_string(header.size()));
    }
    std::vector<double> v(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string f = trim(fields[i]);
      char* end = nullptr;
      errno = 0;
      v[i] = std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size() || errno == ERANGE || !std::isfinite(v[i])) {
        fail(path, line_no, "column '" + trim(header[i]) + "': '" + f + "' is not a finite number");
      }
    }
    Sample s;
    s.t = v[0];
    s.x = v[1];
    s.y = v[2];
    s.theta = v[3];
    s.v = v[4];
    s.omega = v[5];
    if (!traj.empty() && !(s.t > traj.back().t)) {
      std::ostringstream os;
      os << "t = " << s.t << " does not increase (previous " << traj.back().t << ")";
      fail(path, line_no, os.str());
    }
    s.curvature = curvature_col >= 0 ? v[static_cast<std::size_t>(curvature_col)]
                                     : (s.v > 0.0 ? s.omega / s.v : 0.0);
    if (s_col >= 0) {
      s.s = v[static_cast<std::size_t>(s_col)];
    } else if (!traj.empty()) {
      s.s = traj.back().s + std::hypot(s.x - traj.back().x, s.y - traj.back().y);
    }
    traj.push_back(s);
  }
  if (traj.size() < 2) {
    throw TrajectoryError(path + ": " + std::to_string(traj.size()) +
                          " sample(s), a trajectory needs at least two");
  }
  return traj;
}

}  // namespace p3dx::trajectory
