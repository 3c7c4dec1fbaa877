#include "run_environment.hpp"

#include <cstdio>
#include <ctime>
#include <fstream>
#include <thread>

namespace afsim::bench {

namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

}  // namespace

std::string hardware_line() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0 && model.empty())
      model = trim(line.substr(line.find(':') + 1));
    if (line.rfind("processor", 0) == 0) ++n;
  }
  if (model.empty()) model = "unknown CPU";
  return model + ", " + std::to_string(n) + " logical CPUs (" +
         std::to_string(std::thread::hardware_concurrency()) + " usable)";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(in >> a >> b >> c)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", a, b, c);
  return buf;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (i) s += ' ';
    if (a.find_first_of(" \t\"'") != std::string::npos)
      s += "'" + a + "'";
    else
      s += a;
  }
  return s;
}

void read_rss_kb(long& rss_kb, long& hwm_kb) {
  rss_kb = hwm_kb = 0;
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) rss_kb = std::stol(line.substr(6));
    if (line.rfind("VmHWM:", 0) == 0) hwm_kb = std::stol(line.substr(6));
  }
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace afsim::bench
