/* Layouts shared by the host (C++) and the kernels (OpenCL C 1.2).
 *
 * Every member is a 4- or 8-byte scalar, every struct a multiple of 16
 * bytes with explicit padding, so the layout is the same on both sides
 * (the host checks sizeof with static_assert). No double anywhere: the
 * kernels are float-only, and every float decision is conservative
 * (docs/opencl.md derives the margins).
 *
 * The host prepends this file to the kernel sources; the .cl files do not
 * #include it, so the embedded sources need no include path.
 */
#ifndef PLTRACK_SHARED_TYPES_H
#define PLTRACK_SHARED_TYPES_H

/* OpenCL C: drivers define __OPENCL_VERSION__; clang's own OpenCL front end
 * (the GPU compile check, tests/opencl/gpu_compile) defines only
 * __OPENCL_C_VERSION__. */
#if defined(__OPENCL_VERSION__) || defined(__OPENCL_C_VERSION__)
typedef int pl_i32;
typedef uint pl_u32;
typedef long pl_i64;
typedef float pl_f32;
#else
#include <cstdint>
typedef std::int32_t pl_i32;
typedef std::uint32_t pl_u32;
typedef std::int64_t pl_i64;
typedef float pl_f32;
#endif

/* Object flags. */
#define PL_OBJ_TESTABLE 1u /* matchable line / valid, live cluster: otherwise it matches nothing */
#define PL_OBJ_HOST 2u     /* outside the proven float range: every test is borderline (host decides) */

/* The frozen geometry of one line or cluster, as the match kernel reads it.
 * The test (spec §4, §5) in the kernel's frame, for an event at integer
 * pixel (ex, ey) and time t, with T = t - anchor (integer microseconds):
 *   m  = (px, py) + T * (vx, vy)            midpoint, relative to (ox, oy)
 *   r  = (ex - ox, ey - oy) - m
 *   a  = |ux * rx + uy * ry|                 distance to the inferred line
 *   b2 = rx^2 + ry^2                         squared distance to the midpoint
 *   match  <=>  a < thr_a  and  b2 < thr_b2  (as decided by the reference, in double)
 * Kernel margins (see PL_MARGIN_*): a decision is sure only when
 *   |a - thr_a|  > PL_MARGIN_CA * (|ux rx| + |uy ry|) + ka
 *   |b2 - thr_b2| > PL_MARGIN_CB * b2 + kb1 * (|rx| + |ry|) + kb0.
 * A cluster is the same record with zero velocity. */
typedef struct {
  pl_f32 px, py;   /* midpoint at the anchor time, minus the integer offset */
  pl_f32 vx, vy;   /* midpoint velocity, px per microsecond */
  pl_f32 ux, uy;   /* unit normal of the inferred line */
  pl_f32 thr_a;    /* distance threshold (float) */
  pl_f32 thr_b2;   /* squared midpoint threshold (float) */
  pl_f32 ka;       /* static part of the margin of a */
  pl_f32 kb1;      /* coefficient of (|rx| + |ry|) in the margin of b2 */
  pl_f32 kb0;      /* static part of the margin of b2 */
  pl_i32 ox, oy;   /* integer offset: keeps the float coordinates small */
  pl_u32 flags;    /* PL_OBJ_* */
  pl_u32 pad0, pad1;
} PlObjGeom; /* 64 bytes */

/* Dynamic margin coefficients, in units of the float unit roundoff
 * u = 2^-24 (docs/opencl.md: the derived bound is about 4.1 u for both; these
 * are 2x that, rounded up). */
#define PL_FLOAT_U 5.9604644775390625e-8f
#define PL_MARGIN_CA (10.0f * PL_FLOAT_U)
#define PL_MARGIN_CB (10.0f * PL_FLOAT_U)

/* Match classes of one (event, object) test. */
#define PL_NO 0
#define PL_YES 1
#define PL_BORDER 2

#define PL_MAX_BORDER_LINES 3
#define PL_MAX_CLUSTERS 8

/* The kernel's verdict for one event against a range of lines and clusters.
 *   nl:  sure matching lines, saturated at 2 (the kernel stops at 2)
 *   l0:  index of the first sure matching line (-1 if none)
 *   nbl: borderline lines found; PL_MAX_BORDER_LINES + 1 means "more than
 *        fit": the host re-tests every line of the range
 *   nc:  -1 when clusters were not tested (nl >= 1: they cannot matter),
 *        else the entries in c[] (sure or borderline), ascending;
 *        PL_MAX_CLUSTERS + 1 means overflow: the host re-tests the range
 *   cborder: bit k set when c[k] is borderline
 * For a rejected event (filter) the record is left as initialised: nl = 0,
 * nc = -1. */
typedef struct {
  pl_i32 nl;
  pl_i32 l0;
  pl_i32 nbl;
  pl_i32 bl[PL_MAX_BORDER_LINES];
  pl_i32 nc;
  pl_u32 cborder;
  pl_i32 c[PL_MAX_CLUSTERS];
} PlMatchOut; /* 64 bytes */

/* Side of a cell of the object grid, px: an event tests only the objects
 * registered in its cell (those whose conservative box touches the cell). */
#define PL_GRID_CELL 16

/* Chunk length of the multi-level exclusive scan (per work-item, serial). */
#define PL_SCAN_CHUNK 64

#endif /* PLTRACK_SHARED_TYPES_H */
