// Live latency: a recording replayed at a chosen event rate into
// `pltrack track - --tracks -` (a child process, as a user runs it), each
// check tick's rows timed from the moment the stream passed the tick's time
// to the moment the first of them arrived on the child's standard output.
// The replay is io::replay_events, what `pltrack replay` runs, here in a
// thread of this process so that its clock is the one the delays are
// measured on. Prints one line:
//   input rate backend ticks median_ms p99_ms max_ms cpu_load replay_late_ms peak_rss_mb
//   sent_median_ms sent_p99_ms
// cpu_load: the tracker's CPU seconds (user + system, start-up included)
// per second of the replay, i.e. the share of one core it kept busy;
// peak_rss_mb: the tracker's; sent_*: the delays timed from the write that
// carried the first event past the tick instead (the tracker's own part,
// where the replay, sharing the CPUs, fell behind its pace).
// (scripts/latency.sh makes the table of docs/performance.md from them).
//
//   bench_latency PLTRACK INPUT RATE BACKEND [--wall S] [--from S] [--lead S] [--sample FILE] [-- TRACK_OPTIONS...]
//     RATE: events per second of wall time (the replay's speed follows from
//     the recording's own rate); --wall: seconds of replay (default 8);
//     --from: where in the recording to start, s (default 2: lines tracked);
//     --lead: seconds between starting the tracker and the first event
//     (default 1: a tracker runs before its camera streams);
//     --sample: every second, a line "seconds rss_kb open_fds lag_ms" of the
//     tracker (lag: the delay of the latest tick; scripts/soak.sh).
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "io/binary_format.hpp"
#include "io/reader.hpp"
#include "io/replay.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Recording {
  std::uint64_t events = 0;
  pltrack::Micros first = 0, last = 0;
};

Recording measure(const std::string& path) {
  auto r = pltrack::io::open_events(path);
  Recording rec;
  pltrack::EventBatch b;
  while (r->next_batch(b, 1 << 16)) {
    if (rec.events == 0) rec.first = b.t.front();
    rec.last = b.t.back();
    rec.events += b.size();
  }
  return rec;
}

// The first event the replay sends from `from_s` on (its test, io/replay.cpp).
pltrack::Micros first_from(const std::string& path, pltrack::Micros origin, double from_s) {
  auto r = pltrack::io::open_events(path);
  pltrack::EventBatch b;
  while (r->next_batch(b, 1 << 16)) {
    for (const pltrack::Micros t : b.t) {
      if (static_cast<double>(t - origin) / 1e6 >= from_s) return t;
    }
  }
  return origin;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(k, v.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: bench_latency PLTRACK INPUT RATE BACKEND [--wall S] [--lead S] [-- TRACK_OPTIONS...]\n");
    return 2;
  }
  const std::string pltrack = argv[1], input = argv[2], backend = argv[4];
  const double rate = std::atof(argv[3]);
  double wall_s = 8, lead_s = 1, from_s = 2;
  std::string sample_path;
  std::vector<std::string> extra;
  for (int i = 5; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--wall" && i + 1 < argc) {
      wall_s = std::atof(argv[++i]);
    } else if (a == "--from" && i + 1 < argc) {
      from_s = std::atof(argv[++i]);
    } else if (a == "--sample" && i + 1 < argc) {
      sample_path = argv[++i];
    } else if (a == "--lead" && i + 1 < argc) {
      lead_s = std::atof(argv[++i]);
    } else if (a == "--") {
      extra.assign(argv + i + 1, argv + argc);
      break;
    }
  }
  const Recording rec = measure(input);
  const double duration_s = static_cast<double>(rec.last - rec.first) / 1e6;
  if (rec.events < 2 || !(duration_s > 0) || !(rate > 0)) {
    std::fprintf(stderr, "bench_latency: %s: too short, or a bad rate\n", input.c_str());
    return 2;
  }
  pltrack::io::ReplayOptions replay;
  replay.speed = rate / (static_cast<double>(rec.events) / duration_s);
  replay.from_s = std::min(from_s, duration_s / 2);
  replay.to_s = std::min(duration_s, replay.from_s + wall_s * replay.speed);
  // A recording shorter than the replay asked for is played again (a soak, an overload test).
  const double window_s = replay.to_s - replay.from_s;
  replay.loops = std::max(1, static_cast<int>(std::ceil(wall_s * replay.speed / window_s - 1e-9)));
  if (replay.loops > 1) replay.to_s = std::nextafter(duration_s, 1e300);

  int to_child[2], from_child[2];
  if (pipe(to_child) != 0 || pipe(from_child) != 0) return 1;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(to_child[0], 0);
    dup2(from_child[1], 1);
    close(to_child[0]);
    close(to_child[1]);
    close(from_child[0]);
    close(from_child[1]);
    std::vector<std::string> args = {pltrack, "track", "-", "--tracks", "-", "--quiet", "--preset", "paper", "--backend", backend};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> cargs;
    for (std::string& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    execv(pltrack.c_str(), cargs.data());
    std::perror("exec");
    _exit(127);
  }
  close(to_child[0]);
  close(from_child[1]);

  const Clock::time_point start = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(lead_s));
  pltrack::io::ReplayFigures replayed;
  const pltrack::Micros replayed_first = first_from(input, rec.first, replay.from_s);  // the pace's origin
  // When each write of the replay went out: (last event time, wall time).
  std::mutex sent_mutex;
  std::vector<std::pair<pltrack::Micros, Clock::time_point>> sent;
  replay.on_sent = [&](pltrack::Micros t, Clock::time_point at) {
    const std::lock_guard<std::mutex> lock(sent_mutex);
    sent.emplace_back(t, at);
  };
  std::thread writer([&] {
    const pltrack::SensorSize sensor = pltrack::io::open_events(input)->sensor();
    {
      auto out = pltrack::io::open_binary_writer("/dev/fd/" + std::to_string(to_child[1]), sensor);
      replayed = pltrack::io::replay_events([&] { return pltrack::io::open_events(input); }, *out, replay, start);
      out->finish();
    }
    close(to_child[1]);  // the tracker sees the end of its input
  });

  // The soak's samples: the tracker's memory, descriptors and latest delay, every second.
  std::atomic<double> latest_delay_ms{0};
  std::atomic<bool> sampling{!sample_path.empty()};
  std::thread sampler([&] {
    if (!sampling) return;
    FILE* out = std::fopen(sample_path.c_str(), "w");
    if (!out) return;
    const std::string proc = "/proc/" + std::to_string(pid);
    for (int k = 1; sampling; ++k) {
      std::this_thread::sleep_until(start + std::chrono::seconds(k));
      long rss = 0;
      if (FILE* st = std::fopen((proc + "/status").c_str(), "r")) {
        char line[256];
        while (std::fgets(line, sizeof line, st)) {
          if (std::strncmp(line, "VmRSS:", 6) == 0) rss = std::atol(line + 6);
        }
        std::fclose(st);
      }
      std::size_t fds = 0;
      std::error_code ec;
      for (auto it = std::filesystem::directory_iterator(proc + "/fd", ec); !ec && it != std::filesystem::directory_iterator();
           it.increment(ec)) {
        ++fds;
      }
      if (rss == 0) break;  // the tracker has ended
      std::fprintf(out, "%d %ld %zu %.3f\n", k, rss, fds, latest_delay_ms.load());
      std::fflush(out);
    }
    std::fclose(out);
  });

  // The rows: the first of each tick is the tick's arrival.
  std::vector<double> delays, tracker_delays;
  std::string pending;
  long long last_tick = -1;
  bool header = true;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = read(from_child[0], buf, sizeof buf);
    if (n <= 0) break;
    const Clock::time_point arrived = Clock::now();
    pending.append(buf, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = pending.find('\n')) != std::string::npos) {
      const std::string line = pending.substr(0, nl);
      pending.erase(0, nl + 1);
      if (header) {
        header = false;
        continue;
      }
      const long long t = std::atoll(line.c_str());
      if (t == last_tick) continue;
      last_tick = t;
      // The stream passed t when the replay was due to send time t.
      const double due_s = static_cast<double>(t - replayed_first) / 1e6 / replay.speed;
      const double delay = std::chrono::duration<double>(arrived - start).count() - due_s;
      delays.push_back(delay * 1e3);
      latest_delay_ms = delay * 1e3;
      // ... and from the write that carried the first event past t: the
      // tracker's own part, without a replay that fell behind its pace.
      {
        const std::lock_guard<std::mutex> lock(sent_mutex);
        const auto it = std::lower_bound(sent.begin(), sent.end(), t,
                                         [](const auto& w, long long tick) { return w.first < tick; });
        if (it != sent.end()) tracker_delays.push_back(std::chrono::duration<double>(arrived - it->second).count() * 1e3);
      }
    }
  }
  writer.join();
  sampling = false;
  sampler.join();
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  const double cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
  const double replay_wall_s = static_cast<double>(replayed.last_t - replayed.first_t) / 1e6 / replay.speed;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "bench_latency: the tracker failed (status %d)\n", status);
    return 1;
  }
  std::printf("%s %.0f %s %zu %.3f %.3f %.3f %.3f %.1f %.1f %.3f %.3f\n", input.c_str(), rate, backend.c_str(), delays.size(),
              percentile(delays, 0.5), percentile(delays, 0.99), delays.empty() ? 0.0 : *std::max_element(delays.begin(), delays.end()),
              replay_wall_s > 0 ? cpu_s / replay_wall_s : 0.0, replayed.max_late_s * 1e3, static_cast<double>(ru.ru_maxrss) / 1024.0,
              percentile(tracker_delays, 0.5), percentile(tracker_delays, 0.99));
  return 0;
}
