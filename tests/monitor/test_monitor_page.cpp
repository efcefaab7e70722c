// The page of `hil monitor --http` in headless Chromium, on the real rig:
// tables and charts are present and update (tests/monitor/page_check.js,
// playwright-core driving Debian's chromium). Skipped, saying why, where
// chromium, node or tools/web's npm packages (tools/web/install.sh) are absent.
#include <gtest/gtest.h>

#include <cstdlib>

#include "prerequisite.h"
#include "rig_fixture.h"

namespace hil::monitor::test {
namespace {

/// "http://127.0.0.1:<port>/" from the monitor's "serving http://127.0.0.1:<port>/" line, "" until it is there.
std::string served_url(const std::string& log) {
  const std::string key = "serving http://127.0.0.1:";
  const auto at = log.find(key);
  if (at == std::string::npos) return "";
  std::size_t end = at + key.size();
  while (end < log.size() && log[end] >= '0' && log[end] <= '9') ++end;
  if (end == at + key.size() || end >= log.size() || log[end] != '/') return "";
  return log.substr(at + 8, end + 1 - (at + 8));
}

TEST(MonitorPage, TablesAndChartsUpdate) {
  const fs::path web = src("tools/web/node_modules");
  HIL_REQUIRE_PREREQUISITE(fs::exists("/usr/bin/chromium"), "no /usr/bin/chromium (apt-get install chromium)");
  HIL_REQUIRE_PREREQUISITE(std::system("node --version > /dev/null 2>&1") == 0, "no node (apt-get install nodejs)");
  HIL_REQUIRE_PREREQUISITE(fs::exists(web / "playwright-core") && fs::exists(web / "uplot"),
                           "tools/web's npm packages are not installed (run tools/web/install.sh)");
  constexpr std::uint32_t kDomain = 174;
  const fs::path dir = test_dir("page");
  {
    Rig rig(kDomain, dir);
    Child mon(monitor_args(kDomain, {"--http", "127.0.0.1:0", "--duration", "60", "--period", "0.5", "--quiet",
                                     "--json"}),
              dir / "monitor.out", dir / "monitor.err");
    std::string url;
    const auto until = std::chrono::steady_clock::now() + 15s;
    while (url.empty() && std::chrono::steady_clock::now() < until && !mon.poll()) {
      url = served_url(mon.err());
      if (url.empty()) std::this_thread::sleep_for(50ms);
    }
    ASSERT_FALSE(url.empty()) << mon.err();
    // Let the rig start stepping so the loop and the signals have data.
    std::this_thread::sleep_for(4s);
    const char* shot = std::getenv("HIL_MONITOR_SCREENSHOT");  // docs: where to save the page's picture
    Child check({"/usr/bin/env", "node", src("tests/monitor/page_check.js"), url, shot != nullptr ? shot : ""},
                dir / "check.out", dir / "check.err");
    const int code = check.wait(90s);
    std::cout << check.out();
    EXPECT_EQ(code, 0) << check.out() << check.err() << "\nmonitor: " << mon.err();
    rig.note_shm();
    mon.signal(SIGINT);
    EXPECT_EQ(mon.wait(10s), 0) << mon.err();
    rig.stop();
    EXPECT_TRUE(rig.leftovers().empty());
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hil::monitor::test
