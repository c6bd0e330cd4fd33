// `anima serve --stdio` (docs/SERVER.md): the protocol as JSON lines. A reader thread splits the
// input into lines; the main thread runs the stage: each line as it arrives, a frame at every
// deadline k / fps, until the input has ended and every block with it.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <deque>
#include <istream>
#include <memory>
#include <mutex>
#include <ostream>
#include <thread>

#include "server/protocol.h"
#include "server/server.h"
#include "server/stage.h"

namespace anima::server {
namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) { g_stop.store(true); }

// Lines from the reader thread. A line over kMaxFrameBytes is cut off and flagged.
struct Inbox {
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<std::string> lines;
  std::deque<bool> too_long;
  bool ended = false;
};

void readLines(std::istream& in, const std::shared_ptr<Inbox>& inbox) {
  std::streambuf* buf = in.rdbuf();
  std::string line;
  bool too_long = false;
  auto deliver = [&] {
    std::lock_guard lock(inbox->mutex);
    inbox->lines.push_back(std::move(line));
    inbox->too_long.push_back(too_long);
    inbox->ready.notify_one();
    line.clear();
    too_long = false;
  };
  for (;;) {
    const int c = buf ? buf->sbumpc() : std::char_traits<char>::eof();
    if (c == std::char_traits<char>::eof()) break;
    if (c == '\n') {
      deliver();
      continue;
    }
    if (line.size() < kMaxFrameBytes) {
      line.push_back(static_cast<char>(c));
    } else {
      too_long = true;
    }
  }
  if (!line.empty() || too_long) deliver();
  std::lock_guard lock(inbox->mutex);
  inbox->ended = true;
  inbox->ready.notify_one();
}

class StdioSink : public ClientSink {
 public:
  explicit StdioSink(std::ostream& out) : out_(out) {}
  void sendFeedback(const Feedback& feedback) override { out_ << feedbackJson(feedback) << '\n'; }
  void sendJson(const std::shared_ptr<const std::string>& json) override { out_ << *json << '\n'; }
  void sendPose(PoseFrame& frame) override { out_ << *frame.json() << '\n'; }

 private:
  std::ostream& out_;
};

bool blank(std::string_view line) { return line.find_first_not_of(" \t\r") == std::string_view::npos; }

}  // namespace

int serveStdio(const ServeOptions& options, std::istream& in, std::ostream& out, std::ostream& err) {
  StageOptions stage_options;
  stage_options.realizer = options.realizer;
  stage_options.stdio = true;
  stage_options.diagnostics = &err;
  std::string error;
  std::unique_ptr<Stage> stage = Stage::create(stage_options, &error);
  if (!stage) {
    err << (error.empty() ? "anima: cannot set up the stage" : error) << '\n';
    return 1;
  }
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  StdioSink sink(out);
  const int client = stage->connect(sink);
  out.flush();
  auto inbox = std::make_shared<Inbox>();
  std::thread reader([&in, inbox] { readLines(in, inbox); });

  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / stage->fps()));
  auto next = Clock::now() + period;
  bool ended = false;
  while (!g_stop.load() && out) {
    std::deque<std::string> lines;
    std::deque<bool> too_long;
    {
      std::unique_lock lock(inbox->mutex);
      // Short waits so that a signal is noticed while no input comes.
      const auto until = std::min(next, Clock::now() + std::chrono::milliseconds(100));
      inbox->ready.wait_until(lock, until, [&] { return !inbox->lines.empty() || (inbox->ended && !ended); });
      lines.swap(inbox->lines);
      too_long.swap(inbox->too_long);
      ended = inbox->ended;
    }
    for (size_t i = 0; i < lines.size(); ++i) {
      if (too_long[i]) {
        sink.sendJson(std::make_shared<const std::string>(errorJson("a line over 4 MiB is ignored", kBadFrame)));
      } else if (!blank(lines[i])) {
        stage->receiveLine(client, lines[i]);
      }
    }
    const auto now = Clock::now();
    if (now >= next) {
      stage->tick();
      next += period;
      if (next < now) next += period * ((now - next) / period + 1);
      if (ended && lines.empty() && !stage->busy()) break;
    }
    out.flush();
  }
  out.flush();
  stage->disconnect(client);
  if (ended) {
    reader.join();
  } else {
    reader.detach();  // blocked on input that may never come; the process ends without it
  }
  return 0;
}

}  // namespace anima::server
