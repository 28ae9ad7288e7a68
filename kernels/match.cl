/* Spec §4 / §5 distance tests of every filtered event of a microbatch against
 * a range of lines and clusters of the frozen snapshot (PlObjGeom), in float
 * with proven margins: each (event, object) test is classified as sure-yes,
 * sure-no or borderline; the host decides borderline ones with the reference
 * double functions (docs/opencl.md). shared_types.h is prepended by the host.
 */
#pragma OPENCL FP_CONTRACT OFF

/* PL_NO, PL_YES or PL_BORDER for one event (integer pixel, T = t - anchor in
 * float, converted from the exact integer difference). Must equal
 * pltrack::opencl::classify_host() operation for operation. */
inline int pl_classify(__global const PlObjGeom* g, const int ex, const int ey, const float tf) {
  const uint flags = g->flags;
  if ((flags & PL_OBJ_TESTABLE) == 0) return PL_NO;
  if ((flags & PL_OBJ_HOST) != 0) return PL_BORDER;
  const float mx = g->px + tf * g->vx;
  const float my = g->py + tf * g->vy;
  const float rx = (float)(ex - g->ox) - mx;
  const float ry = (float)(ey - g->oy) - my;
  const float b2 = rx * rx + ry * ry;
  const float mb = PL_MARGIN_CB * b2 + g->kb1 * (fabs(rx) + fabs(ry)) + g->kb0;
  const float db = b2 - g->thr_b2;
  if (db > mb) return PL_NO;
  const float tx = g->ux * rx;
  const float ty = g->uy * ry;
  const float a = fabs(tx + ty);
  const float ma = PL_MARGIN_CA * (fabs(tx) + fabs(ty)) + g->ka;
  const float da = a - g->thr_a;
  if (da > ma) return PL_NO;
  if (-da > ma && -db > mb) return PL_YES;
  return PL_BORDER;
}

/* One work-item per event: events begin + k, or list[k] when use_list. The
 * objects tested are lines [l_lo, l_hi) and clusters [c_lo, c_hi); with
 * use_grid only those registered in the event's grid cell (CSR: the items of
 * cell c are items[start[c] .. start[c + 1]), ascending), the others being
 * outside their conservative box (proven on the host). */
__kernel void pl_match(__global const long* t, __global const ushort* ex, __global const ushort* ey,
                       __global const uchar* pass, const uint begin, const uint count, __global const uint* list,
                       const int use_list, const long anchor, __global const PlObjGeom* lines, const int l_lo,
                       const int l_hi, __global const PlObjGeom* clusters, const int c_lo, const int c_hi,
                       const int use_grid, const int grid_w, __global const uint* l_start,
                       __global const int* l_items, __global const uint* c_start, __global const int* c_items,
                       __global PlMatchOut* out) {
  const uint k = (uint)get_global_id(0);
  if (k >= count) return;
  const uint i = use_list ? list[k] : begin + k;
  PlMatchOut r;
  r.nl = 0;
  r.l0 = -1;
  r.nbl = 0;
  r.nc = -1;
  r.cborder = 0;
  for (int q = 0; q < PL_MAX_BORDER_LINES; ++q) r.bl[q] = -1;
  for (int q = 0; q < PL_MAX_CLUSTERS; ++q) r.c[q] = -1;
  if (pass[i] != 0) {
    const int x = ex[i], y = ey[i];
    const float tf = convert_float(t[i] - anchor);
    const uint cell = (uint)((y / PL_GRID_CELL) * grid_w + x / PL_GRID_CELL);
    /* Lines. */
    int q0 = l_lo, q1 = l_hi;
    if (use_grid) {
      q0 = (int)l_start[cell];
      q1 = (int)l_start[cell + 1];
    }
    for (int q = q0; q < q1 && r.nl < 2; ++q) {
      const int j = use_grid ? l_items[q] : q;
      if (j < l_lo || j >= l_hi) continue;
      const int c = pl_classify(lines + j, x, y, tf);
      if (c == PL_YES) {
        if (r.nl == 0) r.l0 = j;
        ++r.nl;
      } else if (c == PL_BORDER && r.nbl <= PL_MAX_BORDER_LINES) {
        if (r.nbl < PL_MAX_BORDER_LINES) r.bl[r.nbl] = j;
        ++r.nbl;
      }
    }
    /* Clusters, only when no line surely matches (else they cannot matter). */
    if (r.nl == 0) {
      q0 = c_lo;
      q1 = c_hi;
      if (use_grid) {
        q0 = (int)c_start[cell];
        q1 = (int)c_start[cell + 1];
      }
      int nc = 0;
      for (int q = q0; q < q1; ++q) {
        const int j = use_grid ? c_items[q] : q;
        if (j < c_lo || j >= c_hi) continue;
        const int c = pl_classify(clusters + j, x, y, tf);
        if (c == PL_NO) continue;
        if (nc == PL_MAX_CLUSTERS) {
          nc = PL_MAX_CLUSTERS + 1; /* overflow: the host re-tests the range */
          break;
        }
        r.c[nc] = j;
        if (c == PL_BORDER) r.cborder |= 1u << nc;
        ++nc;
      }
      r.nc = nc;
    }
  }
  out[k] = r;
}
