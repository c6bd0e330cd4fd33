// Faults against `anima serve` (issue 13): binary garbage, text that is no command, invalid
// UTF-8, a 10 MB frame, half-closed and reset sockets, a client that never reads. Each gets an
// error frame or a close; a well-behaved client connected all along is served throughout.
#include <doctest/doctest.h>

#include <random>

#include "server/test_util.h"
#include "server/ws_client.h"

namespace anima::test {
namespace {

const std::string kBeat = R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="ID">)"
                          R"(<gesture id="g1" lexeme="BEAT"/></bml>)";

const std::string kUpgrade =
    "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";

std::string beat(const std::string& id) {
  std::string s = kBeat;
  s.replace(s.find("ID"), 2, id);
  return s;
}

// The well-behaved client: a round trip, and a block that starts at once.
void checkServed(WsClient& c, const std::string& block) {
  CHECK(c.pingPong(42));
  REQUIRE(c.sendText(beat(block)));
  std::vector<std::string> lines;
  CHECK(c.readFeedbackUntil(block + ":start", lines, 5000ms));
}

std::string errorCode(WsClient& c) {
  auto j = c.readJson("error", 5000ms);
  return j ? (*j)["code"].get<std::string>() : std::string("(none)");
}

}  // namespace

TEST_SUITE("server") {

TEST_CASE("framesThatAreNoCommandGetAnErrorMessageAndTheConnectionStays") {
  ServerProcess server(ANIMA_CLI, {"--no-idle"});
  requireStarted(server);
  WsClient c;
  connectPastHello(c, server);
  std::mt19937 rng(7);
  std::string garbage(5000, '\0');
  for (auto& ch : garbage) ch = static_cast<char>(rng());
  REQUIRE(c.sendBinary(garbage));
  CHECK(errorCode(c) == "BAD_FRAME");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"hello there", "BAD_FRAME"},
      {"", "BAD_FRAME"},
      {"   \n\t", "BAD_FRAME"},
      {"[1, 2]", "BAD_FRAME"},
      {"{oops", "BAD_JSON"},
      {"{\"dance\": 1}", "UNKNOWN_COMMAND"},
      {"{\"subscribe\": {\"poses\": \"yes\"}}", "UNKNOWN_COMMAND"},
      {"{\"subscribe\": {\"feedback\": \"some\"}}", "UNKNOWN_COMMAND"},
      {"{\"subscribe\": 3}", "UNKNOWN_COMMAND"},
      {"{\"submit\": 5}", "UNKNOWN_COMMAND"},
      {"{\"submit\": \"<bml/>\", \"name\": 3}", "UNKNOWN_COMMAND"},
  };
  for (const auto& item : cases) {
    const auto& text = item.first;  // not a structured binding: CAPTURE captures it (clang 14)
    const auto& code = item.second;
    CAPTURE(text);
    REQUIRE(c.sendText(text));
    CHECK(errorCode(c) == code);
  }
  // Markup that is not XML is a document that cannot be read: its answer, then a warning.
  REQUIRE(c.sendText("<bml id=\"x\""));
  auto submitted = c.readJson("submitted");
  REQUIRE(submitted);
  CHECK((*submitted)["ok"] == false);
  Frame w = c.read(5000ms);
  REQUIRE(w.ok);
  CHECK(w.data.find("type=\"PARSING_FAILURE\"") != std::string::npos);
  checkServed(c, "after1");
}

TEST_CASE("invalidUtf8InATextFrameClosesThatConnectionWith1007Only") {
  ServerProcess server(ANIMA_CLI, {"--no-idle"});
  requireStarted(server);
  WsClient good, bad;
  REQUIRE(good.connect(server.port()));
  REQUIRE(bad.connect(server.port()));
  REQUIRE(good.readJson("hello"));
  REQUIRE(bad.readJson("hello"));
  REQUIRE(bad.sendText("<bml id=\"\xff\xfe\"/>"));
  Frame f = bad.read(5000ms);
  CHECK_FALSE(f.ok);
  CHECK(f.ec == websocket::error::closed);
  CHECK(bad.closeReason().code == websocket::close_code::bad_payload);  // 1007
  checkServed(good, "utf1");
}

TEST_CASE("aFrameOver4MiBClosesThatConnectionWith1009") {
  ServerProcess server(ANIMA_CLI, {"--no-idle"});
  requireStarted(server);
  WsClient good;
  connectPastHello(good, server);
  {
    // The header of a 10 MB text frame is enough: the answer is a close frame with 1009.
    RawClient raw;
    REQUIRE(raw.connect(server.port()));
    REQUIRE(raw.send(kUpgrade));
    std::string out;
    REQUIRE(raw.readUntil(out, "\r\n\r\n", 5000ms));  // a client waits for the 101 (RFC 6455 4.1)
    std::string frame = {'\x81', static_cast<char>(0x80 | 127)};
    for (int shift = 56; shift >= 0; shift -= 8) frame += static_cast<char>((10'000'000ull >> shift) & 0xff);
    // Mask key 0 and the first KiB: small enough to be in the socket before the server answers
    // (a larger part may meet the reset that follows its close).
    frame += std::string(4, '\0') + std::string(1024, ' ');
    REQUIRE(raw.send(frame));
    CHECK(raw.readToClose(out, 5000ms));
    CHECK(out.rfind("HTTP/1.1 101", 0) == 0);
    CHECK(out.find(std::string("\x88\x02\x03\xf1", 4)) != std::string::npos);  // close, 1009
  }
  {
    // Sent whole: the connection ends (the close may be lost to the reset of the unread rest).
    WsClient big;
    connectPastHello(big, server);
    big.sendText("<bml>" + std::string(10'000'000, ' ') + "</bml>");
    Frame f = big.read(10000ms);
    CHECK_FALSE(f.ok);
    CHECK_FALSE(f.timed_out);
  }
  checkServed(good, "big1");
  // Under the limit is fine: 3 MiB of blanks around a block.
  WsClient ok;
  connectPastHello(ok, server);
  REQUIRE(ok.sendText(std::string(3u << 20, ' ') + beat("big2")));
  auto submitted = ok.readJson("submitted");
  REQUIRE(submitted);
  CHECK((*submitted)["blocks"] == nlohmann::json::array({"big2"}));
}

TEST_CASE("halfClosedResetAndGarbageSocketsAreClosedAndTheServerGoesOn") {
  ServerProcess server(ANIMA_CLI, {"--no-idle"});
  requireStarted(server);
  WsClient good;
  connectPastHello(good, server);
  {
    // Half a request, then the write side shut: closed without an answer.
    RawClient raw;
    REQUIRE(raw.connect(server.port()));
    REQUIRE(raw.send("GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\n"));
    raw.shutdownSend();
    std::string out;
    CHECK(raw.readToClose(out, 5000ms));
  }
  {
    // An upgraded connection whose client shuts its write side: the server lets go.
    RawClient raw;
    REQUIRE(raw.connect(server.port()));
    REQUIRE(raw.send(kUpgrade + "\x81\x85"));  // and half a frame
    raw.shutdownSend();
    std::string out;
    CHECK(raw.readToClose(out, 5000ms));
    CHECK(out.rfind("HTTP/1.1 101", 0) == 0);
  }
  {
    // Not HTTP at all (a TLS hello): 400 and a close.
    RawClient raw;
    REQUIRE(raw.connect(server.port()));
    REQUIRE(raw.send(std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11) + "\r\n\r\n"));
    std::string out;
    CHECK(raw.readToClose(out, 5000ms));
    CHECK(out.rfind("HTTP/1.1 400", 0) == 0);
  }
  // Connections dropped at once, some right after their upgrade.
  for (int i = 0; i < 40; ++i) {
    RawClient raw;
    REQUIRE(raw.connect(server.port()));
    if (i % 2) raw.send(kUpgrade);
  }
  checkServed(good, "half1");
  CHECK(server.alive());
}

TEST_CASE("aClientThatNeverReadsHasPoseFramesDroppedAndIsCutOffPast64MiB") {
  std::vector<std::string> ten;  // ten characters: frames of about 12 KB
  for (int i = 0; i < 10; ++i) ten.insert(ten.end(), {"--character", "c" + std::to_string(i)});
  ServerProcess server(ANIMA_CLI, ten);
  requireStarted(server);
  WsClient good;
  connectPastHello(good, server);
  const size_t rss_before = residentBytes(server.pid());

  // Pose frames wait at most kMaxQueuedPoses deep: after 3 s without reading, what arrives
  // is far fewer than the 90 frames made meanwhile, and then live frames again.
  {
    WsClient slow;
    REQUIRE(slow.connect(server.port(), 4096));
    REQUIRE(slow.readJson("hello"));
    REQUIRE(slow.sendText(R"({"subscribe":{"poses":true}})"));
    Frame first;
    do first = slow.read(5000ms);
    while (first.ok && !first.binary);
    REQUIRE(first.ok);
    const uint32_t n0 = poseHeader(first.data).frame;
    checkServed(good, "slow1");  // served while `slow` does not read
    std::this_thread::sleep_for(3000ms);
    uint32_t last = n0;
    int received = 0;
    while (last < n0 + 90) {
      Frame f = slow.read(5000ms);
      REQUIRE(f.ok);
      if (!f.binary) continue;
      last = poseHeader(f.data).frame;
      ++received;
    }
    CHECK(received < 80);
  }

  // Pongs are never dropped: 30 pings of 3 MiB unread make more than 64 MiB, and the server
  // cuts the client off instead.
  {
    WsClient hog;
    REQUIRE(hog.connect(server.port(), 4096));
    REQUIRE(hog.readJson("hello"));
    const std::string payload(3u << 20, 'x');
    for (int i = 0; i < 30; ++i)
      if (!hog.sendText("{\"ping\":\"" + payload + "\"}")) break;
    checkServed(good, "hog1");
    int pongs = 0;
    for (;;) {
      Frame f = hog.read(10000ms);
      if (!f.ok) {
        CHECK_FALSE(f.timed_out);
        break;
      }
      ++pongs;
    }
    CHECK(pongs < 30);
  }
  checkServed(good, "hog2");
  CHECK(server.alive());
  // What the hog made the server hold went with it (allocator slack allowed).
  std::this_thread::sleep_for(500ms);
  const size_t rss_after = residentBytes(server.pid());
  CAPTURE(rss_before);
  CAPTURE(rss_after);
#ifndef ANIMA_SANITIZED  // AddressSanitizer keeps freed memory in quarantine
  CHECK(rss_after < rss_before + (48u << 20));
#endif
}

}  // TEST_SUITE

}  // namespace anima::test
