#pragma once
// Test clients of `anima serve`: the server started as a child process (its port read from its
// standard error), a WebSocket client (Boost.Beast) whose reads end after a timeout, raw TCP for
// the fault cases, and the stdio form through pipes.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace anima::test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using namespace std::chrono_literals;

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Resident set size of a process, bytes (VmRSS of /proc/PID/status); 0 when it is gone.
inline size_t residentBytes(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  return 0;
}

// `anima serve --port 0 ARGS` as a child process. Its standard error goes to a file, read for
// the "listening on" line; with stdio, its standard input and output are pipes.
class ServerProcess {
 public:
  ServerProcess(const std::string& anima, const std::vector<std::string>& args, bool stdio = false) {
    static int counter = 0;
    err_path_ = (std::filesystem::temp_directory_path() /
                 ("anima_serve_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".err"))
                    .string();
    int in_pipe[2] = {-1, -1}, out_pipe[2] = {-1, -1};
    if (stdio && (::pipe(in_pipe) != 0 || ::pipe(out_pipe) != 0)) return;
    std::vector<std::string> argv_s = {anima, "serve"};
    argv_s.insert(argv_s.end(), {stdio ? "--stdio" : "--port", stdio ? "" : "0"});
    if (stdio) argv_s.pop_back();
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      const int err = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(err, 2);
      if (stdio) {
        ::dup2(in_pipe[0], 0);
        ::dup2(out_pipe[1], 1);
        ::close(in_pipe[1]);
        ::close(out_pipe[0]);
      }
      std::vector<char*> argv;
      for (auto& a : argv_s) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    if (stdio) {
      ::close(in_pipe[0]);
      ::close(out_pipe[1]);
      stdin_ = in_pipe[1];
      stdout_ = out_pipe[0];
      return;
    }
    // The port, from the first line of its standard error.
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (std::chrono::steady_clock::now() < deadline && alive()) {
      const std::string err = slurp(err_path_);
      const std::string key = "anima: listening on http://127.0.0.1:";
      if (size_t p = err.find(key); p != std::string::npos && err.find('\n', p) != std::string::npos) {
        port_ = std::stoi(err.substr(p + key.size()));
        return;
      }
      std::this_thread::sleep_for(20ms);
    }
  }
  ~ServerProcess() {
    stop();
    std::filesystem::remove(err_path_);
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string stderrText() const { return slurp(err_path_); }

  bool alive() {
    if (exited_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
      return false;
    }
    return true;
  }
  // Exit status once exited: >= 0 the code, -N killed by signal N; nullopt while running.
  std::optional<int> waitExit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (alive() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
    if (!exited_) return std::nullopt;
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -WTERMSIG(status_);
  }
  // SIGTERM, then SIGKILL after 5 s. The exit status as waitExit gives it.
  std::optional<int> stop() {
    closeStdin();
    if (stdout_ >= 0) ::close(stdout_);
    stdout_ = -1;
    if (pid_ <= 0) return std::nullopt;
    if (alive()) ::kill(pid_, SIGTERM);
    auto status = waitExit(5000ms);
    if (!status) {
      ::kill(pid_, SIGKILL);
      status = waitExit(5000ms);
    }
    return status;
  }

  // --stdio: one line to its standard input; its next output line (nullopt: timeout or end).
  void writeLine(const std::string& line) {
    std::string s = line + "\n";
    size_t off = 0;
    while (off < s.size()) {
      ssize_t n = ::write(stdin_, s.data() + off, s.size() - off);
      if (n <= 0) return;
      off += static_cast<size_t>(n);
    }
  }
  void closeStdin() {
    if (stdin_ >= 0) ::close(stdin_);
    stdin_ = -1;
  }
  std::optional<std::string> readLine(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (size_t nl = out_buf_.find('\n'); nl != std::string::npos) {
        std::string line = out_buf_.substr(0, nl);
        out_buf_.erase(0, nl + 1);
        return line;
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || stdout_ < 0) return std::nullopt;
      pollfd p{stdout_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char buf[65536];
      ssize_t n = ::read(stdout_, buf, sizeof buf);
      if (n <= 0) return std::nullopt;
      out_buf_.append(buf, static_cast<size_t>(n));
    }
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  bool exited_ = false;
  int status_ = 0;
  std::string err_path_;
  int stdin_ = -1, stdout_ = -1;
  std::string out_buf_;
};

struct Frame {
  bool ok = false;  // false: error (closed, timeout)
  bool binary = false;
  std::string data;
  beast::error_code ec;
  bool timed_out = false;
};

// A WebSocket client on its own io_context; every read ends within its timeout.
class WsClient {
 public:
  WsClient() : ws_(io_) {}

  // rcvbuf_bytes > 0: the socket's receive buffer (a small one makes a non-reader's backlog
  // pile up on the server rather than in this kernel).
  bool connect(int port, int rcvbuf_bytes = 0, const std::string& path = "/") {
    beast::error_code ec;
    auto& sock = beast::get_lowest_layer(ws_).socket();
    sock.open(tcp::v4(), ec);
    if (rcvbuf_bytes > 0) sock.set_option(asio::socket_base::receive_buffer_size(rcvbuf_bytes), ec);
    sock.connect(tcp::endpoint(asio::ip::address_v4::loopback(), static_cast<unsigned short>(port)), ec);
    if (ec) return false;
    sock.set_option(tcp::no_delay(true), ec);
    ws_.read_message_max(64u << 20);
    ws_.handshake("127.0.0.1", path, ec);
    return !ec;
  }

  bool sendText(const std::string& text) {
    beast::error_code ec;
    ws_.text(true);
    ws_.write(asio::buffer(text), ec);
    return !ec;
  }
  bool sendBinary(const std::string& bytes) {
    beast::error_code ec;
    ws_.binary(true);
    ws_.write(asio::buffer(bytes), ec);
    return !ec;
  }

  Frame read(std::chrono::milliseconds timeout = 10000ms) {
    Frame f;
    if (broken_) return f;
    beast::flat_buffer buffer;
    bool done = false;
    ws_.async_read(buffer, [&](beast::error_code ec, size_t) {
      f.ec = ec;
      done = true;
    });
    io_.restart();
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done && std::chrono::steady_clock::now() < deadline) io_.run_one_until(deadline);
    if (!done) {
      beast::get_lowest_layer(ws_).socket().cancel();
      io_.restart();
      io_.run();
      f.timed_out = true;
      broken_ = true;
      return f;
    }
    if (f.ec) {
      broken_ = true;
      return f;
    }
    f.ok = true;
    f.binary = ws_.got_binary();
    f.data = beast::buffers_to_string(buffer.data());
    return f;
  }

  // Reads until a text frame that is JSON with "type" == type (nullopt: none in time).
  std::optional<nlohmann::json> readJson(const std::string& type, std::chrono::milliseconds timeout = 10000ms,
                                         std::vector<std::string>* feedback = nullptr) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      Frame f = read(left);
      if (!f.ok) return std::nullopt;
      if (f.binary) continue;
      if (!f.data.empty() && f.data[0] == '<') {
        if (feedback) feedback->push_back(f.data);
        continue;
      }
      auto j = nlohmann::json::parse(f.data, nullptr, false);
      if (j.is_object() && j.value("type", "") == type) return j;
    }
  }

  // Reads feedback lines until one contains `needle` (it included); JSON and binary frames are
  // skipped. False on timeout or close.
  bool readFeedbackUntil(const std::string& needle, std::vector<std::string>& lines,
                         std::chrono::milliseconds timeout = 15000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      Frame f = read(left);
      if (!f.ok) return false;
      if (f.binary || f.data.empty() || f.data[0] != '<') continue;
      lines.push_back(f.data);
      if (f.data.find(needle) != std::string::npos) return true;
    }
  }

  // Round trip: a ping answered in time, with whatever came before it skipped.
  bool pingPong(int value, std::chrono::milliseconds timeout = 10000ms) {
    if (!sendText("{\"ping\":" + std::to_string(value) + "}")) return false;
    auto j = readJson("pong", timeout);
    return j && (*j)["pong"] == value;
  }

  websocket::close_reason closeReason() const { return ws_.reason(); }
  websocket::stream<beast::tcp_stream>& stream() { return ws_; }

 private:
  asio::io_context io_;
  websocket::stream<beast::tcp_stream> ws_;
  bool broken_ = false;
};

// Raw TCP to the server (requests by hand for the fault cases).
class RawClient {
 public:
  bool connect(int port) {
    beast::error_code ec;
    sock_.connect(tcp::endpoint(asio::ip::address_v4::loopback(), static_cast<unsigned short>(port)), ec);
    return !ec;
  }
  bool send(const std::string& bytes) {
    beast::error_code ec;
    asio::write(sock_, asio::buffer(bytes), ec);
    return !ec;
  }
  void shutdownSend() {
    beast::error_code ec;
    sock_.shutdown(tcp::socket::shutdown_send, ec);
  }
  // Reads until `out` holds `needle` (true) or the close or timeout (false).
  bool readUntil(std::string& out, const std::string& needle, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (out.find(needle) == std::string::npos)
      if (readSome(out, deadline) != Read::Data) return false;
    return true;
  }
  // Everything until the server closes (true) or the timeout (false).
  bool readToClose(std::string& out, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const Read r = readSome(out, deadline);
      if (r != Read::Data) return r == Read::Closed;
    }
  }

 private:
  enum class Read { Data, Closed, TimedOut };
  Read readSome(std::string& out, std::chrono::steady_clock::time_point deadline) {
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return Read::TimedOut;
      pollfd p{sock_.native_handle(), POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char buf[65536];
      const ssize_t n = ::recv(sock_.native_handle(), buf, sizeof buf, 0);
      if (n <= 0) return Read::Closed;
      out.append(buf, static_cast<size_t>(n));
      return Read::Data;
    }
  }

  asio::io_context io_;
  tcp::socket sock_{io_};
};

// Pose frame fields (docs/SERVER.md).
template <typename T>
T le(const std::string& bytes, size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;  // the test machines are little-endian, as the frame is
}

struct PoseHeader {
  uint32_t frame = 0;
  double time_s = 0.0;
  uint16_t characters = 0, reserved = 0;
};

inline PoseHeader poseHeader(const std::string& bytes) {
  return {le<uint32_t>(bytes, 4), le<double>(bytes, 8), le<uint16_t>(bytes, 16), le<uint16_t>(bytes, 18)};
}

// GET path over HTTP/1.1: status and body (status 0: no answer).
inline std::pair<int, std::string> httpGet(int port, const std::string& path) {
  asio::io_context io;
  beast::tcp_stream stream(io);
  beast::error_code ec;
  stream.connect(tcp::endpoint(asio::ip::address_v4::loopback(), static_cast<unsigned short>(port)), ec);
  if (ec) return {0, {}};
  http::request<http::empty_body> req(http::verb::get, path, 11);
  req.set(http::field::host, "127.0.0.1");
  http::write(stream, req, ec);
  if (ec) return {0, {}};
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(256u << 20);
  http::read(stream, buffer, parser, ec);
  if (ec) return {0, {}};
  return {static_cast<int>(parser.get().result_int()), parser.get().body()};
}

}  // namespace anima::test
