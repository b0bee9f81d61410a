// A WebSocket + HTTP server on one port (websocketpp over standalone asio), run by one thread of its own.
// Every callback and every send happens on that thread; other threads hand work to it with post().
//
// This header is compiled as C++17 as well (websocketpp 0.8.2's headers do not compile as C++20, so
// ws_server.cpp is built as C++17): it uses no C++20 features and no websocketpp types.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace ntvarm::viz {

using ClientId = std::uint64_t;

struct HttpResponse {
  int status = 404;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body = "not found\n";
};

struct WsServerOptions {
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: any free port (see WsServer::port())
  // A client must offer this WebSocket subprotocol; the server selects it (others are refused).
  std::string subprotocol = "foxglove.websocket.v1";
  // A client message larger than this closes that client's connection (code 1009, message too big).
  std::size_t max_message_bytes = 64 * 1024;
};

struct WsServerHandlers {
  std::function<void(ClientId)> on_open;
  std::function<void(ClientId)> on_close;
  std::function<void(ClientId, const std::string&)> on_text;
  std::function<void(ClientId, const std::string&)> on_binary;       // the bytes, in a string
  std::function<HttpResponse(const std::string& resource)> on_http;  // a plain GET (no upgrade)
  std::function<void(const std::string&)> log;                       // may be empty
};

class WsServer {
 public:
  // Binds and starts serving; throws std::runtime_error when the address cannot be bound.
  WsServer(const WsServerOptions& options, WsServerHandlers handlers);
  ~WsServer();  // closes every connection and joins the thread
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  std::uint16_t port() const;
  // Runs `task` on the server thread (any thread may call it).
  void post(std::function<void()> task);

  // Server thread only. False when the client is gone or the send failed.
  bool send_text(ClientId client, const std::string& text);
  bool send_binary(ClientId client, const void* data, std::size_t size);
  // Bytes queued for the client and not yet handed to the socket (its send queue).
  std::size_t buffered_bytes(ClientId client) const;
  void close(ClientId client, std::uint16_t code, const std::string& reason);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ntvarm::viz
