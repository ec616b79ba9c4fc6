// Minimum distance between oriented boxes (OBBs), for the viewer's live readout when a plan carries no
// distance series of its own. Exact for boxes: two disjoint convex polyhedra are closest either at a
// vertex of one against the other solid, or between two edges; overlapping boxes (separating-axis test,
// 15 axes) have distance 0. Plain arrays [x, y, z], metres.

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));

/**
 * An oriented box: centre `c`, unit axes `u[0..2]`, half extents `e[0..2]` (m).
 * @param {number[]} elements column-major 4x4 world matrix (three.js Matrix4.elements)
 * @param {number[]} min local box corner, @param {number[]} max the opposite corner
 */
export function obbFromMatrix(elements, min, max) {
  const m = elements;
  const local = [(min[0] + max[0]) / 2, (min[1] + max[1]) / 2, (min[2] + max[2]) / 2];
  const c = [
    m[0] * local[0] + m[4] * local[1] + m[8] * local[2] + m[12],
    m[1] * local[0] + m[5] * local[1] + m[9] * local[2] + m[13],
    m[2] * local[0] + m[6] * local[1] + m[10] * local[2] + m[14],
  ];
  const u = [], e = [];
  for (let i = 0; i < 3; ++i) {
    const col = [m[4 * i], m[4 * i + 1], m[4 * i + 2]];
    const len = Math.hypot(col[0], col[1], col[2]);
    u.push(len > 0 ? scale(col, 1 / len) : [i === 0 ? 1 : 0, i === 1 ? 1 : 0, i === 2 ? 1 : 0]);
    e.push(((max[i] - min[i]) / 2) * len);
  }
  return { c, u, e };
}

function vertices(b) {
  const out = [];
  for (const s0 of [-1, 1]) for (const s1 of [-1, 1]) for (const s2 of [-1, 1]) {
    out.push(add(add(add(b.c, scale(b.u[0], s0 * b.e[0])), scale(b.u[1], s1 * b.e[1])), scale(b.u[2], s2 * b.e[2])));
  }
  return out;
}

function edges(b) {
  const out = [];
  for (let i = 0; i < 3; ++i) {
    const j = (i + 1) % 3, k = (i + 2) % 3;
    for (const sj of [-1, 1]) for (const sk of [-1, 1]) {
      const mid = add(add(b.c, scale(b.u[j], sj * b.e[j])), scale(b.u[k], sk * b.e[k]));
      out.push([sub(mid, scale(b.u[i], b.e[i])), add(mid, scale(b.u[i], b.e[i]))]);
    }
  }
  return out;
}

/** The point of box `b` closest to `p`. */
export function closestPointOnObb(p, b) {
  const d = sub(p, b.c);
  let q = b.c;
  for (let i = 0; i < 3; ++i) q = add(q, scale(b.u[i], clamp(dot(d, b.u[i]), -b.e[i], b.e[i])));
  return q;
}

/** Closest points of segments [p1,q1] and [p2,q2] (Ericson, Real-Time Collision Detection, 5.1.9). */
export function closestPointsOfSegments(p1, q1, p2, q2) {
  const d1 = sub(q1, p1), d2 = sub(q2, p2), r = sub(p1, p2);
  const a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
  const eps = 1e-12;
  let s, t;
  if (a <= eps && e <= eps) return [p1, p2];
  if (a <= eps) { s = 0; t = clamp(f / e, 0, 1); }
  else {
    const c = dot(d1, r);
    if (e <= eps) { t = 0; s = clamp(-c / a, 0, 1); }
    else {
      const b = dot(d1, d2), denom = a * e - b * b;
      s = denom > eps ? clamp((b * f - c * e) / denom, 0, 1) : 0;
      t = (b * s + f) / e;
      if (t < 0) { t = 0; s = clamp(-c / a, 0, 1); }
      else if (t > 1) { t = 1; s = clamp((b - c) / a, 0, 1); }
    }
  }
  return [add(p1, scale(d1, s)), add(p2, scale(d2, t))];
}

/** True when the boxes overlap (separating-axis test over the 15 candidate axes). */
export function obbsOverlap(a, b) {
  const axes = [...a.u, ...b.u];
  for (const ua of a.u) for (const ub of b.u) {
    const c = cross(ua, ub);
    const n = Math.hypot(c[0], c[1], c[2]);
    if (n > 1e-9) axes.push(scale(c, 1 / n));
  }
  const d = sub(b.c, a.c);
  for (const L of axes) {
    const ra = a.e[0] * Math.abs(dot(a.u[0], L)) + a.e[1] * Math.abs(dot(a.u[1], L)) + a.e[2] * Math.abs(dot(a.u[2], L));
    const rb = b.e[0] * Math.abs(dot(b.u[0], L)) + b.e[1] * Math.abs(dot(b.u[1], L)) + b.e[2] * Math.abs(dot(b.u[2], L));
    if (Math.abs(dot(d, L)) > ra + rb) return false;
  }
  return true;
}

/** Minimum distance between two boxes with the nearest points: {distance, pointA, pointB} (m). */
export function obbDistance(a, b) {
  if (obbsOverlap(a, b)) return { distance: 0, pointA: a.c, pointB: b.c };
  let best = { distance: Infinity, pointA: a.c, pointB: b.c };
  const consider = (pa, pb) => {
    const dd = sub(pa, pb);
    const dist = Math.hypot(dd[0], dd[1], dd[2]);
    if (dist < best.distance) best = { distance: dist, pointA: pa, pointB: pb };
  };
  for (const v of vertices(a)) consider(v, closestPointOnObb(v, b));
  for (const v of vertices(b)) consider(closestPointOnObb(v, a), v);
  const eb = edges(b);
  for (const [p1, q1] of edges(a)) for (const [p2, q2] of eb) {
    const [ca, cb] = closestPointsOfSegments(p1, q1, p2, q2);
    consider(ca, cb);
  }
  return best;
}
