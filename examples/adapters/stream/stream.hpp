// puppetry — a live skeleton source: JSON-lines frames in the recording format
// (adapters/recording/recording.hpp) read from stdin ("-"), a named pipe or file, or a UDP socket
// on loopback ("udp:PORT"), so any process (a MediaPipe or Azure Kinect program in Python, ...)
// drives the puppet live (issue 14 item 3; paper Sect. 6.1, the live tracker input). docs/stream.md.
//
// Pipeline: a reader thread reads bytes -> StreamParser splits lines (capped at max_line bytes),
// a Decoder turns a line into a frame (the pluggable hook, below), the parser checks the time
// (never decreasing, no absurd jumps, the sender's clock may restart), sanitises positions
// (non-finite or beyond 10 km: untracked) and orientations, and pushes the frame into a bounded
// FrameQueue (full: the oldest frame is dropped and counted, or, Overflow::kBlock, the reader
// waits: back-pressure on a pipe). next() pops. A rejected line gives one message naming its
// line number (the first messages_per_kind of a kind, then one in 1000; all are counted in
// stats()); nothing is buffered beyond the queue and one line.
//
// Frames keep their own timestamps: the puppet's dt comes from them, not from the arrival time
// (a sender paces them in real time: `puppetry-record --replay FILE --rate 1`).
//
// The decoder hook: StreamSource<Decoder> and StreamParser<Decoder> take any type with
//   LineKind decode(const std::string& line, StreamFrame& out); // kFrame: out.frame (time, joints)
//                                                               // and out.extras filled; kHeader;
//                                                               // kSkip; throw recording::LineError
//                                                               // (or a nlohmann::json exception)
//                                                               // to reject the line with a reason
//   bool has_joints() const;           // the joint set is known (after a header, or fixed)
//   const JointSet& joints() const;    // never changes once has_joints() is true
//   double nominal_rate() const;
// RecordingLineDecoder (the recording format) is the default; a MediaPipe-layout decoder fixes
// its 33-landmark JointSet at construction and returns kFrame per landmark object (a frame with
// a NaN time is stamped with the arrival time since the stream opened).
#pragma once

#include <adapters/recording/recording.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/input/skeleton_source.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace puppetry {
namespace stream {

/// One decoded frame, its extras (orientations, body) and the line it came from.
struct StreamFrame {
  TrackerFrame frame;
  recording::FrameExtras extras;
  long line = 0;
};

/// What a decoder made of a line.
enum class LineKind { kFrame, kHeader, kSkip };

/// The recording format, line by line (recording::line): a header line sets the joint set; a
/// frame line before any header assumes `fallback` (default tracker15) when its joint count fits.
/// A later header with the same joints is accepted (a sender restarting), one with other joints
/// is rejected (the consumer's JointMap is fixed).
class RecordingLineDecoder {
 public:
  explicit RecordingLineDecoder(JointSet fallback = tracker_joint_set(), double fallback_rate = 30.0)
      : fallback_(std::move(fallback)), fallback_rate_(fallback_rate) {}
  RecordingLineDecoder(RecordingLineDecoder&& o) noexcept
      : fallback_(std::move(o.fallback_)), fallback_rate_(o.fallback_rate_), header_(std::move(o.header_)),
        ready_(o.ready_.load()), assumed_(o.assumed_) {}

  LineKind decode(const std::string& s, StreamFrame& out) {
    const nlohmann::json j = recording::line::parse_object(s);
    if (recording::line::is_header(j)) {
      recording::Header h = recording::line::header(j);
      if (has_joints()) {
        if (h.joints.joints != header_.joints.joints)
          throw recording::LineError("header with the joint set '" + h.joints.name + "' (" + std::to_string(h.joints.size()) +
                                     " joints) after the stream's '" + header_.joints.name + "' (" +
                                     std::to_string(header_.joints.size()) + "): a stream keeps one joint set");
        return LineKind::kHeader;
      }
      header_ = std::move(h);
      ready_.store(true, std::memory_order_release);
      return LineKind::kHeader;
    }
    const double t = recording::line::frame_time(j);
    if (has_joints()) {
      recording::line::frame(j, t, header_.joints, out.frame, out.extras);
      return LineKind::kFrame;
    }
    recording::line::frame(j, t, fallback_, out.frame, out.extras);  // throws: the joint set stays open
    header_.joints = fallback_;
    header_.rate = fallback_rate_;
    header_.source = "assumed (no header line)";
    assumed_ = true;
    ready_.store(true, std::memory_order_release);
    return LineKind::kFrame;
  }
  bool has_joints() const { return ready_.load(std::memory_order_acquire); }
  const JointSet& joints() const { return header_.joints; }
  double nominal_rate() const { return header_.rate; }
  /// The header, once has_joints().
  const recording::Header& header() const { return header_; }
  /// True when the joint set was assumed (the first frame came without a header).
  bool assumed() const { return assumed_; }

 private:
  JointSet fallback_;
  double fallback_rate_;
  recording::Header header_;
  std::atomic<bool> ready_{false};
  bool assumed_ = false;
};

/// What the stream does when the consumer falls behind and the queue is full.
enum class Overflow {
  kDropOldest,  ///< drop the oldest queued frame (counted, with a message): live use, bounded latency
  kBlock,       ///< the reader waits (a pipe's writer then blocks; UDP: the kernel drops)
};

struct StreamOptions {
  std::size_t max_line = 1 << 16;  ///< bytes; a longer line is skipped to its end (message)
  std::size_t queue = 256;         ///< frames buffered between the reader and next()
  Overflow overflow = Overflow::kDropOldest;
  double timeout = 10.0;        ///< seconds with no frame after which next() ends the stream (<= 0: wait for EOF)
  double start_timeout = 120.0; ///< seconds to wait for the first line (header or frame) (<= 0: forever)
  double max_jump = 60.0;       ///< a frame more than this many seconds after the last is rejected
  double max_abs_time = 1e9;    ///< |t| above this is rejected (seconds)
  double max_coordinate = 1e4;  ///< metres; a coordinate beyond it (or non-finite) makes the joint untracked
  int restart_after = 30;       ///< consecutive out-of-order frames taken as a sender's clock restart
  int messages_per_kind = 10;   ///< messages per kind of rejection before thinning to one in 1000
  /// Where messages go (default: stderr, "puppetry stream <name>: ...").
  std::function<void(const std::string&)> message;
  /// Polled (every 100 ms) while next() waits: true ends the stream (e.g. a SIGINT flag).
  std::function<bool()> interrupted;
};

/// Counts, all of them (messages are thinned, counts are not).
struct StreamStats {
  long lines = 0;       ///< lines seen (blank lines included)
  long frames = 0;      ///< frames accepted into the queue
  long headers = 0;
  long oversized = 0;   ///< lines over max_line bytes (or UDP datagrams over 64 KiB)
  long binary = 0;      ///< lines with control bytes (binary garbage)
  long bad = 0;         ///< lines the decoder rejected (bad JSON, wrong joint count, ...)
  long time = 0;        ///< frames rejected for their time (backwards, jump, out of range)
  long restarts = 0;    ///< sender clock restarts (frames re-based after a 1 s gap)
  long dropped = 0;     ///< frames dropped because the queue was full (Overflow::kDropOldest)
  long untracked = 0;   ///< joints made untracked (non-finite or absurd coordinates)
  long bad_orientations = 0;  ///< frames whose orientations were dropped (non-finite or zero)
  long rejected() const { return oversized + binary + bad + time; }
};

/// A number for messages ("%.6g").
inline std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// One line summary of the counts.
inline std::string summary_text(const StreamStats& s) {
  std::string t = std::to_string(s.lines) + " lines, " + std::to_string(s.frames) + " frames";
  auto add = [&](long n, const char* what) {
    if (n) t += ", " + std::to_string(n) + " " + what;
  };
  add(s.rejected(), "lines rejected:");
  add(s.oversized, "oversized");
  add(s.binary, "binary");
  add(s.bad, "malformed");
  add(s.time, "bad time");
  add(s.restarts, "clock restarts");
  add(s.dropped, "frames dropped (queue full)");
  add(s.untracked, "joints untracked (non-finite/absurd)");
  add(s.bad_orientations, "frames without usable orientations");
  return t;
}

/// The synchronous core: bytes in, frames out through `sink(const StreamFrame&)`. Used by the
/// reader thread of StreamSource, by the tests and by the fuzzer. Memory: one line buffer of
/// max_line bytes and one StreamFrame (plus what the decoder allocates while parsing a line).
template <class Decoder>
class StreamParser {
 public:
  using Sink = std::function<void(const StreamFrame&)>;
  StreamParser(Decoder& decoder, const StreamOptions& options, Sink sink, std::string name = "stream")
      : dec_(&decoder), opt_(options), sink_(std::move(sink)), name_(std::move(name)) {
    if (opt_.max_line < 16) opt_.max_line = 16;
    line_.reserve(opt_.max_line);
  }

  /// Bytes read; lines end at '\n' ("\r\n" too).
  void feed(const char* data, std::size_t n) {
    while (n > 0) {
      const char* nl = static_cast<const char*>(std::memchr(data, '\n', n));
      const std::size_t seg = nl ? static_cast<std::size_t>(nl - data) : n;
      append(data, seg);
      if (!nl) return;
      end_line();
      data += seg + 1;
      n -= seg + 1;
    }
  }
  /// The end of a datagram ends its last line (one datagram holds one or more lines).
  void end_of_datagram() {
    if (!line_.empty() || overlong_) end_line();
  }
  /// A datagram too large to read (over 64 KiB): one oversized line.
  void oversized_datagram(std::size_t bytes) {
    end_of_datagram();
    ++stats_.lines;
    ++stats_.oversized;
    note(kOversized, stats_.lines, "datagram of " + std::to_string(bytes) + " bytes, over the 64 KiB a line may have; skipped");
  }
  /// End of input: an unterminated last line is decoded too.
  void finish() { end_of_datagram(); }

  const StreamStats& stats() const { return stats_; }
  StreamStats& stats() { return stats_; }
  /// A message through options.message (default stderr).
  void say(const std::string& m) const {
    if (opt_.message) opt_.message(m);
    else std::fprintf(stderr, "puppetry stream %s: %s\n", name_.c_str(), m.c_str());
  }
  /// Counts a dropped frame and says so (thinned like the rejections).
  void dropped(long line) {
    ++stats_.dropped;
    note(kDropped, line, "the consumer is behind, the queue is full: dropped the oldest queued frame");
  }

 private:
  enum Kind { kOversized, kBinary, kBad, kTime, kDropped, kKinds };

  void append(const char* d, std::size_t n) {
    if (overlong_ || n == 0) return;
    if (line_.size() + n > opt_.max_line) {
      overlong_ = true;
      line_.clear();
      return;
    }
    line_.append(d, n);
  }

  void note(Kind k, long line, const std::string& what) {
    const long c = ++count_[k];
    const long burst = opt_.messages_per_kind;
    if (c <= burst) say("line " + std::to_string(line) + ": " + what);
    else if (c == burst + 1)
      say("line " + std::to_string(line) + ": " + what + " (more of these are counted; one in 1000 is shown)");
    else if (c % 1000 == 0) say("line " + std::to_string(line) + ": " + what + " (" + std::to_string(c) + " such so far)");
  }

  void end_line() {
    ++stats_.lines;
    const long ln = stats_.lines;
    if (overlong_) {
      overlong_ = false;
      line_.clear();
      ++stats_.oversized;
      note(kOversized, ln, "longer than " + std::to_string(opt_.max_line) + " bytes; skipped to its end");
      return;
    }
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    if (line_.find_first_not_of(" \t") == std::string::npos) {
      line_.clear();
      return;
    }
    for (std::size_t i = 0; i < line_.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(line_[i]);
      if ((c < 0x20 && c != '\t') || c == 0x7f) {
        char b[96];
        std::snprintf(b, sizeof b, "binary data (byte 0x%02x at column %zu); skipped", c, i + 1);
        line_.clear();
        ++stats_.binary;
        note(kBinary, ln, b);
        return;
      }
    }
    const bool had_joints = dec_->has_joints();
    LineKind kind;
    try {
      kind = dec_->decode(line_, slot_);
    } catch (const recording::LineError& e) {
      line_.clear();
      ++stats_.bad;
      note(kBad, ln, e.what());
      return;
    } catch (const nlohmann::json::exception& e) {
      line_.clear();
      ++stats_.bad;
      note(kBad, ln, std::string("bad JSON: ") + e.what());
      return;
    }
    line_.clear();
    if (!had_joints && dec_->has_joints() && kind == LineKind::kFrame)
      say("line " + std::to_string(ln) + ": a frame before any header line: assuming the '" + dec_->joints().name + "' joint set (" +
          std::to_string(dec_->joints().size()) + " joints)");
    if (kind == LineKind::kHeader) {
      ++stats_.headers;
      restart_armed_ = have_last_;
      return;
    }
    if (kind != LineKind::kFrame) return;
    accept(ln);
  }

  void accept(long ln) {
    TrackerFrame& f = slot_.frame;
    if (std::isnan(f.time)) {  // a decoder without timestamps: the arrival time
      f.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
    }
    const double t = f.time;
    if (!(std::fabs(t) <= opt_.max_abs_time)) {
      ++stats_.time;
      note(kTime, ln, "frame time t=" + num(t) + " is out of range (|t| <= " + num(opt_.max_abs_time) + " s); skipped");
      return;
    }
    double tt = t + offset_;
    if (have_last_) {
      const bool backwards = tt < last_;
      const bool jump = tt - last_ > opt_.max_jump;
      if (backwards && restart_armed_) {
        rebase(ln, t, tt);
      } else if (backwards || jump) {
        if (++out_of_order_ < opt_.restart_after) {
          ++stats_.time;
          note(kTime, ln,
               backwards ? "time goes backwards (t=" + num(t) + " after " + num(last_ - offset_) + "); skipped"
                         : "time jumps ahead by " + num(tt - last_) + " s (over " + num(opt_.max_jump) + " s); skipped");
          return;
        }
        rebase(ln, t, tt);
      }
    }
    out_of_order_ = 0;
    restart_armed_ = false;
    f.time = tt;
    last_ = tt;
    have_last_ = true;
    for (int j = 0; j < f.joint_count; ++j) {
      const Eigen::Vector3d& p = f.position[j];
      if (!(p.allFinite() && p.cwiseAbs().maxCoeff() <= opt_.max_coordinate)) {
        f.position[j].setZero();
        f.confidence[j] = 0.0f;
        ++stats_.untracked;
      }
    }
    recording::FrameExtras& x = slot_.extras;
    if (x.has_q) {
      for (int j = 0; j < f.joint_count; ++j) {
        const double n = x.q[j].norm();
        if (!(std::isfinite(n) && n > 1e-6)) {
          x.has_q = false;
          ++stats_.bad_orientations;
          break;
        }
        x.q[j].coeffs() /= n;
      }
    }
    slot_.line = ln;
    ++stats_.frames;
    sink_(slot_);
  }

  void rebase(long ln, double t, double& tt) {
    offset_ = last_ + 1.0 - t;
    tt = last_ + 1.0;
    ++stats_.restarts;
    say("line " + std::to_string(ln) + ": the sender's clock restarted (t=" + num(t) + "): frames continue at t=" + num(tt) +
        " s (a 1 s gap)");
  }

  Decoder* dec_;
  StreamOptions opt_;
  Sink sink_;
  std::string name_;
  std::string line_;
  bool overlong_ = false;
  StreamFrame slot_;
  StreamStats stats_;
  long count_[kKinds] = {};
  bool have_last_ = false, restart_armed_ = false;
  double last_ = 0.0, offset_ = 0.0;
  int out_of_order_ = 0;
  std::chrono::steady_clock::time_point opened_ = std::chrono::steady_clock::now();
};

/// A fixed-capacity frame queue between one producer (the reader thread) and one consumer.
class FrameQueue {
 public:
  explicit FrameQueue(std::size_t capacity) : slots_(capacity < 1 ? 1 : capacity) {}
  enum class Pop { kFrame, kEnd, kTimeout, kInterrupted };

  /// Adds a frame; returns true when it dropped the oldest one to make room (kDropOldest).
  /// kBlock waits for room (false after close()).
  bool push(const StreamFrame& f, Overflow overflow) {
    std::unique_lock<std::mutex> lock(m_);
    bool dropped = false;
    if (size_ == slots_.size()) {
      if (overflow == Overflow::kBlock) {
        room_.wait(lock, [&] { return size_ < slots_.size() || closed_; });
        if (closed_) return false;
      } else {
        head_ = (head_ + 1) % slots_.size();
        --size_;
        dropped = true;
      }
    }
    slots_[(head_ + size_) % slots_.size()] = f;
    ++size_;
    ++pushed_;
    ready_.notify_one();
    return dropped;
  }
  /// No more frames (the producer ended, or the consumer stopped).
  void close() {
    std::lock_guard<std::mutex> lock(m_);
    closed_ = true;
    ready_.notify_all();
    room_.notify_all();
  }
  /// The oldest frame; waits up to `timeout` seconds (<= 0: until a frame or close()), polling
  /// `interrupted` every 100 ms. Does not allocate.
  Pop pop(StreamFrame& out, double timeout, const std::function<bool()>& interrupted) {
    using clock = std::chrono::steady_clock;
    const auto deadline = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(timeout > 0 ? timeout : 0));
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      if (size_ > 0) {
        out = slots_[head_];
        head_ = (head_ + 1) % slots_.size();
        --size_;
        room_.notify_one();
        return Pop::kFrame;
      }
      if (closed_) return Pop::kEnd;
      if (interrupted && interrupted()) return Pop::kInterrupted;
      auto until = clock::now() + std::chrono::milliseconds(100);
      if (timeout > 0) {
        if (clock::now() >= deadline) return Pop::kTimeout;
        if (deadline < until) until = deadline;
      }
      ready_.wait_until(lock, until);
    }
  }
  std::size_t capacity() const { return slots_.size(); }
  std::size_t size() const {
    std::lock_guard<std::mutex> lock(m_);
    return size_;
  }
  /// The most frames ever pushed (a monotone count).
  long pushed() const {
    std::lock_guard<std::mutex> lock(m_);
    return pushed_;
  }

 private:
  std::vector<StreamFrame> slots_;
  std::size_t head_ = 0, size_ = 0;
  long pushed_ = 0;
  bool closed_ = false;
  mutable std::mutex m_;
  std::condition_variable ready_, room_;
};

/// The live stream as a skeleton source. `spec`: "-" (stdin), "udp:PORT" (binds 127.0.0.1:PORT
/// only; PORT 0 picks a free port, see port()), or a path (a named pipe or a file). Construction
/// opens and starts reading; joints() and nominal_rate() wait for the first header or frame line
/// (up to start_timeout; throws puppetry::Error naming the stream when none came). next() ends at
/// EOF (a closed pipe), after `timeout` seconds without a frame, or when interrupted; it does not
/// allocate.
template <class Decoder = RecordingLineDecoder>
class StreamSource {
 public:
  explicit StreamSource(const std::string& spec, StreamOptions options = {}, Decoder decoder = Decoder())
      : opt_(std::move(options)), dec_(std::move(decoder)), queue_(opt_.queue) {
    if (spec == "-") {
      fd_ = 0;
      name_ = "stdin";
    } else if (spec.rfind("udp:", 0) == 0) {
      open_udp(spec);
    } else {
      fd_ = ::open(spec.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd_ < 0) throw Error(spec + ": cannot open the stream (" + std::strerror(errno) + ")");
      owns_ = true;
      name_ = spec;
    }
    start();
  }
  /// An open descriptor (a pipe's read end, a socket); `datagrams` for UDP; closed at the end when `owns`.
  StreamSource(int fd, bool datagrams, std::string name, StreamOptions options = {}, Decoder decoder = Decoder(), bool owns = false)
      : opt_(std::move(options)), dec_(std::move(decoder)), queue_(opt_.queue), fd_(fd), owns_(owns), datagrams_(datagrams),
        name_(std::move(name)) {
    start();
  }
  StreamSource(const StreamSource&) = delete;
  StreamSource& operator=(const StreamSource&) = delete;
  ~StreamSource() {
    shutdown();
    if (wake_[0] >= 0) ::close(wake_[0]);
    if (wake_[1] >= 0) ::close(wake_[1]);
    if (owns_ && fd_ >= 0) ::close(fd_);
  }

  bool next(TrackerFrame& f) {
    if (ended_) return false;
    const FrameQueue::Pop r = queue_.pop(cur_, opt_.timeout, opt_.interrupted);
    if (r == FrameQueue::Pop::kFrame) {
      f = cur_.frame;
      return true;
    }
    ended_ = true;
    if (r == FrameQueue::Pop::kTimeout) {
      timed_out_ = true;
      say("no frame for " + num(opt_.timeout) + " s: the stream ends");
    }
    if (r == FrameQueue::Pop::kInterrupted) say("interrupted: the stream ends");
    shutdown();
    return false;
  }
  const JointSet& joints() const {
    wait_ready();
    return dec_.joints();
  }
  double nominal_rate() const {
    wait_ready();
    return dec_.nominal_rate();
  }
  const Eigen::Quaterniond* orientations() const { return cur_.extras.has_q ? cur_.extras.q.data() : nullptr; }
  int body() const { return cur_.extras.body; }
  /// The line number of the last frame returned.
  long line() const { return cur_.line; }

  /// "stdin", "udp 127.0.0.1:PORT" or the path.
  const std::string& name() const { return name_; }
  /// The bound UDP port (0 for other streams).
  int port() const { return port_; }
  const Decoder& decoder() const { return dec_; }
  /// The counts: a snapshot taken after each read while running, exact once next() returned false.
  StreamStats stats() const {
    if (!thread_.joinable()) return parser_->stats();
    std::lock_guard<std::mutex> lock(stats_m_);
    return snapshot_;
  }
  std::string summary() const { return name_ + ": " + summary_text(stats()); }
  bool timed_out() const { return timed_out_; }
  /// True once the reader has stopped (EOF, error, stop()): what is queued is all there will be.
  bool reader_done() const {
    std::lock_guard<std::mutex> lock(ready_m_);
    return reader_done_;
  }
  /// Stops reading; next() returns false from then on.
  void stop() {
    ended_ = true;
    shutdown();
  }

 private:
  // Both threads may call it: options.message must be thread-safe (the default, stdio, is).
  void say(const std::string& m) const { parser_->say(m); }

  void open_udp(const std::string& spec) {
    const std::string p = spec.substr(4);
    char* end = nullptr;
    const long port = std::strtol(p.c_str(), &end, 10);
    if (p.empty() || *end || port < 0 || port > 65535) throw Error(spec + ": the UDP port must be 0..65535 (udp:PORT)");
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw Error(spec + ": cannot create a UDP socket (" + std::strerror(errno) + ")");
    owns_ = true;
    datagrams_ = true;
    const int rcvbuf = 1 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);  // best effort
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      fd_ = -1;
      throw Error(spec + ": cannot bind 127.0.0.1:" + p + " (" + why + ")");
    }
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    name_ = "udp 127.0.0.1:" + std::to_string(port_);
  }

  void start() {
    if (::pipe2(wake_, O_CLOEXEC) != 0) throw Error(name_ + ": cannot create a pipe (" + std::strerror(errno) + ")");
    parser_ = std::make_unique<StreamParser<Decoder>>(
        dec_, opt_,
        [this](const StreamFrame& f) {
          if (queue_.push(f, opt_.overflow)) parser_->dropped(f.line);
          if (!ready_flag_.load(std::memory_order_relaxed)) announce_ready();
        },
        name_);
    thread_ = std::thread([this] { run(); });
  }

  void announce_ready() {
    std::lock_guard<std::mutex> lock(ready_m_);
    ready_flag_.store(true, std::memory_order_release);
    ready_cv_.notify_all();
  }

  void wait_ready() const {
    if (dec_.has_joints()) return;
    std::unique_lock<std::mutex> lock(ready_m_);
    const auto pred = [&] { return dec_.has_joints() || reader_done_; };
    if (opt_.start_timeout > 0) ready_cv_.wait_for(lock, std::chrono::duration<double>(opt_.start_timeout), pred);
    else ready_cv_.wait(lock, pred);
    if (dec_.has_joints()) return;
    throw Error(name_ + (reader_done_ ? ": the stream ended before its first header or frame line"
                                      : ": no header or frame line within " + std::to_string(opt_.start_timeout) + " s"));
  }

  void run() {
    std::vector<char> buf(65536);
    pollfd fds[2] = {{fd_, POLLIN, 0}, {wake_[0], POLLIN, 0}};
    for (;;) {
      fds[0].revents = fds[1].revents = 0;
      const int r = ::poll(fds, 2, -1);
      if (r < 0) {
        if (errno == EINTR) continue;
        say(std::string("poll failed (") + std::strerror(errno) + "): the stream ends");
        break;
      }
      if (fds[1].revents) break;
      if (!fds[0].revents) continue;
      const ssize_t n = datagrams_ ? ::recv(fd_, buf.data(), buf.size(), MSG_TRUNC) : ::read(fd_, buf.data(), buf.size());
      if (n < 0) {
        if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK || (datagrams_ && errno == ECONNREFUSED)) continue;
        say(std::string("read failed (") + std::strerror(errno) + "): the stream ends");
        break;
      }
      if (n == 0 && !datagrams_) {
        parser_->finish();
        break;
      }
      if (datagrams_) {
        if (static_cast<std::size_t>(n) > buf.size()) parser_->oversized_datagram(static_cast<std::size_t>(n));
        else {
          parser_->feed(buf.data(), static_cast<std::size_t>(n));
          parser_->end_of_datagram();
        }
      } else {
        parser_->feed(buf.data(), static_cast<std::size_t>(n));
      }
      if (dec_.has_joints() && !ready_flag_.load(std::memory_order_relaxed)) announce_ready();
      std::lock_guard<std::mutex> lock(stats_m_);
      snapshot_ = parser_->stats();
    }
    queue_.close();
    std::lock_guard<std::mutex> lock(ready_m_);
    reader_done_ = true;
    ready_cv_.notify_all();
  }

  void shutdown() {
    if (thread_.joinable()) {
      const char c = 1;
      if (::write(wake_[1], &c, 1) < 0) { /* the reader also ends on close() below */ }
      queue_.close();
      thread_.join();
    }
  }

  StreamOptions opt_;
  Decoder dec_;
  FrameQueue queue_;
  int fd_ = -1;
  bool owns_ = false, datagrams_ = false;
  std::string name_;
  int port_ = 0;
  int wake_[2] = {-1, -1};
  std::unique_ptr<StreamParser<Decoder>> parser_;
  mutable std::mutex stats_m_;
  StreamStats snapshot_;
  mutable std::mutex ready_m_;
  mutable std::condition_variable ready_cv_;
  std::atomic<bool> ready_flag_{false};
  bool reader_done_ = false;
  std::thread thread_;
  StreamFrame cur_;
  bool ended_ = false, timed_out_ = false;
};

}  // namespace stream
}  // namespace puppetry
