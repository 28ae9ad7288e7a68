// The float geometry records the match kernel reads (kernels/shared_types.h),
// built from the reference's double geometry, with the error margins that make
// every sure kernel verdict equal to the reference's (docs/opencl.md).
#pragma once

#include "kernels/shared_types.h"
#include "core/events.hpp"
#include "tracker/match.hpp"

namespace pltrack::opencl {

static_assert(sizeof(PlObjGeom) == 64, "PlObjGeom layout must match the OpenCL C side");
static_assert(sizeof(PlMatchOut) == 64, "PlMatchOut layout must match the OpenCL C side");

// The events a snapshot serves: times in [anchor, anchor + span_us], pixels
// inside `sensor`. The margins hold for every such event.
struct RecordWindow {
  Micros anchor = 0;
  Micros span_us = 0;
  SensorSize sensor;
};

// §4: a line, tested with a < max_distance (line_add_distance_px) and
// b^2 < reach^2.
PlObjGeom line_record(const LineGeom& g, const RecordWindow& w, double max_distance);

// §5: a cluster (alive at snapshot time), tested with a < max_distance
// (cluster_add_distance_px) and b^2 < max_center_distance^2.
PlObjGeom cluster_record(const ClusterGeom& g, bool alive, const RecordWindow& w, double max_distance);

// A conservative region: an event outside (x0, x1) x (y0, y1) cannot match
// the object under the reference's double arithmetic (b >= its threshold).
struct Box {
  double x0 = 0, x1 = -1, y0 = 0, y1 = -1;  // default: empty
  bool contains(double x, double y) const { return x > x0 && x < x1 && y > y0 && y < y1; }
};

// The box of a line for event times in [t0, t1]; empty for a line that
// matches nothing, the whole plane where rounding could matter.
Box line_box(const LineGeom& g, Micros t0, Micros t1);
// The box of a cluster; empty when it matches nothing (invalid or dead).
Box cluster_box(const ClusterGeom& g, bool alive);

// Inclusive ranges of grid cells (PL_GRID_CELL px square, grid_w x grid_h)
// that a box touches inside the image; x0 > x1 when none.
struct CellRange {
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1;
};
CellRange box_cells(const Box& b, SensorSize sensor);

// The float quantities of the kernel's test (for a testable, non-host
// record): a and b2 as computed, their margins, and the signed differences
// to the thresholds.
struct FloatTerms {
  float a, ma, da;
  float b2, mb, db;
};
FloatTerms float_terms(const PlObjGeom& g, int ex, int ey, Micros t_rel);

// The kernel's classification (PL_NO / PL_YES / PL_BORDER), operation for
// operation as in kernels/match.cl, on the host: for tests and the docs'
// claims. t_rel = t - anchor.
int classify_host(const PlObjGeom& g, int ex, int ey, Micros t_rel);

}  // namespace pltrack::opencl
