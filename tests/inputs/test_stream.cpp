// The live stream (adapters/stream/stream.hpp, issue 14 items 3 and 6): the recording format
// line by line from a pipe or UDP on loopback, and hostile input: oversized lines, binary
// garbage, NaN floods, bad times, bursts, stalls, a closed pipe; bounded memory, a message per
// rejected line naming it, no lost valid frame. The one TU of test_inputs with the counting
// allocator (next() must not allocate).
#include <adapters/recording/recording.hpp>
#include <adapters/stream/stream.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include <alloc_hook.hpp>

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace puppetry;
using namespace puppetry::stream;

namespace {

const std::string kDemo = PUPPETRY_SOURCE_DIR "/data/demo/performer.jsonl";

std::vector<std::string> demo_lines() {
  std::ifstream in(kDemo);
  std::vector<std::string> v;
  std::string s;
  while (std::getline(in, s)) v.push_back(s);
  return v;
}

/// Messages collected from both threads.
struct Messages {
  std::mutex m;
  std::vector<std::string> v;
  std::function<void(const std::string&)> sink() {
    return [this](const std::string& s) {
      std::lock_guard<std::mutex> l(m);
      v.push_back(s);
    };
  }
  std::size_t count(const std::string& what) {
    std::lock_guard<std::mutex> l(m);
    std::size_t n = 0;
    for (const auto& s : v) n += s.find(what) != std::string::npos;
    return n;
  }
  std::size_t size() {
    std::lock_guard<std::mutex> l(m);
    return v.size();
  }
};

/// A parser collecting frames.
struct Collect {
  RecordingLineDecoder dec;
  Messages msgs;
  std::vector<StreamFrame> frames;
  StreamParser<RecordingLineDecoder> parser;
  explicit Collect(StreamOptions o = {})
      : parser(dec, with_sink(o, msgs), [this](const StreamFrame& f) { frames.push_back(f); }) {}
  static StreamOptions with_sink(StreamOptions o, Messages& m) {
    o.message = m.sink();
    return o;
  }
  void feed(const std::string& s) { parser.feed(s.data(), s.size()); }
};

std::string frame_line(double t, double x = 0.1, int joints = 15) {
  TrackerFrame f;
  f.time = t;
  f.joint_count = joints;
  for (int j = 0; j < joints; ++j) {
    f.position[j] = Eigen::Vector3d(x + j * 0.01, 1.0 + j * 0.02, -0.5);
    f.confidence[j] = 1.0f;
  }
  std::string s;
  recording::frame_line(s, f);
  return s + "\n";
}

/// Every coordinate null (non-finite), confidences 1: the NaN flood a broken tracker sends.
std::string null_line(double t) {
  TrackerFrame f;
  f.time = t;
  f.joint_count = 15;
  for (int j = 0; j < 15; ++j) {
    f.position[j] = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    f.confidence[j] = 1.0f;
  }
  std::string s;
  recording::frame_line(s, f);
  return s + "\n";
}

std::string header15() {
  recording::Header h;
  return recording::header_line(h) + "\n";
}

long rss_kb() {
  std::ifstream in("/proc/self/statm");
  long size = 0, resident = 0;
  in >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

}  // namespace

PUPPETRY_ASSERT_SKELETON_SOURCE(StreamSource<>);

TEST_CASE("stream: the demo performer in random chunks gives the recording's frames", "[inputs][stream]") {
  const recording::Recording r = recording::read_recording(kDemo);
  REQUIRE(r.frames.size() > 1000);
  std::ifstream in(kDemo, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Collect c;
  std::mt19937 rng(7);
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - at, 1 + rng() % 3000);
    c.parser.feed(bytes.data() + at, n);
    at += n;
  }
  c.parser.finish();
  REQUIRE(c.frames.size() == r.frames.size());
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    const TrackerFrame& a = c.frames[k].frame;
    const TrackerFrame& b = r.frames[k];
    REQUIRE(a.time == b.time);
    REQUIRE(a.joint_count == b.joint_count);
    for (int j = 0; j < a.joint_count; ++j) {
      REQUIRE(a.position[j] == b.position[j]);
      REQUIRE(a.confidence[j] == b.confidence[j]);
    }
  }
  CHECK(c.dec.joints().name == "tracker15");
  CHECK(c.parser.stats().rejected() == 0);
  CHECK(c.msgs.size() == 0);
}

TEST_CASE("stream: hostile lines are rejected one by one naming the line and valid frames pass", "[inputs][stream]") {
  StreamOptions o;
  o.max_line = 4096;
  Collect c(o);
  c.feed(header15());                                       // line 1
  c.feed(frame_line(0.0));                                  // 2
  c.feed(std::string(100000, 'x') + "\n");                  // 3: oversized
  c.feed(frame_line(0.1));                                  // 4
  c.feed(std::string("{\"t\":0.2,\0\x01\xff garbage", 20) + "\n");  // 5: binary
  c.feed("{\"t\":0.3,\"p\":[[NaN,NaN,NaN]]}\n");            // 6: NaN is no JSON
  c.feed(frame_line(0.35, 0.1, 14));                        // 7: wrong joint count
  c.feed("[1,2,3]\n");                                      // 8: not an object
  c.feed(frame_line(0.05));                                 // 9: backwards
  c.feed(frame_line(1000.0));                               // 10: jumps ahead
  c.feed(frame_line(1e300));                                // 11: out of range
  c.feed("\n   \r\n");                                      // 12, 13: blank lines are skipped silently
  c.feed(null_line(0.4));                                   // 14: a NaN flood: every coordinate null
  c.feed(frame_line(0.5));                                  // 15
  c.feed("{\"t\":0.6,\"p\":");                              // 16: unterminated at EOF, malformed
  c.parser.finish();

  REQUIRE(c.frames.size() == 4);
  CHECK(c.frames[0].frame.time == 0.0);
  CHECK(c.frames[1].frame.time == 0.1);
  CHECK(c.frames[1].line == 4);
  CHECK(c.frames[2].line == 14);
  CHECK(c.frames[3].frame.time == 0.5);
  const StreamStats& s = c.parser.stats();
  CHECK(s.lines == 16);
  CHECK(s.oversized == 1);
  CHECK(s.binary == 1);
  CHECK(s.bad == 4);  // NaN, joint count, array, unterminated
  CHECK(s.time == 3);
  CHECK(s.rejected() == 9);
  CHECK(c.msgs.count("line 3: longer than 4096 bytes") == 1);
  CHECK(c.msgs.count("line 5: binary data") == 1);
  CHECK(c.msgs.count("line 6: bad JSON") == 1);
  CHECK(c.msgs.count("line 7: wrong joint count") == 1);
  CHECK(c.msgs.count("line 8: not a JSON object") == 1);
  CHECK(c.msgs.count("line 9: time goes backwards") == 1);
  CHECK(c.msgs.count("line 10: time jumps ahead") == 1);
  CHECK(c.msgs.count("line 11: frame time") == 1);
  CHECK(c.msgs.count("line 16: bad JSON") == 1);
  // The null flood: finite, untracked.
  const TrackerFrame& f = c.frames[2].frame;
  CHECK(s.untracked > 0);
  int untracked = 0;
  for (int j = 0; j < f.joint_count; ++j) {
    CHECK(f.position[j].allFinite());
    if (f.confidence[j] == 0.0f) ++untracked;
  }
  CHECK(untracked == 15);
  CHECK(s.untracked == 15);
}

TEST_CASE("stream: a restarted sender's clock is followed and a burst of bad lines is counted with thinned messages", "[inputs][stream]") {
  Collect c;
  c.feed(header15());
  for (int k = 0; k < 10; ++k) c.feed(frame_line(100.0 + k / 30.0));
  c.feed(header15());  // the sender restarts: its clock starts again at 0
  for (int k = 0; k < 10; ++k) c.feed(frame_line(k / 30.0));
  REQUIRE(c.frames.size() == 20);
  CHECK(c.parser.stats().restarts == 1);
  CHECK(c.frames[10].frame.time == Approx(c.frames[9].frame.time + 1.0));
  for (std::size_t k = 1; k < c.frames.size(); ++k) CHECK(c.frames[k].frame.time > c.frames[k - 1].frame.time);
  // Without a header: restart_after consecutive out-of-order frames re-base the clock.
  for (int k = 0; k < 40; ++k) c.feed(frame_line(-50.0 + k / 30.0));
  CHECK(c.parser.stats().restarts == 2);
  CHECK(c.parser.stats().time == 29);
  CHECK(c.frames.size() == 20 + 11);
  // 5000 bad lines: all counted, a bounded number of messages.
  const std::size_t before = c.msgs.size();
  for (int k = 0; k < 5000; ++k) c.feed("{\"t\":\n");
  CHECK(c.parser.stats().bad == 5000);
  CHECK(c.msgs.size() - before <= 10 + 1 + 5);
  CHECK(c.msgs.count("line 1062: bad JSON") == 1);  // the 1000th
}

TEST_CASE("stream: 100 000 malformed and valid lines through a pipe keep memory flat and the valid timeline intact",
          "[inputs][stream]") {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  Messages msgs;
  StreamOptions o;
  o.overflow = Overflow::kBlock;
  o.max_line = 8192;
  o.message = msgs.sink();
  o.timeout = 20;
  StreamSource<> src(fds[0], false, "pipe", o, RecordingLineDecoder(), true);
  const std::vector<std::string> demo = demo_lines();
  const int kLines = 100000;
  std::vector<double> expect;
  std::thread writer([&] {
    std::mt19937 rng(11);
    auto put = [&](const std::string& s) {
      for (std::size_t at = 0; at < s.size();) {
        const ssize_t n = ::write(fds[1], s.data() + at, s.size() - at);
        if (n <= 0) return;
        at += static_cast<std::size_t>(n);
      }
    };
    put(demo[0] + "\n");
    double t = 0;
    std::string junk;
    for (int k = 1; k < kLines; ++k) {
      const unsigned r = rng() % 8;
      if (r < 4) {  // a valid frame (the demo's positions, the stream's own clock)
        std::string s = demo[1 + k % (demo.size() - 1)];
        const std::size_t p = s.find(",\"p\"");
        t += 1.0 / 30.0;
        char b[40];
        std::snprintf(b, sizeof b, "{\"t\":%.17g", t);
        put(b + s.substr(p) + "\n");
        expect.push_back(t);
      } else if (r == 4) {
        put(std::string(10000 + rng() % 5000, 'a') + "\n");  // oversized
      } else if (r == 5) {
        junk.assign(1 + rng() % 200, '\x01');
        for (std::size_t i = 1; i < junk.size(); ++i) {
          junk[i] = static_cast<char>(rng() % 256);
          if (junk[i] == '\n') junk[i] = 0;
        }
        put(junk + "\n");  // binary garbage
      } else if (r == 6) {
        put("{\"t\":" + std::to_string(t + 0.001) + ",\"p\":[[NaN,1,2]]}\n");  // NaN flood
      } else {
        put("{\"t\":" + std::to_string(t - 5.0) + ",\"p\":[]}\n");  // wrong count (and backwards)
      }
    }
    ::close(fds[1]);
  });
  TrackerFrame f;
  std::vector<double> got;
  got.reserve(kLines);
  long rss_warm = 0;
  while (src.next(f)) {
    got.push_back(f.time);
    if (got.size() == 5000) rss_warm = rss_kb();
    for (int j = 0; j < f.joint_count; ++j) REQUIRE(f.position[j].allFinite());
  }
  writer.join();
  const long rss_end = rss_kb();
  WARN("100 000 lines: RSS after 5000 frames " << rss_warm << " kB, at the end " << rss_end << " kB; " << src.summary());
  CHECK(got == expect);  // no lost valid frame, same order and times
  const StreamStats s = src.stats();
  CHECK(s.lines == kLines);
  CHECK(s.frames == static_cast<long>(expect.size()));
  CHECK(s.frames + s.rejected() == kLines - 1);
  CHECK(s.dropped == 0);
  CHECK(s.oversized > 10000);
  CHECK(msgs.size() < 200);
#if !defined(PUPPETRY_SANITIZE)
  CHECK(rss_end - rss_warm < 8 * 1024);  // ~140 MB went through
#else
  // AddressSanitizer keeps freed blocks in its quarantine (up to 256 MB), so RSS says nothing
  // about the parser's memory there; the Release run of this test checks it.
  WARN("RSS bound not checked under the sanitizers (ASan quarantine)");
#endif
}

TEST_CASE("stream: next() does not allocate and a burst into a full queue drops the oldest frames counted", "[inputs][stream]") {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  Messages msgs;
  StreamOptions o;
  o.queue = 8;
  o.message = msgs.sink();
  StreamSource<> src(fds[0], false, "pipe", o, RecordingLineDecoder(), true);
  std::string all = header15();
  for (int k = 0; k < 100; ++k) all += frame_line(k / 30.0);
  REQUIRE(::write(fds[1], all.data(), all.size()) == static_cast<ssize_t>(all.size()));
  ::close(fds[1]);
  const auto t0 = std::chrono::steady_clock::now();
  while (!src.reader_done() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(src.reader_done());
  REQUIRE(src.joints().size() == 15);
  TrackerFrame f;
  std::vector<double> got;
  got.reserve(16);
  const long long before = alloc_hook::allocation_count();
  for (int k = 0; k < 8 && src.next(f); ++k) got.push_back(f.time);
  CHECK(alloc_hook::allocation_count() == before);
  CHECK_FALSE(src.next(f));
  REQUIRE(got.size() == 8);
  CHECK(got.front() == Approx(92 / 30.0));  // the newest 8 of 100
  CHECK(src.stats().dropped == 92);
  CHECK(msgs.count("dropped the oldest queued frame") >= 10);
}

TEST_CASE("stream: a short stall is waited out and a longer one or a closed pipe ends the stream",
          "[inputs][stream]") {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  StreamOptions o;
  o.timeout = 0.6;
  Messages msgs;
  o.message = msgs.sink();
  StreamSource<> src(fds[0], false, "pipe", o, RecordingLineDecoder(), true);
  const std::string h = header15(), a = frame_line(0.0), b = frame_line(0.1), half = frame_line(0.2);
  REQUIRE(::write(fds[1], h.data(), h.size()) > 0);
  REQUIRE(::write(fds[1], a.data(), a.size()) > 0);
  TrackerFrame f;
  REQUIRE(src.next(f));
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    (void)!::write(fds[1], b.data(), b.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // a stall over the timeout
    (void)!::write(fds[1], half.data(), half.size() / 2);
  });
  REQUIRE(src.next(f));
  CHECK(f.time == 0.1);
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_FALSE(src.next(f));
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(src.timed_out());
  CHECK(waited < 1.4);
  CHECK(msgs.count("no frame for") == 1);
  late.join();
  ::close(fds[1]);

  // A closed pipe mid-line: the frames before it, then the end, promptly.
  REQUIRE(::pipe(fds) == 0);
  StreamOptions o2;
  o2.timeout = 30;
  o2.message = msgs.sink();
  StreamSource<> s2(fds[0], false, "pipe2", o2, RecordingLineDecoder(), true);
  const std::string two = h + a + b + half.substr(0, half.size() / 2);
  REQUIRE(::write(fds[1], two.data(), two.size()) == static_cast<ssize_t>(two.size()));
  ::close(fds[1]);
  const auto t1 = std::chrono::steady_clock::now();
  int n = 0;
  while (s2.next(f)) ++n;
  CHECK(n == 2);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() < 5);
  CHECK(s2.stats().bad == 1);
  CHECK_FALSE(s2.timed_out());

  // Nothing at all: joints() names the stream.
  REQUIRE(::pipe(fds) == 0);
  ::close(fds[1]);
  StreamSource<> s3(fds[0], false, "empty pipe", o2, RecordingLineDecoder(), true);
  CHECK_THROWS_WITH(s3.joints(), Catch::Contains("empty pipe: the stream ended before its first header or frame line"));
}

TEST_CASE("stream: UDP on 127.0.0.1 with one datagram per line through the normaliser in a bounded run", "[inputs][stream]") {
  Messages msgs;
  StreamOptions o;
  o.timeout = 0.5;
  o.start_timeout = 10;
  o.max_line = 4096;
  o.message = msgs.sink();
  StreamSource<> src("udp:0", o);
  REQUIRE(src.port() > 0);
  CHECK(src.name() == "udp 127.0.0.1:" + std::to_string(src.port()));
  std::thread sender([port = src.port()] {
    const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
    auto send = [&](const std::string& line) { (void)!::send(s, line.data(), line.size(), 0); };
    send(header15());
    for (int k = 0; k < 200; ++k) {
      std::string l = frame_line(k / 30.0);
      l.pop_back();  // a datagram ends its line
      send(l);
      if (k == 50) send(std::string(30000, 'z'));      // oversized
      if (k == 60) send(std::string("\x01\x02\x03", 3));  // binary
      if (k % 20 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ::close(s);
  });
  MappedSource<StreamSource<>> mapped(src);
  NormalisedSource<MappedSource<StreamSource<>>> in(mapped);
  TrackerFrame f;
  int n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (in.next(f)) ++n;
  sender.join();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(src.summary());
  CHECK(src.stats().frames == 200);
  CHECK(n >= 198);  // 30 Hz in, 30 Hz out (the resampler holds back the last frame or two)
  CHECK(src.stats().oversized == 1);
  CHECK(src.stats().binary == 1);
  CHECK(src.timed_out());
  CHECK(secs < 5);
  CHECK_THROWS_WITH(StreamSource<>("udp:70000"), Catch::Contains("udp:70000: the UDP port must be 0..65535"));
}
