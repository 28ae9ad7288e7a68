#include "pipeline/batch.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "io/file.hpp"
#include "io/reader.hpp"
#include "pipeline/backends.hpp"
#ifdef PLTRACK_HAVE_TBB
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#endif

namespace pltrack {
namespace {

namespace fs = std::filesystem;

// Whether the file's first bytes are a format pltrack reads.
bool readable(const fs::path& p) {
  try {
    io::detect_format(p.string());
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// A listed path as an output name: no root, no "..", so it stays under the output folder.
std::string name_of_listed(const std::string& path) {
  std::string out;
  for (const fs::path& part : fs::path(path).relative_path()) {
    const std::string s = part.string();
    if (s == "." || s.empty()) continue;
    if (!out.empty()) out += '/';
    out += s == ".." ? "__" : s;
  }
  return out;
}

// RFC 4180: a field with a comma, a quote or a line break is quoted, its quotes doubled.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c == '\n' || c == '\r' ? ' ' : c;
  }
  return out + "\"";
}

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// The value of a string member of a summary JSON ("format": "evt3").
std::string json_string_member(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\": \"";
  const auto at = json.find(k);
  if (at == std::string::npos) return "";
  const auto end = json.find('"', at + k.size());
  return end == std::string::npos ? "" : json.substr(at + k.size(), end - at - k.size());
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs body(i) for every i in [0, n) on `jobs` threads, whole items as tasks.
void for_each_item(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& body) {
#ifdef PLTRACK_HAVE_TBB
  oneapi::tbb::task_arena arena(static_cast<int>(jobs));
  arena.execute([&] {
    oneapi::tbb::parallel_for(
        oneapi::tbb::blocked_range<std::size_t>(0, n, 1),
        [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i < r.end(); ++i) body(i);
        },
        oneapi::tbb::simple_partitioner());
  });
#else
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < jobs; ++t) {
    threads.emplace_back([&] {
      for (std::size_t i; (i = next.fetch_add(1)) < n;) body(i);
    });
  }
  for (std::thread& t : threads) t.join();
#endif
}

}  // namespace

std::vector<BatchItem> batch_inputs(const std::vector<std::string>& args) {
  std::vector<BatchItem> items;
  const auto add_file = [&](const std::string& path, const std::string& name) { items.push_back({path, name}); };
  for (const std::string& arg : args) {
    if (!arg.empty() && arg[0] == '@') {
      const std::string list = arg.substr(1);
      std::ifstream in(list);
      if (!in) throw std::invalid_argument(list + ": cannot read the list of recordings");
      std::string line;
      while (std::getline(in, line)) {
        const auto b = line.find_first_not_of(" \t\r");
        if (b == std::string::npos || line[b] == '#') continue;
        const std::string path = line.substr(b, line.find_last_not_of(" \t\r") - b + 1);
        if (!fs::exists(path)) throw std::invalid_argument(list + ": " + path + ": no such file");
        add_file(path, name_of_listed(path));
      }
      continue;
    }
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::recursive_directory_iterator(arg, ec)) {
        if (e.is_regular_file(ec) && readable(e.path())) found.push_back(e.path());
      }
      std::sort(found.begin(), found.end());
      for (const fs::path& p : found) add_file(p.string(), fs::relative(p, arg).generic_string());
    } else if (fs::exists(arg, ec)) {
      add_file(arg, fs::path(arg).filename().string());
    } else {
      throw std::invalid_argument(arg + ": no such file or folder");
    }
  }
  std::set<std::string> names;
  for (const BatchItem& i : items) {
    if (!names.insert(i.name).second) {
      throw std::invalid_argument("two recordings would write the same outputs, " + i.name + " (" + i.input + ")");
    }
  }
  return items;
}

std::string batch_csv_row(const BatchRow& r) {
  char nums[160];
  std::snprintf(nums, sizeof nums, "%llu,%.6f,%llu,%.6f,%.1f", static_cast<unsigned long long>(r.events), r.duration_s,
                static_cast<unsigned long long>(r.lines_with_id), r.mean_lifetime_s, r.events_per_s);
  return csv_field(r.file) + "," + csv_field(r.format) + "," + nums + "," + r.status + "," + csv_field(r.error) + "\n";
}

std::vector<BatchRow> parse_batch_csv(const std::string& text) {
  std::vector<BatchRow> rows;
  std::istringstream in(text);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      header = false;
      continue;
    }
    const std::vector<std::string> f = csv_fields(line);
    if (f.size() != 9) continue;
    try {
      BatchRow r;
      r.file = f[0];
      r.format = f[1];
      r.events = std::stoull(f[2]);
      r.duration_s = std::stod(f[3]);
      r.lines_with_id = std::stoull(f[4]);
      r.mean_lifetime_s = std::stod(f[5]);
      r.events_per_s = std::stod(f[6]);
      r.status = f[7];
      r.error = f[8];
      rows.push_back(r);
    } catch (const std::exception&) {
      // a damaged row: that recording is tracked again
    }
  }
  return rows;
}

BatchOutputs batch_outputs(const std::string& out_dir, const BatchItem& item, bool labels) {
  const std::string base = (fs::path(out_dir) / item.name).string();
  return {base + ".tracks.csv", labels ? base + ".labels.csv" : "", base + ".summary.json"};
}

BatchRow track_to_outputs(const BatchItem& item, const BatchOutputs& out, const TrackOptions& options) {
  BatchRow row;
  row.file = item.input;
  TrackOptions o = options;
  o.input = item.input;
  o.tracks_path = out.tracks;
  o.labels_path = out.labels;
  o.summary_path = out.summary;
  o.progress = nullptr;
  try {
    const TrackFigures f = run_track(o);
    row.format = json_string_member(f.summary_json, "format");
    row.events = f.events;
    row.duration_s = static_cast<double>(f.last_t - f.first_t) / 1e6;
    row.lines_with_id = f.lines_with_id;
    row.mean_lifetime_s = f.mean_lifetime_s;
    row.events_per_s = f.events_per_s;
    row.status = "ok";
  } catch (const std::exception& e) {
    row.status = "error";
    row.error = e.what();
  }
  return row;
}

BatchResult run_batch(const std::vector<BatchItem>& items, const BatchOptions& options) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::string summary_csv = (fs::path(options.out_dir) / "summary.csv").string();
  BatchResult result;
  result.rows.resize(items.size());

  // Resume: complete outputs (the summary is written last) and a row of the previous run.
  std::map<std::string, BatchRow> previous;
  if (!options.force) {
    for (const BatchRow& r : parse_batch_csv(read_text(summary_csv))) {
      if (r.status == "ok" || r.status == "kept") previous[r.file] = r;
    }
  }
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto it = previous.find(items[i].input);
    const BatchOutputs out = batch_outputs(options.out_dir, items[i], options.labels);
    const bool complete = fs::exists(out.summary) && fs::exists(out.tracks) && (out.labels.empty() || fs::exists(out.labels));
    if (it != previous.end() && complete) {
      result.rows[i] = it->second;
      result.rows[i].status = "kept";
      ++result.kept;
    } else {
      todo.push_back(i);
    }
  }

  const unsigned jobs = static_cast<unsigned>(std::max<std::size_t>(
      1, std::min<std::size_t>(options.jobs > 0 ? options.jobs : hw, std::max<std::size_t>(1, todo.size()))));
  TrackOptions track = options.track;
  if (track.backend == "auto") {
    // Whole recordings in parallel fill the cores: each runs on one thread.
    // Fewer recordings than cores: each gets its share of them (tbb).
    if (jobs >= hw) {
      track.backend = "reference";
    } else if (track.backend_options.threads == 0) {
      track.backend_options.threads = static_cast<int>(std::max(1u, hw / jobs));
      if (BackendFactory::resolve("auto") != "tbb") track.backend_options.threads = 0;
    }
  }
  std::mutex m;
  std::size_t done = result.kept;
  for_each_item(todo.size(), jobs, [&](std::size_t k) {
    const std::size_t i = todo[k];
    const BatchRow row = track_to_outputs(items[i], batch_outputs(options.out_dir, items[i], options.labels), track);
    const std::lock_guard<std::mutex> lock(m);
    result.rows[i] = row;
    ++done;
    if (options.progress) options.progress(done, items.size(), row);
  });
  for (const BatchRow& r : result.rows) result.failed += r.status == "error";
  std::string csv = kBatchCsvHeader;
  for (const BatchRow& r : result.rows) csv += batch_csv_row(r);
  io::write_file_atomic(summary_csv, csv);
  return result;
}

}  // namespace pltrack
