// Browser test of `ocelot view` (registered with ctest as view_browser, tests/view/CMakeLists.txt).
//
// Writes a small run of the bundled lynx (view_make_run: the real walking problem's columns, the
// robot walking forward with swinging arms; no solve), runs `ocelot view` on it, opens
// DIR/replay.html in Debian's headless Chromium (/usr/bin/chromium, driven by playwright-core from
// viewer/node_modules; WebGL by SwiftShader) and checks that
//   - the page loads without console errors and draws (the canvas is not blank);
//   - after the time slider is moved to T, the robot's pixels (the screenshot with the robot
//     minus the one without it) surround the base position of link_poses.csv at T, projected with
//     the page's camera by this test's own arithmetic, and sit where the links' origins project;
//     they move between t = 0 and T as the base does;
//   - the same check fails on a blank canvas and on a wrongly placed robot (so it can fail);
//   - the snapshot export downloads a PNG strip with one panel per time.
// The iCub model (OCELOT_ICUB_URDF, default ../shared/robots/iCubGazeboV2_5/model.urdf) gets the
// same checks when it is there.
//
// Skips (exit 77) when /usr/bin/chromium or viewer/node_modules is missing, except with CI=true,
// where that is a failure. Screenshots are left in --work.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['cli', 'make-run', 'source', 'work'])
  if (!args[k]) {
    console.error('usage: browser_test.mjs --cli OCELOT --make-run VIEW_MAKE_RUN --source SRC --work DIR');
    process.exit(2);
  }

const chromiumPath = process.env.OCELOT_CHROMIUM || '/usr/bin/chromium';
const viewerDir = path.join(args.source, 'viewer');
const inCI = process.env.CI === 'true';
function skipOrFail(why) {
  if (inCI) {
    console.error('view_browser: FAILED: ' + why + ' (CI=true: the browser test must run; ' +
                  'scripts/install-deps.sh installs chromium and the npm packages)');
    process.exit(1);
  }
  console.log('view_browser: SKIPPED: ' + why + ' (install with scripts/install-deps.sh)');
  process.exit(77);
}
if (!fs.existsSync(chromiumPath)) skipOrFail(chromiumPath + ' not found (Debian package chromium)');
for (const m of ['playwright-core', 'pngjs'])
  if (!fs.existsSync(path.join(viewerDir, 'node_modules', m, 'package.json')))
    skipOrFail(path.join(viewerDir, 'node_modules', m) + " not found (run 'npm ci' in " + viewerDir + ')');
const require = createRequire(path.join(viewerDir, 'package.json'));
const { chromium } = require('playwright-core');
const { PNG } = require('pngjs');

let passed = 0, failed = 0;
function check(ok, what) {
  if (ok) {
    ++passed;
    console.log('  ok: ' + what);
  } else {
    ++failed;
    console.log('  FAILED: ' + what);
  }
  return ok;
}

// ---- geometry -----------------------------------------------------------------------------
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a) => { const n = Math.hypot(...a); return a.map((v) => v / n); };

// Perspective projection of a look-at camera (what three.js does for a PerspectiveCamera aimed by
// OrbitControls), in canvas pixels, x right, y down.
function projector(cam) {
  const f = unit(sub(cam.target, cam.position));
  const r = unit(cross(f, cam.up));
  const u = cross(r, f);
  const tan = Math.tan((cam.fov * Math.PI) / 360);
  const aspect = cam.width / cam.height;
  return (p) => {
    const d = sub(p, cam.position);
    const z = dot(d, f);
    return [((dot(d, r) / (z * tan * aspect) + 1) / 2) * cam.width,
            ((1 - dot(d, u) / (z * tan)) / 2) * cam.height];
  };
}

// link_poses.csv: time, then <link>_{x,y,z,qw,qx,qy,qz} per link.
function readPoses(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  const header = lines[0].split(',');
  const links = [];
  for (let c = 1; c + 6 < header.length; c += 7) links.push(header[c].replace(/_x$/, ''));
  const rows = lines.slice(1).map((l) => l.split(',').map(Number));
  return {
    links,
    at(t) {  // the row at time t (the test picks knot times)
      let best = rows[0];
      for (const r of rows) if (Math.abs(r[0] - t) < Math.abs(best[0] - t)) best = r;
      return links.map((_, l) => best.slice(1 + 7 * l, 4 + 7 * l));
    },
  };
}

// ---- pixels -------------------------------------------------------------------------------
// The pixels where two screenshots of the same view differ: what the hidden part drew.
function foreground(pngA, pngB) {
  const a = PNG.sync.read(pngA), b = PNG.sync.read(pngB);
  if (a.width !== b.width || a.height !== b.height) throw new Error('screenshots of different sizes');
  let n = 0, sx = 0, sy = 0, x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (let y = 0; y < a.height; ++y)
    for (let x = 0; x < a.width; ++x) {
      const i = 4 * (y * a.width + x);
      const d = Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) +
                Math.abs(a.data[i + 2] - b.data[i + 2]);
      if (d <= 40) continue;
      ++n, sx += x, sy += y;
      x0 = Math.min(x0, x), y0 = Math.min(y0, y), x1 = Math.max(x1, x), y1 = Math.max(y1, y);
    }
  return { n, width: a.width, height: a.height, box: [x0, y0, x1, y1],
           centroid: n ? [sx / n, sy / n] : [NaN, NaN] };
}

// How many distinct colours a screenshot has (a blank canvas has one).
function colours(png) {
  const p = PNG.sync.read(png);
  const seen = new Set();
  for (let i = 0; i < p.data.length && seen.size < 1000; i += 4 * 7)
    seen.add((p.data[i] << 16) | (p.data[i + 1] << 8) | p.data[i + 2]);
  return seen.size;
}

// The robot check: enough robot pixels; their bounding box holds the projected base; their
// centroid is near the centre of the projected link origins. Returns the reasons it fails.
function robotCheck(fg, base, origins) {
  const why = [];
  if (fg.n < 0.004 * fg.width * fg.height)
    why.push('only ' + fg.n + ' robot pixels of ' + fg.width * fg.height);
  const [x0, y0, x1, y1] = fg.box;
  const m = 4;
  if (!(base[0] >= x0 - m && base[0] <= x1 + m && base[1] >= y0 - m && base[1] <= y1 + m))
    why.push('the base projects to (' + base.map((v) => v.toFixed(0)) + '), outside the robot pixels [' +
             fg.box.join(', ') + ']');
  let ex0 = Infinity, ey0 = Infinity, ex1 = -Infinity, ey1 = -Infinity;
  for (const p of origins)
    ex0 = Math.min(ex0, p[0]), ey0 = Math.min(ey0, p[1]), ex1 = Math.max(ex1, p[0]), ey1 = Math.max(ey1, p[1]);
  const centre = [(ex0 + ex1) / 2, (ey0 + ey1) / 2];
  const off = Math.hypot(fg.centroid[0] - centre[0], fg.centroid[1] - centre[1]);
  if (!(off < 0.12 * fg.height))
    why.push('the robot pixels centre on (' + fg.centroid.map((v) => v.toFixed(0)) +
             '), the link origins on (' + centre.map((v) => v.toFixed(0)) + ')');
  return why;
}

// ---- one robot ----------------------------------------------------------------------------
async function testRobot(browser, name, config, sets, T) {
  console.log(name + ':');
  const dir = path.join(args.work, name);
  fs.rmSync(dir, { recursive: true, force: true });
  const t = Date.now();
  execFileSync(args['make-run'], [config, dir, '--duration', '2', '--speed', '0.3', ...sets], { stdio: 'inherit' });
  execFileSync(args.cli, ['view', dir], { stdio: 'inherit' });
  const poses = readPoses(path.join(dir, 'link_poses.csv'));
  const tGenerate = Date.now() - t;

  const page = await browser.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  const tLoad0 = Date.now();
  await page.goto('file://' + path.join(dir, 'replay.html'));
  await page.waitForFunction(() => window.ocelotReplay && window.ocelotReplay.ready, null, { timeout: 60000 });
  const tLoad = Date.now() - tLoad0;
  const gl = await page.evaluate(() => {
    const g = document.createElement('canvas').getContext('webgl2');
    const ext = g && g.getExtension('WEBGL_debug_renderer_info');
    return g ? (ext ? g.getParameter(ext.UNMASKED_RENDERER_WEBGL) : g.getParameter(g.RENDERER)) : 'none';
  });
  console.log('  WebGL: ' + gl + '; page ready in ' + tLoad + ' ms');
  check(errors.length === 0, 'loads without console errors' + (errors.length ? ': ' + errors.join(' | ') : ''));

  // A fixed camera from here on.
  await page.locator('#follow').uncheck();
  const canvas = page.locator('#view canvas');
  const shot = async (file) => {
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const png = await canvas.screenshot();
    if (file) fs.writeFileSync(path.join(args.work, file), png);
    return png;
  };
  const robotPixels = async (file) => {
    const hide = (part, on) => page.evaluate(([p, v]) => window.ocelotReplay.setVisible(p, v), [part, on]);
    for (const p of ['forces', 'contacts', 'markers']) await hide(p, false);
    const withRobot = await shot(file);
    await hide('robot', false);
    const without = await shot();
    for (const p of ['robot', 'forces', 'contacts', 'markers']) await hide(p, true);
    return { fg: foreground(withRobot, without), without };
  };

  // The time slider, moved as a user would (its input event).
  const moveSlider = (s) => page.evaluate((v) => {
    const el = document.getElementById('time');
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, s);
  await moveSlider(0);
  const start = await robotPixels(name + '_robot_t0.png');
  await moveSlider(T);
  const now = await page.evaluate(() => window.ocelotReplay.time());
  const clock = await page.locator('#clock').textContent();
  check(Math.abs(now - T) < 1e-6 && clock.includes(T.toFixed(3)), 'the slider moves the replay to t = ' + T + ' s (' + clock + ')');
  const full = await shot(name + '_t' + T + '.png');
  check(colours(full) > 50, 'the canvas is drawn (' + colours(full) + ' colours in the screenshot)');
  const { fg, without } = await robotPixels(name + '_robot_t' + T + '.png');
  const cam = await page.evaluate(() => window.ocelotReplay.camera());
  const project = projector({ ...cam, width: fg.width, height: fg.height });
  const linksT = poses.at(T), links0 = poses.at(0);
  const baseT = project(linksT[0]), base0 = project(links0[0]);
  const whyT = robotCheck(fg, baseT, linksT.map(project));
  check(whyT.length === 0, 'the robot is drawn where link_poses.csv puts it at t = ' + T + ' s (' + fg.n +
        ' pixels, box [' + fg.box.join(', ') + '], base at (' + baseT.map((v) => v.toFixed(0)) + '))' +
        (whyT.length ? ': ' + whyT.join('; ') : ''));
  const why0 = robotCheck(start.fg, base0, links0.map(project));
  check(why0.length === 0, 'and at t = 0' + (why0.length ? ': ' + why0.join('; ') : ''));
  const moved = [fg.centroid[0] - start.fg.centroid[0], fg.centroid[1] - start.fg.centroid[1]];
  const expected = [baseT[0] - base0[0], baseT[1] - base0[1]];
  check(Math.hypot(expected[0], expected[1]) > 20 &&
        Math.hypot(moved[0] - expected[0], moved[1] - expected[1]) < 0.35 * Math.hypot(expected[0], expected[1]),
        'the robot moves on screen with its base (' + moved.map((v) => v.toFixed(0)) + ' px, expected ' +
        expected.map((v) => v.toFixed(0)) + ')');

  // The check must be able to fail: a blank canvas, and the robot placed elsewhere.
  const blank = foreground(without, without);
  check(robotCheck(blank, baseT, linksT.map(project)).length > 0, 'negative: a blank canvas fails the robot check');
  const shifted = linksT.map((p) => [p[0], p[1] + 0.8, p[2]]);
  check(robotCheck(fg, project(shifted[0]), shifted.map(project)).length > 0,
        'negative: a robot 0.8 m to the side fails the robot check');

  // Snapshot export: a PNG strip, one panel per time, downloaded by the browser.
  await page.locator('#snapshot-times').fill('0, 1, 2');
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60000 }),
                                        page.locator('#export').click()]);
  const stripFile = path.join(args.work, name + '_snapshots.png');
  await download.saveAs(stripFile);
  const strip = PNG.sync.read(fs.readFileSync(stripFile));
  const size = await page.evaluate(() => [document.querySelector('#view canvas').width,
                                          document.querySelector('#view canvas').height]);
  check(strip.width === 3 * size[0] && strip.height > size[1] && colours(fs.readFileSync(stripFile)) > 50,
        'the snapshot export downloads a strip of 3 panels (' + strip.width + ' x ' + strip.height + ' px, ' +
        download.suggestedFilename() + ')');
  check(errors.length === 0, 'no console errors after the interactions' + (errors.length ? ': ' + errors.join(' | ') : ''));
  await page.close();
  console.log('  timings: run and view ' + tGenerate + ' ms, page ' + tLoad + ' ms, all ' + (Date.now() - t) + ' ms');
}

// ---- main ---------------------------------------------------------------------------------
fs.mkdirSync(args.work, { recursive: true });
const tStart = Date.now();
const userData = fs.mkdtempSync(path.join(args.work, 'chromium-profile-'));
let context;
try {
  context = await chromium.launchPersistentContext(userData, {
    executablePath: chromiumPath,
    headless: true,
    acceptDownloads: true,
    viewport: { width: 960, height: 720 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  console.log('chromium ' + (context.browser() ? context.browser().version() : '') + ' started in ' + (Date.now() - tStart) + ' ms');
  await testRobot(context, 'lynx', path.join(args.source, 'robots/lynx/walking.yaml'), [], 1.5);
  const icub = process.env.OCELOT_ICUB_URDF ||
               path.join(args.source, '..', 'shared', 'robots', 'iCubGazeboV2_5', 'model.urdf');
  if (fs.existsSync(icub))
    await testRobot(context, 'icub', path.join(args.source, 'examples/icub_walking.yaml'),
                    ['--set', 'robot.urdf=' + path.resolve(icub)], 1.5);
  else
    console.log('icub: not tested, no ' + icub + ' (OCELOT_ICUB_URDF)');
} catch (e) {
  check(false, 'the browser test ran: ' + (e && e.stack ? e.stack : e));
} finally {
  if (context) await context.close();
  fs.rmSync(userData, { recursive: true, force: true });
}
console.log('view_browser: ' + ((Date.now() - tStart) / 1000).toFixed(1) + ' s');
console.log(passed + ' passed, ' + failed + ' failed');
process.exit(failed === 0 ? 0 : 1);
