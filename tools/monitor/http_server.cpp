#include "http_server.h"

#include <httplib.h>

#include <filesystem>
#include <stdexcept>

namespace hil::monitor {

namespace fs = std::filesystem;

HttpServer::HttpServer(Monitor& monitor, const std::string& host, int port, const std::string& web_root)
    : monitor_(monitor), host_(host), server_(std::make_unique<httplib::Server>()) {
  const fs::path root(web_root);
  const fs::path pub = root / "public";
  if (!fs::exists(pub / "index.html")) {
    throw std::runtime_error("hil monitor: no page at " + (pub / "index.html").string() + " (--web-root)");
  }
  const fs::path uplot = root / "node_modules" / "uplot" / "dist";
  charts_ = fs::exists(uplot / "uPlot.iife.min.js");

  auto json_reply = [](httplib::Response& res, const Json& j) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(j.dump(), "application/json");
  };
  server_->Get("/api/snapshot", [this, json_reply](const httplib::Request&, httplib::Response& res) {
    json_reply(res, monitor_.snapshot());
  });
  server_->Get("/api/history", [this, json_reply](const httplib::Request&, httplib::Response& res) {
    json_reply(res, monitor_.history());
  });
  server_->Get("/api/signals", [this, json_reply](const httplib::Request&, httplib::Response& res) {
    json_reply(res, monitor_.signals());
  });
  server_->Get("/api/all", [this, json_reply](const httplib::Request&, httplib::Response& res) {
    Json j;
    j["snapshot"] = monitor_.snapshot();
    j["history"] = monitor_.history();
    j["signals"] = monitor_.signals();
    j["charts"] = charts_;
    json_reply(res, j);
  });
  if (charts_ && !server_->set_mount_point("/vendor/uplot", uplot.string())) {
    throw std::runtime_error("hil monitor: cannot serve " + uplot.string());
  }
  if (!server_->set_mount_point("/", pub.string())) {
    throw std::runtime_error("hil monitor: cannot serve " + pub.string());
  }
  if (port == 0) {
    port_ = server_->bind_to_any_port(host);
    if (port_ <= 0) throw std::runtime_error("hil monitor: cannot bind " + host + " to any port");
  } else {
    if (!server_->bind_to_port(host, port)) {
      throw std::runtime_error("hil monitor: cannot bind " + host + ":" + std::to_string(port) + " (in use?)");
    }
    port_ = port;
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
}

HttpServer::~HttpServer() {
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string HttpServer::url() const { return "http://" + host_ + ":" + std::to_string(port_) + "/"; }

}  // namespace hil::monitor
