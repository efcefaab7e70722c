#pragma once
// The page of `hil monitor --http HOST:PORT`: static files from the web root
// (tools/web/public), the charting package from tools/web/node_modules
// (installed by tools/web/install.sh; nothing is fetched at run time), and
// the monitor's JSON:
//   GET /api/snapshot   the newest snapshot (schema hil-monitor-snapshot/1)
//   GET /api/history    loop latency per snapshot (latency over time)
//   GET /api/signals    key signals z_s, f_a, f_d, i_sv, lambda1..5
//   GET /api/all        {snapshot, history, signals} in one response (what the page polls)

#include <memory>
#include <string>
#include <thread>

#include "hil/monitor/monitor.h"

namespace httplib {
class Server;
}

namespace hil::monitor {

class HttpServer {
 public:
  /// Binds `host:port` (port 0: any free port) and serves from a thread.
  /// @throws std::runtime_error if the address cannot be bound or web_root has no public/index.html
  HttpServer(Monitor& monitor, const std::string& host, int port, const std::string& web_root);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  int port() const noexcept { return port_; }
  std::string url() const;
  /// False when the charting package is not installed (the page then shows tables only).
  bool charts_available() const noexcept { return charts_; }

 private:
  Monitor& monitor_;
  std::string host_;
  int port_ = 0;
  bool charts_ = false;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
};

}  // namespace hil::monitor
