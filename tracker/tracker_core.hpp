// The tracker's state and everything that changes it, in one place: the
// sequential commit of each event's verdicts (spec §4-§6, §9; commit.cpp)
// and the ticks of the time grid (spec §2, §7, §8; ticks.cpp,
// line_checks.cpp, line_ids.cpp). Every backend drives this same object; they differ
// only in how they compute the verdicts (filter pass, matching lines and
// clusters), so identical verdicts give identical output. The class is the
// spec's tracker: what goes beyond the spec (preset robust) is called
// through the hooks of `Extensions` (tracker/extensions/) and keeps its
// state there and in `Line::ext`.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/events.hpp"
#include "tracker/chain.hpp"
#include "tracker/extensions/extensions.hpp"
#include "tracker/line_merge.hpp"
#include "tracker/line_scratch.hpp"
#include "tracker/objects.hpp"
#include "tracker/parallel_loop.hpp"
#include "tracker/params.hpp"
#include "tracker/runs.hpp"
#include "tracker/unassigned_surface.hpp"

namespace pltrack {

// What happened to an input event (spec §10).
enum class Label : std::uint8_t { Filtered = 0, Dropped = 1, Line = 2, Cluster = 3, Unassigned = 4 };
const char* label_name(Label l);

struct TrackRow {
  Micros t = 0;
  std::int64_t id = -1;
  LineState state = LineState::Active;
  double x = 0, y = 0;     // m(t)
  double theta = 0;        // angle of the direction, (-pi/2, pi/2]
  double length = 0;       // px
  double vx = 0, vy = 0;   // px/s (0 while HIBERNATED: the line stands still)
  std::uint64_t events = 0;
  std::int64_t key = 0;    // internal line key
};

class TrackerObserver {
 public:
  virtual ~TrackerObserver() = default;
  // Whether on_label is to be called at all. Asked once, when the core is
  // built: an observer that drops every label (no labels output) then costs
  // no virtual call per event.
  virtual bool wants_labels() const { return true; }
  virtual void on_label(std::uint64_t /*index*/, Label /*label*/, std::int64_t /*object*/) {}
  virtual void on_track(const TrackRow& /*row*/) {}
  // A check tick's rows are all out (also when it had none): live outputs
  // write them now.
  virtual void on_check_done(Micros /*t*/) {}
};

// The verdicts of the match step for one filtered event.
struct MatchVerdict {
  int line_matches = 0;            // number of matching lines, saturated at 2
  int line = -1;                   // index into lines() when line_matches == 1
  const int* clusters = nullptr;   // indices into clusters() of the live matching clusters, ascending
  int n_clusters = 0;
};

struct CoreCounts {
  std::uint64_t events = 0;
  std::uint64_t by_label[5] = {};
  std::uint64_t clusters_created = 0;
  std::uint64_t lines_created = 0;  // promotions that made a new line
  std::uint64_t promotions_merged = 0;  // promotions absorbed by an existing line
  std::uint64_t promotions_failed = 0;
  std::uint64_t ids_given = 0;
  std::uint64_t ticks = 0;
  std::uint64_t check_ticks = 0;
};

class TrackerCore {
  friend struct TrackerCoreTestAccess;  // tests build hand-made states through it

 public:
  TrackerCore(SensorSize sensor, const Params& params, TrackerObserver* observer);

  // Time grid. Runs every tick T <= t that has not run yet; the first call
  // anchors the grid at floor(t / refit_interval) * refit_interval.
  void advance_to(Micros t);
  bool anchored() const { return anchored_; }
  Micros next_tick() const { return next_tick_; }
  // End of stream: runs one more check tick if flush_final_check is set.
  void finish();

  // The sequential commit, one event at a time, in stream order.
  void commit_rejected(const Event& e);
  // commit_rejected for the next n events, all rejected by the filter.
  void commit_rejected_run(std::uint64_t n);
  // The next n events were shed unseen (live overload, --max-lag-ms): each
  // is labelled Dropped; neither the filter nor the tracker saw them.
  void commit_shed_run(std::uint64_t n);
  // Whether labels go anywhere. If not, the order of commit_rejected calls
  // among the others does not matter (only their number), and a commit loop
  // may sum its rejected runs and commit them once.
  bool labels_wanted() const { return label_observer_ != nullptr; }
  void commit_filtered(const Event& e, const MatchVerdict& v);

  // Read access for the match step.
  const std::vector<Line>& lines() const { return lines_; }
  const std::vector<Cluster>& clusters() const { return clusters_; }
  const Params& params() const { return params_; }
  const SensorSize& sensor() const { return sensor_; }
  const CoreCounts& counts() const { return counts_; }
  // Incremented whenever lines or clusters change geometry or membership of
  // the matchable set outside the per-event commit (i.e. at every tick).
  std::uint64_t snapshot_epoch() const { return epoch_; }

  // Where the per-line parts of the ticks run (fits, the checks' runs and
  // trimming, the merge step's extents): nullptr (the default) runs them
  // here, in order; a backend may offer a loop over several threads
  // (Backend::parallel_loop). Outputs are the same either way.
  void set_parallel_loop(ParallelLoop* loop);

 private:
  // commit.cpp
  void label(Label l, std::int64_t object);
  void label_run(Label l, std::uint64_t n);  // n events with label l and no object
  void join_line(int index, const Event& e);
  void join_clusters(const Event& e, const MatchVerdict& v);
  void try_promotion(int cluster_index, Micros t);
  void absorb_promotion(Line& into, Cluster& c, Micros t);
  void grow_cluster(const Event& e);

  // ticks.cpp: the grid and the order of a check's steps
  void run_tick(Micros t);
  void refresh(Micros now);
  void check(Micros now);
  void check_clusters(Micros now);
  void compact_clusters();
  void emit_tracks(Micros now);
  // line_checks.cpp: §8.2, each line on its own, then the removals
  void check_lines(Micros now);
  // A line's extent along its direction (LineShape::lo, hi) as the check
  // found it, for the merge step of the same check tick: the trim projects
  // every event onto the line exactly as measure_extent does, so the merge
  // step need not project them again.
  struct KnownExtent {
    bool known = false;
    double lo = 0, hi = 0;
  };
  // The per-line part of check_lines: may touch only `line` and `s`.
  enum class LineCheck : std::uint8_t { Keep, Remove, RemoveDegenerate };
  LineCheck check_line(Line& line, Micros now, LineScratch& s, KnownExtent& extent) const;
  BinRun connected_run(const Line& line, Micros now, int max_empty, LineScratch& s, bool bridge = false) const;
  static void keep_run(Line& line, const BinRun& run, const LineScratch& s, KnownExtent& extent);
  // line_ids.cpp: §8.3 merging, §8.4 IDs
  void merge_lines(Micros now);
  void assign_ids(Micros now);
  void remove_lines(const std::vector<bool>& remove);

  // Calls body(scratch, i) for every line i, through the loop when one is set
  // and `work` (about the events the calls visit) is worth the hand-over.
  void each_line(std::uint64_t work, const std::function<void(LineScratch&, std::size_t)>& body);
  // The same for every i in [0, n), for loops over lines and then clusters.
  void each_index(std::size_t n, std::uint64_t work, const std::function<void(LineScratch&, std::size_t)>& body);

  SensorSize sensor_;
  Params params_;
  TrackerObserver* observer_;
  TrackerObserver* label_observer_;  // observer_ if it wants labels, else null
  ChainParams chain_params_;
  double cos_cluster_merge_;
  MergeRule merge_rule_;
  int trim_max_empty_;

  std::vector<Line> lines_;
  std::vector<Cluster> clusters_;
  UnassignedSurface unassigned_;
  std::int64_t next_line_key_ = 0;
  std::int64_t next_cluster_key_ = 0;
  std::int64_t next_id_ = 0;

  bool anchored_ = false;
  Micros t0_ = 0;
  Micros next_tick_ = 0;
  std::uint64_t epoch_ = 0;
  CoreCounts counts_;

  Extensions ext_;  // beyond the spec: every hook is a no-op with Params{}

  ParallelLoop* loop_ = nullptr;

  // Scratch, reused so that the per-event and per-tick paths do not allocate.
  std::vector<ChainCell> chain_;
  std::vector<LineScratch> line_scratch_ = std::vector<LineScratch>(1);  // one per loop slot
  std::vector<KnownExtent> extents_;  // by line, from check_lines to merge_lines
};

}  // namespace pltrack
