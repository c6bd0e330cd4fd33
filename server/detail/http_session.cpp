// HTTP on the protocol's port (docs/SERVER.md, the route table): GET /, /viewer.js,
// /character.glb, /audio/N.wav, /health; a WebSocket upgrade on any path goes to the protocol.
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <charconv>
#include <chrono>
#include <memory>
#include <optional>

#include "server/detail/sessions.h"

#ifdef ANIMA_HAVE_VIEWER
#include "viewer/viewer_assets.h"
#endif

namespace anima::server::detail {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
using tcp = boost::asio::ip::tcp;

constexpr auto kRequestTimeout = std::chrono::seconds(30);

#ifndef ANIMA_HAVE_VIEWER
constexpr std::string_view kPlaceholderPage =
    "<!doctype html><html><head><meta charset=\"utf-8\"><title>Anima</title></head><body>"
    "<h1>anima serve</h1><p>This build has no viewer page. The protocol (docs/SERVER.md) is on this "
    "port: open a WebSocket to <code>/</code>.</p></body></html>\n";
#endif

struct Reply {
  http::status status = http::status::ok;
  std::string_view type = "text/plain; charset=utf-8";
  std::string body;
};

// /audio/N.wav → N; 0 when the path is not of that form.
int audioNumber(std::string_view path) {
  constexpr std::string_view head = "/audio/", tail = ".wav";
  if (!path.starts_with(head) || !path.ends_with(tail) || path.size() <= head.size() + tail.size()) return 0;
  const std::string_view digits = path.substr(head.size(), path.size() - head.size() - tail.size());
  int n = 0;
  auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  return ec == std::errc() && p == digits.data() + digits.size() && n > 0 ? n : 0;
}

Reply route(std::string_view target, const Stage& stage) {
  const std::string_view path = target.substr(0, target.find('?'));
  if (path == "/" || path == "/index.html") {
#ifdef ANIMA_HAVE_VIEWER
    return {http::status::ok, "text/html; charset=utf-8", std::string(anima::viewer::indexHtml())};
#else
    return {http::status::ok, "text/html; charset=utf-8", std::string(kPlaceholderPage)};
#endif
  }
  if (path == "/viewer.js") {
#ifdef ANIMA_HAVE_VIEWER
    return {http::status::ok, "text/javascript; charset=utf-8", std::string(anima::viewer::viewerScript())};
#else
    return {http::status::not_found, "text/plain; charset=utf-8", "this build has no viewer\n"};
#endif
  }
  if (path == "/health") return {http::status::ok, "text/plain; charset=utf-8", "ok"};
  if (path == "/character.glb") {
    const auto& glb = stage.characterGlb();
    return {http::status::ok, "model/gltf-binary", std::string(glb.begin(), glb.end())};
  }
  if (const int n = audioNumber(path)) {
    if (auto wav = stage.audio(n)) return {http::status::ok, "audio/wav", std::string(wav->begin(), wav->end())};
    return {http::status::not_found, "text/plain; charset=utf-8", "no such audio (forgotten or never sent)\n"};
  }
  return {http::status::not_found, "text/plain; charset=utf-8", "not found\n"};
}

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, Stage& stage) : stream_(std::move(socket)), stage_(stage) {}

  void start() { read(); }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(16 * 1024);
    parser_->body_limit(64 * 1024);
    stream_.expires_after(kRequestTimeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, size_t) { self->onRead(ec); });
  }

  void onRead(beast::error_code ec) {
    if (ec == http::error::end_of_stream) return close();
    if (ec) {
      // A request too large or malformed gets an answer; a timeout or a reset just a close.
      if (ec == http::error::header_limit || ec == http::error::body_limit)
        return answer({http::status::payload_too_large, "text/plain; charset=utf-8", "request too large\n"}, 11, false);
      if (ec.category() == http::make_error_code(http::error::bad_target).category())
        return answer({http::status::bad_request, "text/plain; charset=utf-8", "bad request\n"}, 11, false);
      return close();
    }
    http::request<http::string_body> req = parser_->release();
    if (beast::websocket::is_upgrade(req)) {
      stream_.expires_never();
      startWebSocketSession(std::move(stream_), std::move(req), stage_);
      return;
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      return answer({http::status::method_not_allowed, "text/plain; charset=utf-8", "GET only\n"}, req.version(),
                    req.keep_alive());
    }
    Reply reply = route(req.target(), stage_);
    if (req.method() == http::verb::head) {
      const size_t size = reply.body.size();
      reply.body.clear();
      return answer(std::move(reply), req.version(), req.keep_alive(), size);
    }
    answer(std::move(reply), req.version(), req.keep_alive());
  }

  void answer(Reply reply, unsigned version, bool keep_alive, std::optional<size_t> head_size = std::nullopt) {
    auto res = std::make_shared<http::response<http::string_body>>(reply.status, version);
    res->set(http::field::server, "anima/serve");
    res->set(http::field::content_type, reply.type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(keep_alive);
    res->body() = std::move(reply.body);
    res->prepare_payload();
    if (head_size) res->content_length(*head_size);
    stream_.expires_after(kRequestTimeout);
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, size_t) {
      if (ec || !res->keep_alive()) return self->close();
      self->read();
    });
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.close();
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  Stage& stage_;
};

}  // namespace

void startHttpSession(tcp::socket socket, Stage& stage) {
  beast::error_code ec;
  socket.set_option(tcp::no_delay(true), ec);
  std::make_shared<HttpSession>(std::move(socket), stage)->start();
}

}  // namespace anima::server::detail
