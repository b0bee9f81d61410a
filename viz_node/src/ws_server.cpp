// Built as C++17: see ws_server.hpp.
#include "ntvarm/viz/ws_server.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace ntvarm::viz {

namespace {
using Endpoint = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
}  // namespace

struct WsServer::Impl {
  WsServerOptions options;
  WsServerHandlers handlers;
  mutable Endpoint endpoint;  // get_con_from_hdl is not const
  std::map<ClientId, Handle> clients;
  std::map<Handle, ClientId, std::owner_less<Handle>> ids;
  ClientId next_id = 1;
  std::uint16_t port = 0;
  std::thread thread;

  void log(const std::string& line) const {
    if (handlers.log) handlers.log(line);
  }

  // A handler that throws must not take the server thread down with it.
  template <typename F>
  void guarded(const char* what, F&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      log(std::string("ws server: ") + what + ": " + e.what());
    }
  }

  Endpoint::connection_ptr connection(ClientId client) const {
    const auto it = clients.find(client);
    if (it == clients.end()) return nullptr;
    std::error_code ec;
    auto con = endpoint.get_con_from_hdl(it->second, ec);
    return ec ? nullptr : con;
  }

  void forget(Handle h) {
    const auto it = ids.find(h);
    if (it == ids.end()) return;
    const ClientId id = it->second;
    ids.erase(it);
    clients.erase(id);
    guarded("close handler", [&] {
      if (handlers.on_close) handlers.on_close(id);
    });
  }
};

WsServer::WsServer(const WsServerOptions& options, WsServerHandlers handlers)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = options;
  s.handlers = std::move(handlers);
  Endpoint& e = s.endpoint;
  e.clear_access_channels(websocketpp::log::alevel::all);
  e.clear_error_channels(websocketpp::log::elevel::all);
  e.init_asio();
  e.set_reuse_addr(true);
  e.set_max_message_size(options.max_message_bytes);
  e.set_max_http_body_size(options.max_message_bytes);
  e.set_open_handshake_timeout(5000);
  e.set_close_handshake_timeout(2000);

  e.set_validate_handler([&s](Handle h) {
    auto con = s.endpoint.get_con_from_hdl(h);
    const auto& offered = con->get_requested_subprotocols();
    if (std::find(offered.begin(), offered.end(), s.options.subprotocol) == offered.end()) {
      con->set_status(websocketpp::http::status_code::bad_request);
      con->set_body("subprotocol " + s.options.subprotocol + " required\n");
      return false;
    }
    con->select_subprotocol(s.options.subprotocol);
    return true;
  });
  e.set_open_handler([&s](Handle h) {
    const ClientId id = s.next_id++;
    s.clients[id] = h;
    s.ids[h] = id;
    s.guarded("open handler", [&] {
      if (s.handlers.on_open) s.handlers.on_open(id);
    });
  });
  e.set_close_handler([&s](Handle h) { s.forget(h); });
  e.set_fail_handler([&s](Handle h) { s.forget(h); });
  e.set_message_handler([&s](Handle h, Endpoint::message_ptr message) {
    const auto it = s.ids.find(h);
    if (it == s.ids.end()) return;
    const ClientId id = it->second;
    s.guarded("message handler", [&] {
      if (message->get_opcode() == websocketpp::frame::opcode::text) {
        if (s.handlers.on_text) s.handlers.on_text(id, message->get_payload());
      } else if (s.handlers.on_binary) {
        s.handlers.on_binary(id, message->get_payload());
      }
    });
  });
  e.set_http_handler([&s](Handle h) {
    auto con = s.endpoint.get_con_from_hdl(h);
    HttpResponse r;
    s.guarded("http handler", [&] {
      if (con->get_request().get_method() != "GET") {
        r = HttpResponse{405, "text/plain; charset=utf-8", "only GET\n"};
      } else if (s.handlers.on_http) {
        r = s.handlers.on_http(con->get_resource());
      }
    });
    con->set_status(static_cast<websocketpp::http::status_code::value>(r.status));
    con->replace_header("Content-Type", r.content_type);
    con->replace_header("Cache-Control", "no-store");
    // Foxglove (served from another origin) loads the robot description from here.
    con->replace_header("Access-Control-Allow-Origin", "*");
    con->set_body(r.body);
  });

  std::error_code ec;
  asio::ip::address address = asio::ip::make_address(options.bind_address, ec);
  if (ec) throw std::runtime_error("invalid bind address '" + options.bind_address + "'");
  e.listen(asio::ip::tcp::endpoint(address, options.port), ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + options.bind_address + ":" + std::to_string(options.port) +
                             ": " + ec.message());
  }
  e.start_accept(ec);
  if (ec) throw std::runtime_error("cannot accept connections: " + ec.message());
  const auto local = e.get_local_endpoint(ec);
  s.port = ec ? options.port : local.port();
  s.thread = std::thread([&s] {
    for (;;) {
      try {
        s.endpoint.run();
        return;
      } catch (const std::exception& ex) {
        s.log(std::string("ws server: ") + ex.what());
      }
    }
  });
}

WsServer::~WsServer() {
  Impl& s = *impl_;
  post([&s] {
    std::error_code ec;
    s.endpoint.stop_listening(ec);
    for (const auto& [id, h] : s.clients) {
      s.endpoint.close(h, websocketpp::close::status::going_away, "server stopping", ec);
    }
    s.endpoint.stop();
  });
  if (s.thread.joinable()) s.thread.join();
}

std::uint16_t WsServer::port() const { return impl_->port; }

void WsServer::post(std::function<void()> task) {
  Impl& s = *impl_;
  asio::post(s.endpoint.get_io_service(), [&s, task = std::move(task)] { s.guarded("task", task); });
}

bool WsServer::send_text(ClientId client, const std::string& text) {
  auto con = impl_->connection(client);
  if (!con) return false;
  return !con->send(text, websocketpp::frame::opcode::text);
}

bool WsServer::send_binary(ClientId client, const void* data, std::size_t size) {
  auto con = impl_->connection(client);
  if (!con) return false;
  return !con->send(data, size, websocketpp::frame::opcode::binary);
}

std::size_t WsServer::buffered_bytes(ClientId client) const {
  auto con = impl_->connection(client);
  return con ? con->get_buffered_amount() : 0;
}

void WsServer::close(ClientId client, std::uint16_t code, const std::string& reason) {
  auto con = impl_->connection(client);
  if (!con) return;
  std::error_code ec;
  con->close(code, reason, ec);
}

}  // namespace ntvarm::viz
