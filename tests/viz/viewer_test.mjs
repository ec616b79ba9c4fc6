// Browser test of `multiarm view`: Debian's Chromium, headless, driven by playwright-core.
//
//   node tests/viz/viewer_test.mjs --cli BUILD/multiarm --scene SCENE.yaml --fixtures tests/viz/fixtures
//        --artifacts DIR --node-modules tools/viewer/node_modules
//
// Checks, each one a failure (exit 1) when it does not hold, never a skip:
//  1. served page: both robots of the scene load without errors, the slider moves the arms (link positions
//     change and the rendered frame differs between t = 0 and t = makespan), play advances time, the
//     minimum-distance readout is consistent with the safety distance;
//  2. a plan whose distance series touches 0: the closest pair is highlighted there;
//  3. a plan made for another scene: one line on stderr and the message on the page;
//  4. --export DIR: the folder opens from disk (file://) and animates too.
// Screenshots are saved in --artifacts.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['cli', 'scene', 'fixtures', 'artifacts', 'node-modules']) {
  if (!args[k]) { console.error(`viewer_test: missing --${k}`); process.exit(2); }
}
const CHROMIUM = '/usr/bin/chromium';
if (!fs.existsSync(CHROMIUM)) {
  console.error(`viewer_test: FAIL: ${CHROMIUM} is missing (tools/setup.sh installs Debian's chromium)`);
  process.exit(1);
}
let chromium;
try {
  ({ chromium } = createRequire(path.join(path.resolve(args['node-modules']), 'noop.js'))('playwright-core'));
} catch (e) {
  console.error(`viewer_test: FAIL: playwright-core not found in ${args['node-modules']} (run tools/setup.sh): ${e.message}`);
  process.exit(1);
}
fs.mkdirSync(args.artifacts, { recursive: true });
const fixture = (name) => path.join(args.fixtures, name);

let failures = 0;
const started = Date.now();
function check(condition, what) {
  console.log(`${condition ? 'ok  ' : 'FAIL'} [${((Date.now() - started) / 1000).toFixed(1)} s] ${what}`);
  if (!condition) failures += 1;
}

/** Starts `multiarm view ... --port 0`; resolves with {url, child, stderr()} once it prints its URL. */
function startServer(plan) {
  return new Promise((resolve, reject) => {
    const child = spawn(args.cli, ['view', args.scene, plan, '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    const timer = setTimeout(() => { child.kill(); reject(new Error(`no URL after 20 s; stderr: ${err}`)); }, 20000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) { clearTimeout(timer); resolve({ url: m[0], child, stderr: () => err }); }
    });
    child.stderr.on('data', (d) => { err += d; });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`multiarm view exited with ${code}: ${err.trim()}`)); });
  });
}

async function openViewer(context, url) {
  const page = await context.newPage();
  const console_errors = [];
  page.on('pageerror', (e) => console_errors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') console_errors.push(m.text()); });
  await page.setViewportSize({ width: 1000, height: 700 });
  await page.goto(url);
  await page.waitForFunction(() => window.multiarmViewer && window.multiarmViewer.ready, null, { timeout: 30000 });
  return { page, console_errors };
}

/** Keeps the WebGL canvas's pixels in the page under `key` (the renderer preserves its drawing buffer);
 *  returns how many distinct colours a sparse sample of them has (a blank canvas has one). */
async function snapshot(page, key) {
  return page.evaluate((k) => {
    window.multiarmViewer.render();
    const src = document.getElementById('view');
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const px = g.getImageData(0, 0, c.width, c.height).data;
    (window.__snapshots ||= {})[k] = px;
    const colours = new Set();
    for (let i = 0; i < px.length; i += 4 * 97) colours.add((px[i] >> 3) * 1024 + (px[i + 1] >> 3) * 32 + (px[i + 2] >> 3));
    return colours.size;
  }, key);
}

/** Pixels that differ clearly between two snapshots, and the pixel count. */
async function differingPixels(page, a, b) {
  return page.evaluate(([ka, kb]) => {
    const pa = window.__snapshots[ka], pb = window.__snapshots[kb];
    let n = 0;
    for (let i = 0; i < Math.min(pa.length, pb.length); i += 4) {
      if (Math.abs(pa[i] - pb[i]) + Math.abs(pa[i + 1] - pb[i + 1]) + Math.abs(pa[i + 2] - pb[i + 2]) > 24) n += 1;
    }
    return { changed: n, total: pa.length / 4 };
  }, [a, b]);
}

const tipOf = (links, robot) => links[robot].tool || Object.values(links[robot]).pop();
const dist3 = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

async function animatedChecks(page, console_errors, label) {
  const state = await page.evaluate(() => ({ robots: window.multiarmViewer.robots, errors: window.multiarmViewer.errors,
    makespan: window.multiarmViewer.makespan }));
  check(state.errors.length === 0 && console_errors.length === 0,
    `${label}: page loads without errors (${[...state.errors, ...console_errors].join(' | ') || 'none'})`);
  check(state.robots.includes('transmitter') && state.robots.includes('receiver'), `${label}: both robots loaded (${state.robots})`);
  check(state.makespan > 0, `${label}: makespan ${state.makespan} s > 0`);

  const slider = page.locator('#time-slider');
  await slider.fill('0');
  const at0 = await page.evaluate(() => ({ t: window.multiarmViewer.time, links: window.multiarmViewer.links }));
  const colours0 = await snapshot(page, 't0');
  await page.screenshot({ path: path.join(args.artifacts, `${label}_t0.png`) });
  await slider.fill(String(state.makespan));
  const atEnd = await page.evaluate(() => ({ t: window.multiarmViewer.time, links: window.multiarmViewer.links }));
  await snapshot(page, 'end');
  await page.screenshot({ path: path.join(args.artifacts, `${label}_end.png`) });

  check(Math.abs(at0.t) < 1e-9 && Math.abs(atEnd.t - state.makespan) < 1e-6, `${label}: slider sets t = 0 and t = makespan`);
  check(colours0 > 8, `${label}: the canvas shows a rendered scene (${colours0} colours sampled)`);
  for (const robot of ['transmitter', 'receiver']) {
    const moved = dist3(tipOf(at0.links, robot), tipOf(atEnd.links, robot));
    check(moved > 0.5, `${label}: ${robot}'s tip moves ${moved.toFixed(3)} m between t = 0 and t = makespan`);
  }
  const diff = await differingPixels(page, 't0', 'end');
  check(diff.changed > diff.total / 200, `${label}: rendered frame differs between t = 0 and makespan (${diff.changed} of ${diff.total} pixels)`);

  // Play advances time; pause stops it.
  await slider.fill('0');
  await page.locator('#speed').selectOption('4');
  const clickedAt = Date.now();
  await page.locator('#play').click();
  // Time advances with the wall clock times the speed, however few frames a loaded machine renders.
  const advanced = await page.waitForFunction(() => window.multiarmViewer.time > 1.0, null, { timeout: 15000 })
    .then(() => true, () => false);
  const wall = (Date.now() - clickedAt) / 1000;
  const playing = await page.evaluate(() => ({ t: window.multiarmViewer.time, p: window.multiarmViewer.isPlaying() }));
  await page.locator('#play').click();
  const paused = await page.evaluate(() => !window.multiarmViewer.isPlaying());
  check(advanced && playing.p && playing.t <= 4 * wall + 0.5,
    `${label}: play at 4x advances time (t = ${playing.t.toFixed(2)} s after ${wall.toFixed(2)} s of wall clock)`);
  check(paused, `${label}: pause stops playing`);

  // The readout agrees with the safety distance at every sampled time.
  const sweep = await page.evaluate(() => {
    const v = window.multiarmViewer, out = [];
    for (let k = 0; k <= 40; ++k) {
      v.setTime((v.makespan * k) / 40);
      out.push({ ...v.distance, highlighted: v.highlighted, text: document.getElementById('distance').textContent });
    }
    return out;
  });
  const safety = await page.evaluate(() => window.MULTIARM_DATA.scene.safety_distance_m);
  check(sweep.every((d) => Number.isFinite(d.distance_m) && d.distance_m >= 0 && /min distance \d+\.\d{3} m/.test(d.text)),
    `${label}: minimum distance shown at every time (min ${Math.min(...sweep.map((d) => d.distance_m)).toFixed(3)} m)`);
  check(sweep.every((d) => d.within_safety === (d.distance_m < safety) && (d.within_safety || d.highlighted.length === 0)),
    `${label}: highlight only within the safety distance ${safety} m`);
  return sweep;
}

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'multiarm-viewer-chromium-'));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: CHROMIUM,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    // WebGL without a GPU: Chromium's software renderer.
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
const servers = [];
try {
  // 1. served page, a plan without a distance series (the viewer computes it from the boxes)
  const s1 = await startServer(fixture('minimal_plan.json'));
  servers.push(s1.child);
  const v1 = await openViewer(context, s1.url);
  await animatedChecks(v1.page, v1.console_errors, 'served');
  const source = await v1.page.evaluate(() => window.multiarmViewer.distance.source);
  check(source === 'viewer', `served: without a series the distance is computed in the page (${source})`);
  const scene = await (await fetch(s1.url + 'scene.json')).json();
  check(Array.isArray(scene.robots) && scene.robots.length >= 2, 'served: /scene.json lists the robots');
  const missing = await fetch(s1.url + 'no/such/file.js');
  check(missing.status === 404, `served: an unknown path is 404 (${missing.status})`);
  const plan = await (await fetch(s1.url + 'plan.json')).json();
  check(plan.problem === 'crossing' && plan.robots.length === 2, 'served: /plan.json is the plan');
  check(s1.stderr().trim() === '', `served: nothing on stderr for a good plan ('${s1.stderr().trim()}')`);

  // 2. a plan whose series touches 0 at t = 15 s: the pair is highlighted there
  const s2 = await startServer(fixture('contact_plan.json'));
  servers.push(s2.child);
  const v2 = await openViewer(context, s2.url);
  const contact = await v2.page.evaluate(() => {
    const v = window.multiarmViewer;
    v.setTime(15);
    return { d: v.distance, h: v.highlighted, cls: document.getElementById('distance').className };
  });
  check(contact.d.source === 'plan' && contact.d.distance_m < 1e-9, `contact: series used, distance ${contact.d.distance_m} at t = 15 s`);
  check(contact.h.length === 2 && contact.h.includes('transmitter/antenna') && contact.h.includes('receiver/antenna'),
    `contact: closest pair highlighted (${contact.h})`);
  check(contact.cls.includes('violation'), 'contact: readout marked as a violation');
  await v2.page.screenshot({ path: path.join(args.artifacts, 'contact_t15.png') });

  // 3. a plan for another scene: message on stderr (one line) and on the page
  const s3 = await startServer(fixture('other_scene_plan.json'));
  servers.push(s3.child);
  const v3 = await openViewer(context, s3.url);
  const banner = await v3.page.evaluate(() => ({ hidden: document.getElementById('error').hidden,
    text: document.getElementById('error').textContent, robots: window.multiarmViewer.robots }));
  check(!banner.hidden && banner.text.includes("three_gantries"), `other scene: the page says so ('${banner.text}')`);
  check(banner.robots.length >= 2, 'other scene: the scene is still drawn');
  await new Promise((r) => setTimeout(r, 200));
  const lines = s3.stderr().trim().split('\n');
  check(lines.length === 1 && lines[0].includes('three_gantries'), `other scene: one line on stderr ('${s3.stderr().trim()}')`);
  await v3.page.screenshot({ path: path.join(args.artifacts, 'other_scene.png') });

  // 4. --export: opens from disk
  const exportDir = path.join(args.artifacts, 'export');
  fs.rmSync(exportDir, { recursive: true, force: true });
  const ex = spawnSync(args.cli, ['view', args.scene, fixture('minimal_plan.json'), '--export', exportDir], { encoding: 'utf8' });
  check(ex.status === 0 && fs.existsSync(path.join(exportDir, 'index.html')), `export: exit ${ex.status}, index.html written ${ex.stderr}`);
  const v4 = await openViewer(context, 'file://' + path.resolve(exportDir, 'index.html'));
  await animatedChecks(v4.page, v4.console_errors, 'exported');

  // 5. a survey plan (issue 16): its stations on the sand, acquired as the slider passes them
  const surveyPlan = path.join(args.artifacts, 'survey.json');
  const sv = spawnSync(args.cli, ['survey', args.scene, '--survey', 'cmp_center', '--dt', '0.05', '--out', surveyPlan],
    { encoding: 'utf8' });
  check(sv.status === 0, `survey: multiarm survey exits 0 (${sv.stderr.trim()})`);
  const s5 = await startServer(surveyPlan);
  servers.push(s5.child);
  const v5 = await openViewer(context, s5.url);
  const acquired = await v5.page.evaluate(() => {
    const v = window.multiarmViewer;
    const out = [];
    for (const t of [0, 10.0, v.makespan]) { v.setTime(t); out.push(v.acquired_stations); }
    return out;
  });
  const triggers = JSON.parse(fs.readFileSync(surveyPlan, 'utf8')).survey.trigger_times;
  const by10 = triggers.filter((t) => t <= 10.0).length;
  check(acquired[0] === 0 && acquired[1] === by10 && acquired[2] === 25,
    `survey: 0, ${by10} and 25 stations acquired at t = 0, 10 s and the end (${acquired})`);
  await v5.page.screenshot({ path: path.join(args.artifacts, 'survey_stations.png') });
} finally {
  for (const c of servers) c.kill();
  await context.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}
console.log(failures === 0 ? 'viewer_test: all checks passed' : `viewer_test: ${failures} check(s) failed`);
process.exit(failures === 0 ? 0 : 1);
