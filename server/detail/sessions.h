#pragma once
// The connections of `anima serve` (Boost.Beast): an HTTP session per accepted socket, which
// answers the GET routes of docs/SERVER.md and hands a WebSocket upgrade to a WebSocket session,
// the stage's ClientSink for that client. Everything runs on the one io_context thread.

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>

#include "server/stage.h"

namespace anima::server::detail {

inline constexpr size_t kMaxQueuedBytes = 64u << 20;  // a client past this is disconnected
inline constexpr int kMaxQueuedPoses = 8;             // pose frames past this are dropped

// Serves HTTP on the accepted socket until it closes or upgrades. The stage must outlive the
// io_context the socket belongs to.
void startHttpSession(boost::asio::ip::tcp::socket socket, Stage& stage);

// Accepts the upgrade request and serves the protocol.
void startWebSocketSession(boost::beast::tcp_stream stream,
                           boost::beast::http::request<boost::beast::http::string_body> request, Stage& stage);

}  // namespace anima::server::detail
