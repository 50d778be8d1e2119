#pragma once
/// \file memory.hpp
/// The memory a run will need, estimated from its options before anything is allocated, and
/// refused up front (exit 2, nothing written) when it is above what the machine has available:
/// a size inside the documented ranges (a 1000 x 1000 x 1000 object, 10^7 molecules) then fails
/// at once with the options, the estimate and the memory, not after minutes with a bare
/// std::bad_alloc. --max-memory sets the limit by hand (above the available memory, to run
/// anyway: the system may then swap or kill the run).
///
/// The costs are the peak resident memory per item of the apps' own runs, measured with
/// getrusage over sizes 10^4 ... 10^6 (Release, GCC 12, x86-64), rounded up; the test
/// app.memory_estimates measures them again at one size per scene and fails when an estimate
/// is off by more than 35 %. summary.json records the estimate and the measured peak.

#include "json.hpp"
#include "parameters.hpp"
#include "usage_error.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

namespace springs::app {

/// Peak resident memory per item [bytes], measured (see above).
namespace memory_cost {
inline constexpr double base = 56e6;                  ///< the app with no scene: code, libraries, buffers
inline constexpr double object_particle_2d = 600.0;   ///< a 2D lattice particle and its 4 springs
inline constexpr double object_particle_3d = 1600.0;  ///< a 3D lattice particle and its 13 springs
inline constexpr double floor_sphere = 64.0;          ///< a rigid sphere of bonus 1's floor
inline constexpr double circle = 16.0;                ///< a rigid circle (cylinder) of the surface
inline constexpr double net_particle = 700.0;         ///< a net particle of bonus 2 and its springs
inline constexpr double net_particle_static = 12500.0;  ///< the same with the static solve (LDL^T fill)
inline constexpr double gas_particle = 290.0;         ///< a molecule of the event-driven gas
/// A frame: the queued images (4 bytes per pixel, about 12 of them in flight) and the
/// renderer's colour and depth buffers at the supersampled size.
inline double frames(bool enabled, int width, int height, long supersample) {
  if (!enabled) return 0.0;
  const double pixels = static_cast<double>(width) * height;
  const double s = static_cast<double>(supersample);
  return 12.0 * 4.0 * pixels + 2.0 * 4.0 * pixels * s * s;
}
}  // namespace memory_cost

/// An estimate: the bytes, how they were counted, and the options that set them.
struct MemoryEstimate {
  double bytes = memory_cost::base;
  std::string options;  ///< e.g. "--rows/--cols/--layers"
  std::string counted;  ///< e.g. "1e+09 particles x 1600 B"
  void add(double items, double cost, const std::string& what) {
    bytes += items * cost;
    if (items * cost < 1e6) return;  // below a megabyte: not worth naming
    std::ostringstream s;
    s << std::setprecision(3) << items << " " << what << " x " << cost << " B";
    counted += (counted.empty() ? "" : " + ") + s.str();
  }
};

/// The memory the system can give a new run now [bytes]: MemAvailable of /proc/meminfo (free
/// memory plus the caches it can drop), or the physical memory where that file is missing.
inline double available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kib = 0.0;
  std::string unit;
  while (meminfo >> key >> kib >> unit) {
    if (key == "MemAvailable:") return kib * 1024.0;
  }
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

/// The largest resident memory of this process so far [bytes] (getrusage; Linux counts KiB).
inline double peak_memory_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) * 1024.0;
}

/// --max-memory: the limit [GiB]; 0 = the memory available when the run starts.
inline void add_memory_option(Parameters& p, double& limit_gib) {
  p.add("max-memory", limit_gib,
        "refuse a run whose estimated memory is above this; 0 = the memory available at the start "
        "(MemAvailable); set it higher to run anyway",
        "GiB", Range::closed(0, 1e6));
}

/// The estimate of the last check_memory [bytes] (0: none made), for summary.json.
inline double& checked_memory_estimate() {
  static double bytes = 0.0;
  return bytes;
}

/// summary.json's "memory": the estimate checked before the run and the measured peak.
inline Json memory_json() {
  Json j = Json::object();
  if (checked_memory_estimate() > 0.0) j["estimate_bytes"] = checked_memory_estimate();
  j["peak_bytes"] = peak_memory_bytes();
  return j;
}

/// Refuses (UsageError, before any output) a run whose estimate is above the limit.
inline void check_memory(const MemoryEstimate& e, double limit_gib) {
  checked_memory_estimate() = e.bytes;
  const double gib = 1024.0 * 1024.0 * 1024.0;
  const double available = available_memory_bytes();
  const double limit = limit_gib > 0.0 ? limit_gib * gib : available;
  if (!(limit > 0.0) || e.bytes <= limit) return;
  std::ostringstream m;
  m << std::setprecision(3) << (e.options.find('/') == std::string::npos ? "option " : "options ") << e.options << ": the run needs about " << e.bytes / gib << " GiB ("
    << e.counted << "), above the " << limit / gib << " GiB "
    << (limit_gib > 0.0 ? "of --max-memory" : "this machine has available") << " (allowed: at most the limit; "
    << "make the system smaller, or raise the limit with --max-memory GIB)";
  throw UsageError(m.str());
}

}  // namespace springs::app
