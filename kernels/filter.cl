/* Spec §3 filter for a whole batch of events, against device-resident
 * surfaces of active events (SAE: 2 x height x width timestamps, plane p at
 * p * width * height). Integer arithmetic only: every decision is exact.
 *
 * Stream order matters inside a batch: an event sees the SAE as it was after
 * every earlier event, also the earlier events of the same batch. Because
 * times are non-decreasing, the value of cell q (polarity p) just before
 * event i is the time of the last event j < i of the batch at (p, q), or the
 * batch-start SAE when there is none. The kernels find j from a per-cell
 * list of batch indices, in ascending order:
 *   pl_histogram        count events per cell (key = p*plane + y*width + x);
 *                       the first one marks the cell's SAE (+ PL_SAE_MARK)
 *   pl_scan_*           exclusive prefix sum of the counts -> segment offsets
 *   pl_scatter          each event writes its index into its cell's segment
 *   pl_sort_segments    one work-item per non-empty cell sorts its segment,
 *                       so the result does not depend on atomic ordering
 *   pl_filter_verdict   refractory + neighbourhood verdict per event
 *   pl_sae_update       the last event of each cell writes the SAE
 * The mark lets the verdict kernel see with one load whether a cell has
 * events in this batch (times are below 2^60 in magnitude, the host checks,
 * so a marked value, >= 2^61, is never a time); the update kernel clears it.
 * shared_types.h is prepended by the host. No work-group size is assumed:
 * every kernel is one work-item per element with a bounds check. A launch
 * filters the piece [base, base + n) of the device batch (the host filters a
 * read chunk piece after piece); pos and slot are indexed within the piece.
 */
#pragma OPENCL FP_CONTRACT OFF

#define PL_SAE_MARK ((long)1 << 62)
#define PL_SAE_MARKED ((long)1 << 61)

inline uint pl_key(uint p, uint x, uint y, uint width, uint plane) { return p * plane + y * width + x; }

__kernel void pl_fill_u32(__global uint* a, const uint n, const uint value) {
  const uint i = (uint)get_global_id(0);
  if (i < n) a[i] = value;
}

__kernel void pl_fill_i64(__global long* a, const uint n, const long value) {
  const uint i = (uint)get_global_id(0);
  if (i < n) a[i] = value;
}

__kernel void pl_histogram(__global const ushort* ex, __global const ushort* ey, __global const uchar* ep,
                           const uint n, const uint base, const uint width, const uint plane, __global uint* cnt,
                           __global uint* pos, __global long* sae) {
  const uint i = (uint)get_global_id(0);
  if (i >= n) return;
  ex += base;
  ey += base;
  ep += base;
  const uint key = pl_key(ep[i], ex[i], ey[i], width, plane);
  const uint k = atomic_inc(&cnt[key]);
  pos[i] = k;
  if (k == 0) sae[key] += PL_SAE_MARK; /* exactly one work-item per cell */
}

/* Multi-level exclusive scan: each work-item owns PL_SCAN_CHUNK elements. */
__kernel void pl_scan_reduce(__global const uint* in, const uint n, __global uint* sums, const uint nsums) {
  const uint g = (uint)get_global_id(0);
  if (g >= nsums) return;
  const uint b = g * PL_SCAN_CHUNK;
  const uint e = min(n, b + PL_SCAN_CHUNK);
  uint s = 0;
  for (uint k = b; k < e; ++k) s += in[k];
  sums[g] = s;
}

/* One work-item: in-place exclusive scan of a short array (the top level). */
__kernel void pl_scan_serial(__global uint* a, const uint n) {
  if (get_global_id(0) != 0) return;
  uint run = 0;
  for (uint k = 0; k < n; ++k) {
    const uint v = a[k];
    a[k] = run;
    run += v;
  }
}

/* out[k] = base[chunk] + exclusive scan of in[] within the chunk. in and out
 * may be the same buffer: each work-item reads an element before writing it. */
__kernel void pl_scan_apply(__global const uint* in, __global uint* out, const uint n,
                            __global const uint* base, const uint nsums) {
  const uint g = (uint)get_global_id(0);
  if (g >= nsums) return;
  const uint b = g * PL_SCAN_CHUNK;
  const uint e = min(n, b + PL_SCAN_CHUNK);
  uint run = base[g];
  for (uint k = b; k < e; ++k) {
    const uint v = in[k];
    out[k] = run;
    run += v;
  }
}

__kernel void pl_scatter(__global const ushort* ex, __global const ushort* ey, __global const uchar* ep,
                         const uint n, const uint base, const uint width, const uint plane,
                         __global const uint* off, __global const uint* pos, __global uint* slot) {
  const uint i = (uint)get_global_id(0);
  if (i >= n) return;
  ex += base;
  ey += base;
  ep += base;
  const uint key = pl_key(ep[i], ex[i], ey[i], width, plane);
  slot[off[key] + pos[i]] = i;
}

inline void pl_sift_down(__global uint* s, uint root, const uint len) {
  for (;;) {
    uint child = 2 * root + 1;
    if (child >= len) return;
    if (child + 1 < len && s[child] < s[child + 1]) ++child;
    if (!(s[root] < s[child])) return;
    const uint tmp = s[root];
    s[root] = s[child];
    s[child] = tmp;
    root = child;
  }
}

/* The event that got position 0 in its cell sorts the cell's segment:
 * insertion sort for short segments, heap sort (O(n log n), no recursion)
 * for bursts at one pixel. */
__kernel void pl_sort_segments(__global const ushort* ex, __global const ushort* ey, __global const uchar* ep,
                               const uint n, const uint base, const uint width, const uint plane,
                               __global const uint* off, __global const uint* cnt, __global const uint* pos,
                               __global uint* slot) {
  const uint i = (uint)get_global_id(0);
  if (i >= n || pos[i] != 0) return;
  ex += base;
  ey += base;
  ep += base;
  const uint key = pl_key(ep[i], ex[i], ey[i], width, plane);
  const uint len = cnt[key];
  if (len < 2) return;
  __global uint* s = slot + off[key];
  if (len <= 32) {
    for (uint a = 1; a < len; ++a) {
      const uint v = s[a];
      uint b = a;
      while (b > 0 && s[b - 1] > v) {
        s[b] = s[b - 1];
        --b;
      }
      s[b] = v;
    }
    return;
  }
  for (uint r = len / 2; r-- > 0;) pl_sift_down(s, r, len);
  for (uint end = len - 1; end > 0; --end) {
    const uint tmp = s[0];
    s[0] = s[end];
    s[end] = tmp;
    pl_sift_down(s, 0, end);
  }
}

/* The time in cell `key` just before event i: the last earlier event of the
 * batch there, else the batch-start surface (unmarked). */
inline long pl_last_before(__global const long* t, __global const uint* off, __global const uint* cnt,
                           __global const uint* slot, __global const long* sae, const uint key, const uint i) {
  const long v = sae[key];
  if (v < PL_SAE_MARKED) return v; /* no event of this batch in the cell */
  const uint len = cnt[key];
  const uint base = off[key];
  uint lo = 0, hi = len; /* number of entries < i */
  while (lo < hi) {
    const uint mid = (lo + hi) / 2;
    if (slot[base + mid] < i) lo = mid + 1;
    else hi = mid;
  }
  if (lo != 0) return t[slot[base + lo - 1]];
  return v - PL_SAE_MARK;
}

__kernel void pl_filter_verdict(__global const long* t, __global const ushort* ex, __global const ushort* ey,
                                __global const uchar* ep, const uint n, const uint base, const uint width,
                                const uint height, const uint plane, __global const long* sae,
                                __global const uint* off, __global const uint* cnt, __global const uint* slot,
                                const long refractory_same, const long refractory_opposite, const long max_age,
                                const int radius, const int min_count, __global uchar* pass) {
  const uint i = (uint)get_global_id(0);
  if (i >= n) return;
  t += base;
  ex += base;
  ey += base;
  ep += base;
  pass += base;
  const int x = ex[i], y = ey[i];
  const uint p = ep[i];
  const long ti = t[i];
  uchar ok = 0;
  if (ti - pl_last_before(t, off, cnt, slot, sae, pl_key(p, x, y, width, plane), i) >= refractory_same &&
      ti - pl_last_before(t, off, cnt, slot, sae, pl_key(1u - p, x, y, width, plane), i) >= refractory_opposite) {
    const int x0 = max(0, x - radius), x1 = min((int)width - 1, x + radius);
    const int y0 = max(0, y - radius), y1 = min((int)height - 1, y + radius);
    int count = 0;
    for (int yy = y0; yy <= y1 && count < min_count; ++yy) {
      for (int xx = x0; xx <= x1 && count < min_count; ++xx) {
        if (xx == x && yy == y) continue;
        const long v = pl_last_before(t, off, cnt, slot, sae, pl_key(p, xx, yy, width, plane), i);
        if (ti - v <= max_age) ++count;
      }
    }
    ok = count >= min_count ? 1 : 0;
  }
  pass[i] = ok;
}

/* After the verdicts: the last event of each cell writes its time (which
 * also clears the cell's mark). */
__kernel void pl_sae_update(__global const long* t, __global const ushort* ex, __global const ushort* ey,
                            __global const uchar* ep, const uint n, const uint base, const uint width,
                            const uint plane, __global const uint* off, __global const uint* cnt,
                            __global const uint* slot, __global long* sae) {
  const uint i = (uint)get_global_id(0);
  if (i >= n) return;
  t += base;
  ex += base;
  ey += base;
  ep += base;
  const uint key = pl_key(ep[i], ex[i], ey[i], width, plane);
  if (slot[off[key] + cnt[key] - 1] == i) sae[key] = t[i];
}

/* ---- Tile filter: the same verdicts for devices with few fast cores ----
 *
 * The sensor is cut into tiles of 2^ts_log2 pixels square; one work-item per
 * tile walks, in stream order, every event of the piece whose pixel lies in
 * its tile or within `radius` of it (the halo). A tile reads and writes its
 * own cells in the surfaces (no other work-item touches them during the
 * launch) and keeps the cells of its halo in its scratch region: a copy
 * taken after the previous piece (pl_tile_capture) and updated by the halo
 * events it walks. So every event of the tile is judged against the
 * surfaces just before it: an earlier event that wrote a cell of its window
 * lies in the tile or its halo, and the work-item saw it first. After the
 * launch, pl_tile_capture copies each tile's halo from the surfaces into its
 * scratch again (the surfaces are complete then), ready for the next piece.
 * The per-tile lists come from a blocked counting sort (count per block and
 * tile, exclusive scan, scatter): stable, so each list is in stream order,
 * with no atomics. Integer arithmetic only.
 *   pl_tile_count      one work-item per block of `blk` events: counts[tile * nblocks + block]
 *   (scan)             exclusive prefix sum of counts, tile-major
 *   pl_tile_scatter    each block copies its events into their tiles' lists
 *   pl_tile_filter     one work-item per tile: verdicts of the tile's events
 *   pl_tile_capture    one work-item per tile: its halo from the surfaces into its scratch
 * After pl_tile_scatter, off[t * nblocks + nblocks - 1] is the end of tile
 * t's list (each block's cursor moved to the start of the next block's).
 * A list entry carries the event itself (PlTileEvent), so that the per-tile
 * walks read their events sequentially. */

typedef struct {
  long t;
  ushort x, y;
  uint ip; /* batch index within the piece (bits 0..30) and polarity (bit 31) */
} PlTileEvent; /* 16 bytes */

/* The tiles whose region (tile plus halo) holds coordinate v: [lo, hi]. */
inline int pl_tile_lo(const int v, const int radius, const int sh) { return max(0, v - radius) >> sh; }
inline int pl_tile_hi(const int v, const int radius, const int sh, const int n) { return min((v + radius) >> sh, n - 1); }

__kernel void pl_tile_count(__global const ushort* ex, __global const ushort* ey, const uint n, const uint base,
                            const int ts_log2, const int radius, const int tw, const int th, const uint blk,
                            const uint nblocks, __global uint* counts) {
  const uint b = (uint)get_global_id(0);
  if (b >= nblocks) return;
  ex += base;
  ey += base;
  const uint ntiles = (uint)(tw * th);
  for (uint q = 0; q < ntiles; ++q) counts[q * nblocks + b] = 0;
  const uint i1 = min(n, (b + 1) * blk);
  for (uint i = b * blk; i < i1; ++i) {
    const int x = ex[i], y = ey[i];
    const int x0 = pl_tile_lo(x, radius, ts_log2), x1 = pl_tile_hi(x, radius, ts_log2, tw);
    const int y0 = pl_tile_lo(y, radius, ts_log2), y1 = pl_tile_hi(y, radius, ts_log2, th);
    for (int ty = y0; ty <= y1; ++ty) {
      for (int tx = x0; tx <= x1; ++tx) ++counts[(uint)(ty * tw + tx) * nblocks + b];
    }
  }
}

__kernel void pl_tile_scatter(__global const long* t, __global const ushort* ex, __global const ushort* ey,
                              __global const uchar* ep, const uint n, const uint base, const int ts_log2,
                              const int radius, const int tw, const int th, const uint blk, const uint nblocks,
                              __global uint* off, __global PlTileEvent* list) {
  const uint b = (uint)get_global_id(0);
  if (b >= nblocks) return;
  t += base;
  ex += base;
  ey += base;
  ep += base;
  const uint i1 = min(n, (b + 1) * blk);
  for (uint i = b * blk; i < i1; ++i) {
    PlTileEvent e;
    e.t = t[i];
    e.x = ex[i];
    e.y = ey[i];
    e.ip = i | ((uint)ep[i] << 31);
    const int x = e.x, y = e.y;
    const int x0 = pl_tile_lo(x, radius, ts_log2), x1 = pl_tile_hi(x, radius, ts_log2, tw);
    const int y0 = pl_tile_lo(y, radius, ts_log2), y1 = pl_tile_hi(y, radius, ts_log2, th);
    for (int ty = y0; ty <= y1; ++ty) {
      for (int tx = x0; tx <= x1; ++tx) list[off[(uint)(ty * tw + tx) * nblocks + b]++] = e;
    }
  }
}

__kernel void pl_tile_filter(const uint base, const uint width, const uint height, const uint plane,
                             __global long* work, const int ts_log2, const int radius,
                             const int tw, const int th, const uint nblocks, __global const uint* off,
                             __global const PlTileEvent* list, __global long* scratch,
                             const long refractory_same, const long refractory_opposite, const long max_age,
                             const int min_count, __global uchar* pass) {
  const uint tile = (uint)get_global_id(0);
  if (tile >= (uint)(tw * th)) return;
  const uint end = off[tile * nblocks + nblocks - 1];
  const uint start = tile == 0 ? 0 : off[(tile - 1) * nblocks + nblocks - 1];
  if (start == end) return;
  pass += base;
  const int ts = 1 << ts_log2;
  const int tx = (int)(tile % (uint)tw), ty = (int)(tile / (uint)tw);
  const int x_lo = tx * ts, x_hi = min(x_lo + ts, (int)width); /* the tile: [x_lo, x_hi) x [y_lo, y_hi) */
  const int y_lo = ty * ts, y_hi = min(y_lo + ts, (int)height);
  const int ox = x_lo - radius, oy = y_lo - radius; /* origin of the region */
  const int ew = ts + 2 * radius;
  const uint area = (uint)(ew * ew);
  __global long* sv = scratch + (size_t)tile * 2 * area;
  for (uint k = start; k < end; ++k) {
    const PlTileEvent e = list[k];
    const int x = e.x, y = e.y;
    const uint p = e.ip >> 31, i = e.ip & 0x7fffffffu;
    const long ti = e.t;
    if (x >= x_lo && x < x_hi && y >= y_lo && y < y_hi) {
      const uint cell = (uint)y * width + (uint)x;
      __global long* same = work + p * plane;
      uchar ok = 0;
      if (ti - same[cell] >= refractory_same && ti - work[(1u - p) * plane + cell] >= refractory_opposite) {
        const int x0 = max(0, x - radius), x1 = min((int)width - 1, x + radius);
        const int y0 = max(0, y - radius), y1 = min((int)height - 1, y + radius);
        const long oldest = ti - max_age;
        int count = 0;
        if (x0 >= x_lo && x1 < x_hi && y0 >= y_lo && y1 < y_hi) {
          /* The whole window in the tile: every cell from `work`, no branch. */
          for (int yy = y0; yy <= y1; ++yy) {
            __global const long* row = same + (uint)yy * width;
            for (int xx = x0; xx <= x1; ++xx) count += row[xx] >= oldest ? 1 : 0;
          }
        } else {
          __global const long* own = sv + p * area;
          for (int yy = y0; yy <= y1; ++yy) {
            const int row_in = yy >= y_lo && yy < y_hi;
            for (int xx = x0; xx <= x1; ++xx) {
              const long v = row_in && xx >= x_lo && xx < x_hi ? same[(uint)yy * width + (uint)xx]
                                                               : own[(uint)((yy - oy) * ew + (xx - ox))];
              count += v >= oldest ? 1 : 0;
            }
          }
        }
        count -= same[cell] >= oldest ? 1 : 0; /* the event's own cell is not a neighbour */
        ok = count >= min_count ? 1 : 0;
      }
      pass[i] = ok;
      same[cell] = ti;
    } else {
      sv[p * area + (uint)((y - oy) * ew + (x - ox))] = ti;
    }
  }
}

/* The halo of each tile (cells of its region inside the sensor, outside
 * the tile) from the surfaces into the tile's scratch. */
__kernel void pl_tile_capture(const uint width, const uint height, const uint plane, __global const long* work,
                              const int ts_log2, const int radius, const int tw, const int th,
                              __global long* scratch) {
  const uint tile = (uint)get_global_id(0);
  if (tile >= (uint)(tw * th)) return;
  const int ts = 1 << ts_log2;
  const int tx = (int)(tile % (uint)tw), ty = (int)(tile / (uint)tw);
  const int x_lo = tx * ts, x_hi = min(x_lo + ts, (int)width);
  const int y_lo = ty * ts, y_hi = min(y_lo + ts, (int)height);
  const int ox = x_lo - radius, oy = y_lo - radius;
  const int ew = ts + 2 * radius;
  const uint area = (uint)(ew * ew);
  __global long* sv = scratch + (size_t)tile * 2 * area;
  const int rx0 = max(0, ox), rx1 = min((int)width, x_lo + ts + radius);
  const int ry0 = max(0, oy), ry1 = min((int)height, y_lo + ts + radius);
  for (uint p = 0; p < 2; ++p) {
    for (int y = ry0; y < ry1; ++y) {
      const int inside_row = y >= y_lo && y < y_hi;
      for (int x = rx0; x < rx1; ++x) {
        if (inside_row && x >= x_lo && x < x_hi) {
          x = x_hi - 1; /* skip the tile's own cells */
          continue;
        }
        sv[p * area + (uint)((y - oy) * ew + (x - ox))] = work[p * plane + (uint)y * width + (uint)x];
      }
    }
  }
}

/* ---- Serial filter: one work-item walks the piece in stream order ----
 *
 * The scalar filter of the reference as a kernel, for CPU devices: a single
 * work-item judges the events of the piece [base, base + n) one after the
 * other against the surfaces and writes each event's time after its
 * verdict, so every event sees exactly the surfaces after all earlier
 * events. No lists, no scratch, one launch per piece; it keeps one core of
 * the device busy and leaves the others (and the host thread) free.
 * Launched with a global size of 1 (any work-group size works: the other
 * work-items return). Integer arithmetic only.
 *
 * Its surfaces hold 32-bit times relative to a base `tb` (the host's), half
 * the memory traffic of 64-bit times: a cell is either exact (s = v - tb,
 * s >= -2^30) or PL_OLD (never written, or older than tb - 2^30). The host
 * keeps every event within [tb, tb + 2^30) (pl_sae32_rebase moves tb) and
 * uses these kernels only when every parameter age is below 2^30 us. Then,
 * with r = t - tb in [0, 2^30): for an exact cell r - s = t - v and
 * s >= r - max_age <=> v >= t - max_age, exactly; for a PL_OLD cell the true
 * age exceeds 2^30 (or the cell is "never"), so the refractory tests pass
 * and the cell is no neighbour, and the kernel finds the same: r - PL_OLD
 * >= 2^31 (in 64 bits), and PL_OLD < r - max_age (> -2^30). */
#define PL_OLD ((int)0x80000000)
#define PL_AGE_LIMIT ((long)1 << 30)

__kernel void pl_filter_serial(__global const long* t, __global const ushort* ex, __global const ushort* ey,
                               __global const uchar* ep, const uint n, const uint base, const uint width,
                               const uint height, const uint plane, __global int* sae, const long tb,
                               const int refractory_same, const int refractory_opposite, const int max_age,
                               const int radius, const int min_count, __global uchar* pass) {
  if (get_global_id(0) != 0) return;
  const int w = (int)width, h = (int)height;
  for (uint i = base; i < base + n; ++i) {
    const int x = ex[i], y = ey[i];
    const uint p = ep[i];
    const int r = (int)(t[i] - tb); /* [0, 2^30): the host's invariant */
    const uint cell = (uint)y * width + (uint)x;
    __global int* same = sae + p * plane;
    const int own = same[cell];
    const int rested = ((long)r - (long)own >= (long)refractory_same) &
                       ((long)r - (long)sae[(1u - p) * plane + cell] >= (long)refractory_opposite);
    const int oldest = r - max_age; /* > -2^30 */
    int count = 0;
    if (radius == 2 && x >= 2 && y >= 2 && x + 2 < w && y + 2 < h) {
      /* The usual 5 x 5 window inside the sensor: every cell counted, no
       * branch (the refractory result decides at the end). */
      __global const int* row = same + cell - 2 * width - 2;
      for (int k = 0; k < 5; ++k, row += width) {
        count += (row[0] >= oldest) + (row[1] >= oldest) + (row[2] >= oldest) + (row[3] >= oldest) +
                 (row[4] >= oldest);
      }
    } else if (rested) {
      const int x0 = max(0, x - radius), x1 = min(w - 1, x + radius);
      const int y0 = max(0, y - radius), y1 = min(h - 1, y + radius);
      for (int yy = y0; yy <= y1; ++yy) {
        __global const int* row = same + (uint)yy * width;
        for (int xx = x0; xx <= x1; ++xx) count += row[xx] >= oldest ? 1 : 0;
      }
    }
    count -= own >= oldest ? 1 : 0; /* the event's own cell is not a neighbour */
    pass[i] = (uchar)(rested & (count >= min_count));
    same[cell] = r;
  }
}

/* The base moves forward by delta > 0: exact cells shift, those that fall
 * below -2^30 become PL_OLD (older than any parameter age). */
__kernel void pl_sae32_rebase(__global int* sae, const uint n, const long delta) {
  const uint k = (uint)get_global_id(0);
  if (k >= n) return;
  const int s = sae[k];
  if (s == PL_OLD) return;
  const long v = (long)s - delta;
  sae[k] = v < -PL_AGE_LIMIT ? PL_OLD : (int)v;
}
