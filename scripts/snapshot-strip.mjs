// Export the Fig. 1-style snapshot strip of a replay without opening a browser
// window: headless Chromium loads DIR/replay.html (made by `ocelot view DIR`),
// types the times into "snapshots at" and presses "Export PNG strip".
//
//   node scripts/snapshot-strip.mjs DIR "0, 0.5, 1, 1.5, 2" OUT.png
//
// Needs Debian's chromium and `npm ci` in viewer/ (scripts/install-deps.sh).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath, pathToFileURL } from 'node:url';

const [dir, times, out] = process.argv.slice(2);
if (!dir || !times || !out) {
  console.error('usage: node scripts/snapshot-strip.mjs DIR "t1, t2, ..." OUT.png');
  process.exit(2);
}
const page_file = path.resolve(dir, 'replay.html');
if (!fs.existsSync(page_file)) {
  console.error(`snapshot-strip: ${page_file} does not exist; run \`ocelot view ${dir}\` first`);
  process.exit(2);
}
const viewerDir = path.join(path.dirname(fileURLToPath(import.meta.url)), '..', 'viewer');
const require = createRequire(path.join(viewerDir, 'package.json'));
const { chromium } = require('playwright-core');
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'ocelot-chromium-'));
let context;
try {
  context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.OCELOT_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    acceptDownloads: true,
    viewport: { width: 960, height: 720 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const page = await context.newPage();
  await page.goto(pathToFileURL(page_file).href);
  await page.waitForFunction(() => window.ocelotReplay && window.ocelotReplay.ready, null,
                             { timeout: 60000 });
  await page.locator('#snapshot-times').fill(times);
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 120000 }),
                                        page.locator('#export').click()]);
  await download.saveAs(out);
  console.log(`wrote ${out}`);
} finally {
  if (context) await context.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
