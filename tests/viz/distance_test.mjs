// Unit test of the viewer's box-box minimum distance (tools/viewer/src/distance.mjs) against
// distances worked out by hand: face-face, vertex-face, edge-edge, overlap, and a random sweep in
// which the result never exceeds the distance of any pair of sampled surface points.
//   node tests/viz/distance_test.mjs
import { obbFromMatrix, obbDistance, obbsOverlap, closestPointsOfSegments } from '../../tools/viewer/src/distance.mjs';

let failures = 0;
function near(actual, expected, what, tol = 1e-9) {
  const ok = Math.abs(actual - expected) <= tol;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}: ${actual} (expected ${expected})`);
  if (!ok) failures += 1;
}
function truth(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

// Column-major 4x4 (three.js Matrix4.elements) of a rotation about z by `yaw` and a translation.
function pose(x, y, z, yaw = 0, roll = 0) {
  const c = Math.cos(yaw), s = Math.sin(yaw), cr = Math.cos(roll), sr = Math.sin(roll);
  // R = Rz(yaw) * Rx(roll)
  const r = [[c, -s * cr, s * sr], [s, c * cr, -c * sr], [0, sr, cr]];
  return [r[0][0], r[1][0], r[2][0], 0, r[0][1], r[1][1], r[2][1], 0, r[0][2], r[1][2], r[2][2], 0, x, y, z, 1];
}
const unit = (x, y, z, yaw, roll) => obbFromMatrix(pose(x, y, z, yaw, roll), [-0.5, -0.5, -0.5], [0.5, 0.5, 0.5]);

// Face to face: unit cubes 3 m apart centre to centre along x.
near(obbDistance(unit(0, 0, 0), unit(3, 0, 0)).distance, 2, 'face-face');
// Scaled matrix: a 2 x 1 x 1 box (scale 2 in x) leaves 1.5 m to a cube at x = 3.
near(obbDistance(obbFromMatrix([2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], [-0.5, -0.5, -0.5], [0.5, 0.5, 0.5]),
  unit(3, 0, 0)).distance, 1.5, 'scaled box face-face');
// Vertex to face: a cube turned 45 deg about z points an edge (vertical) at the other cube's face:
// its reach along x is sqrt(2)/2.
near(obbDistance(unit(0, 0, 0, Math.PI / 4), unit(3, 0, 0)).distance, 3 - Math.SQRT1_2 - 0.5, 'edge-face (45 deg)');
// A cube rolled 45 deg about x hangs an edge sqrt(2)/2 below its centre, over the lower cube's top face.
near(obbDistance(unit(0, 0, 0, Math.PI / 4), unit(0, 0, 3, 0, Math.PI / 4)).distance, 3 - 0.5 - Math.SQRT1_2,
  'rolled cube edge over a face');
// Edge to edge: both cubes rolled 45 deg about x, the upper one also turned 90 deg about z: the
// lowest ridge of the upper cube (along y) crosses the highest ridge of the lower one (along x).
near(obbDistance(unit(0, 0, 0, 0, Math.PI / 4), unit(0, 0, 3, Math.PI / 2, Math.PI / 4)).distance, 3 - 2 * Math.SQRT1_2,
  'edge-edge (crossed ridges)');
// Diagonal corner to corner: cubes offset by (2, 2, 2): nearest points are the corners (0.5,0.5,0.5) and (1.5,1.5,1.5).
near(obbDistance(unit(0, 0, 0), unit(2, 2, 2)).distance, Math.sqrt(3), 'corner-corner');
// Overlap is 0.
truth(obbsOverlap(unit(0, 0, 0), unit(0.9, 0.3, 0, 0.3)), 'overlapping cubes overlap');
near(obbDistance(unit(0, 0, 0), unit(0.9, 0.3, 0, 0.3)).distance, 0, 'overlap distance');
truth(!obbsOverlap(unit(0, 0, 0, Math.PI / 4), unit(1.25, 0, 0)), 'a turned cube near a face does not overlap it');
// Segments: crossing skew lines 1 apart.
const [p, q] = closestPointsOfSegments([-1, 0, 0], [1, 0, 0], [0, -1, 1], [0, 1, 1]);
near(Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]), 1, 'skew segments');

// Random sweep (seeded): the box distance is a lower bound of the distance of any two surface points
// and is attained by the returned points (both on their boxes).
let seed = 12345;
const rand = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
let bad = 0;
for (let trial = 0; trial < 300; ++trial) {
  const a = unit(0, 0, 0, rand() * 6.3, rand() * 6.3);
  const b = unit((rand() - 0.5) * 6, (rand() - 0.5) * 6, (rand() - 0.5) * 6, rand() * 6.3, rand() * 6.3);
  const d = obbDistance(a, b);
  const gap = Math.hypot(d.pointA[0] - d.pointB[0], d.pointA[1] - d.pointB[1], d.pointA[2] - d.pointB[2]);
  if (d.distance > 0 && Math.abs(gap - d.distance) > 1e-9) bad += 1;
  for (let k = 0; k < 200; ++k) {
    const sample = (box) => {
      const local = [rand() - 0.5, rand() - 0.5, rand() - 0.5];
      local[Math.floor(rand() * 3)] = rand() < 0.5 ? -0.5 : 0.5;  // on a face
      return [0, 1, 2].map((i) => box.c[i] + box.u[0][i] * local[0] * 2 * box.e[0] + box.u[1][i] * local[1] * 2 * box.e[1] +
        box.u[2][i] * local[2] * 2 * box.e[2]);
    };
    const pa = sample(a), pb = sample(b);
    if (Math.hypot(pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]) < d.distance - 1e-9) bad += 1;
  }
}
truth(bad === 0, `random sweep: 300 box pairs x 200 surface samples never beat the computed distance (${bad} violations)`);
console.log(failures === 0 ? 'distance_test: all checks passed' : `distance_test: ${failures} check(s) failed`);
process.exit(failures === 0 ? 0 : 1);
