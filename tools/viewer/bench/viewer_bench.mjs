// The rally viewer's figures (issue 14, docs/BENCHMARKS.md): load of a
// rally's viewer to its first drawn frame, and the frame time during
// playback, both measured in the page, in Debian's headless Chromium.
//
//   node tools/viewer/bench/viewer_bench.mjs --viewer out/rally/viewer
//        --node-modules build/release/tools/viewer/npm/node_modules
//        [--chromium /usr/bin/chromium] [--runs 5] [--play-s 5]
//
// Per run a fresh page: first frame = ttViewer.firstFrameMs (ms from the
// navigation's start to the end of the first render call); then 1x playback
// for --play-s seconds from the first serve: the median interval between
// animation frames (the frame time; Chromium's frame-rate limit is off, so a
// frame is not held back to 60 Hz) and the median work per frame (update and
// render calls). Goals: first frame <= 2000 ms, frame time median <= 16 ms.
import {createRequire} from 'node:module';
import os from 'node:os';
import path from 'node:path';
import {pathToFileURL} from 'node:url';

const opts = {chromium: '/usr/bin/chromium', runs: '5', 'play-s': '5'};
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; i += 2) opts[argv[i].replace(/^--/, '')] = argv[i + 1];
if (!opts.viewer || !opts['node-modules']) {
  console.error('viewer_bench: --viewer DIR and --node-modules DIR are required');
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(opts['node-modules']), 'noop.js'));
const puppeteer = (await import(pathToFileURL(require.resolve('puppeteer-core')).href)).default;

const median = (v) => {
  const s = [...v].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
};

const browser = await puppeteer.launch({
  executablePath: opts.chromium, headless: true,
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader',
         '--disable-gpu-vsync', '--disable-frame-rate-limit'],
});
const rows = [];
for (let run = 1; run <= Number(opts.runs); ++run) {
  const page = await browser.newPage();
  await page.setViewport({width: 1280, height: 720});
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(pathToFileURL(path.join(opts.viewer, 'index.html')).href, {timeout: 0});
  await page.waitForFunction(() => window.ttViewer && window.ttViewer.state !== 'loading', {timeout: 120000});
  const info = await page.evaluate(() => ({state: ttViewer.state, error: ttViewer.error, first: ttViewer.firstFrameMs,
                                           serves: ttViewer.serveCount, timings: ttViewer.timings}));
  if (info.state !== 'ready') throw new Error(`the page did not load: ${info.error}`);
  await page.evaluate(() => { ttViewer.resetFrameStats(); ttViewer.play(1); });
  await new Promise((r) => setTimeout(r, 1000 * Number(opts['play-s'])));
  const frames = await page.evaluate(() => { ttViewer.pause(); return ttViewer.frameStats(); });
  if (errors.length) throw new Error(`page errors: ${errors.join('; ')}`);
  rows.push({run, serves: info.serves, first: info.first, scene: info.timings.scene - info.timings.script, ...frames});
  console.error(`viewer_bench: run ${run}/${opts.runs}: first frame ${info.first.toFixed(0)} ms, ` +
                `frame ${frames.interval_median_ms.toFixed(1)} ms (${frames.frames} frames)`);
  await page.close();
}
await browser.close();

console.log(`rally viewer, ${rows[0].serves} serves, ${os.cpus().length} cores, load average ${os.loadavg()[0].toFixed(1)}`);
console.log('run  first frame ms  scene build ms  frames  frame median ms  work median ms');
for (const r of rows) {
  console.log(`${String(r.run).padStart(3)}  ${r.first.toFixed(0).padStart(14)}  ${r.scene.toFixed(0).padStart(14)}  ` +
              `${String(r.frames).padStart(6)}  ${r.interval_median_ms.toFixed(1).padStart(15)}  ${r.work_median_ms.toFixed(2).padStart(14)}`);
}
const first = median(rows.map((r) => r.first));
const frame = median(rows.map((r) => r.interval_median_ms));
console.log(`median first frame ${first.toFixed(0)} ms (goal <= 2000 ms, ratio ${(first / 2000).toFixed(2)}); ` +
            `median frame time ${frame.toFixed(1)} ms (goal <= 16 ms, ratio ${(frame / 16).toFixed(2)})`);
