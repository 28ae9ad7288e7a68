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
 * every kernel is one work-item per element with a bounds check.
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
                           const uint n, const uint width, const uint plane, __global uint* cnt,
                           __global uint* pos, __global long* sae) {
  const uint i = (uint)get_global_id(0);
  if (i >= n) return;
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
                         const uint n, const uint width, const uint plane, __global const uint* off,
                         __global const uint* pos, __global uint* slot) {
  const uint i = (uint)get_global_id(0);
  if (i >= n) return;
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
                               const uint n, const uint width, const uint plane, __global const uint* off,
                               __global const uint* cnt, __global const uint* pos, __global uint* slot) {
  const uint i = (uint)get_global_id(0);
  if (i >= n || pos[i] != 0) return;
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
                                __global const uchar* ep, const uint n, const uint width, const uint height,
                                const uint plane, __global const long* sae, __global const uint* off,
                                __global const uint* cnt, __global const uint* slot, const long refractory_same,
                                const long refractory_opposite, const long max_age, const int radius,
                                const int min_count, __global uchar* pass) {
  const uint i = (uint)get_global_id(0);
  if (i >= n) return;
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
                            __global const uchar* ep, const uint n, const uint width, const uint plane,
                            __global const uint* off, __global const uint* cnt, __global const uint* slot,
                            __global long* sae) {
  const uint i = (uint)get_global_id(0);
  if (i >= n) return;
  const uint key = pl_key(ep[i], ex[i], ey[i], width, plane);
  if (slot[off[key] + cnt[key] - 1] == i) sae[key] = t[i];
}
