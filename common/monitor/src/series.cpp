// The signal series of the monitor page: the time of a frame, points thinned to the window.
#include "monitor_impl.h"

namespace hil::monitor {

double Monitor::Impl::period_s() const {
  return opt.rig ? opt.rig->period_s() : (est_period_s > 0 ? est_period_s : 1e-3);
}

double Monitor::Impl::time_of(std::uint64_t seq) const { return static_cast<double>(seq) * period_s(); }

void Monitor::Impl::add_point(const char* name, double t, double v, bool always) {
  const double period = period_s();
  const double spacing = opt.signal_window_s / static_cast<double>(std::max<std::size_t>(opt.signal_points, 2));
  auto& s = series[name].points;
  if (!always && !s.empty() && t > s.back()[0] && t - s.back()[0] < spacing - 0.5 * period) return;
  if (!s.empty() && t < s.back()[0] - 1.0) s.clear();  // rig time went back: a new run
  s.push_back({t, std::isfinite(v) ? v : std::nan("")});
  while (s.size() > 1 && (s.front()[0] < t - opt.signal_window_s || s.size() > opt.signal_points)) s.pop_front();
}

}  // namespace hil::monitor
