#pragma once
// What every benchmark program prints about where and how it ran: the hardware line, the load,
// the date, its own command line, and process memory from /proc.
#include <string>

namespace afsim::bench {

/// "<CPU model>, <n> logical CPUs (<m> usable)" from /proc/cpuinfo and the thread count.
std::string hardware_line();
/// The three load averages of /proc/loadavg, or "n/a".
std::string load_average();
/// Now, as "YYYY-MM-DD HH:MM:SS UTC".
std::string utc_now();
/// argv joined by spaces, arguments with blanks or quotes in single quotes.
std::string command_line(int argc, char** argv);
/// VmRSS and VmHWM (peak RSS) of this process [kB] from /proc/self/status (0 if unavailable).
void read_rss_kb(long& rss_kb, long& hwm_kb);
/// printf-style formatting of one number.
std::string fmt(const char* format, double v);

}  // namespace afsim::bench
