#!/usr/bin/env node
// The page in a real browser (issue 21, docs/web.md): Debian's chromium, headless, driven by
// puppeteer-core (web/package-lock.json), on the built site served from 127.0.0.1. It moves the
// heart-rate slider with the keyboard, waits until both sides have collected their beats, reads
// the indexes from the page's table, and checks them against `afsim run` given the page's own
// `--set` lines and against `afsim run --config` of the page's downloaded config. Then it types
// a value out of range and checks that the CLI's message appears next to the field. It checks
// that the page kept drawing frames while it simulated, reports the simulated beats per second
// in the browser, and saves screenshots (wide and phone-sized) in WORK_DIR.
// Usage: [AFSIM_WEB_BEATS=N] node browser_test.js SITE_DIR AFSIM_BINARY SOURCE_DIR WORK_DIR
'use strict';
const fs = require('fs');
const http = require('http');
const path = require('path');
const {execFileSync, spawnSync} = require('child_process');

const [siteDir, afsim, sourceDir, workDir] = process.argv.slice(2).map((a) => path.resolve(a));
if (!workDir) {
  console.error('usage: node browser_test.js SITE_DIR AFSIM_BINARY SOURCE_DIR WORK_DIR');
  process.exit(2);
}
const TOLERANCE_REL = 1e-4;  // as tests/web/cases.json
// Issue 21: the indexes over 200 beats. AFSIM_WEB_BEATS=2000 (at most the page's 2000) gives a
// steadier speed figure (docs/web.md "Speed").
const BEATS = Number(process.env.AFSIM_WEB_BEATS || 200);
const CHROMIUM = process.env.AFSIM_CHROMIUM || '/usr/bin/chromium';
let failures = 0, checks = 0;
function check(ok, msg) {
  checks++;
  if (!ok) { failures++; console.log('FAIL ' + msg); }
  return ok;
}
for (const [what, p] of [['the site (make web)', path.join(siteDir, 'afsim_web.wasm')],
                         ['chromium (scripts/install-deps.sh)', CHROMIUM],
                         ['puppeteer-core (scripts/install-deps.sh: npm ci in web/)',
                          path.join(sourceDir, 'web/node_modules/puppeteer-core')]]) {
  if (!fs.existsSync(p)) {
    console.log(`FAIL ${p} is missing: ${what}`);
    process.exit(1);
  }
}
const puppeteer = require(path.join(sourceDir, 'web/node_modules/puppeteer-core'));
fs.mkdirSync(workDir, {recursive: true});

const TYPES = {'.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css',
               '.wasm': 'application/wasm'};
function serve() {
  const server = http.createServer((req, res) => {
    const name = decodeURIComponent(new URL(req.url, 'http://x').pathname).replace(/^\/+/, '') ||
                 'index.html';
    const file = path.join(siteDir, path.normalize(name));
    if (!file.startsWith(siteDir) || !fs.existsSync(file)) {
      console.log(`server: 404 for ${req.url}`);
      res.writeHead(404);
      res.end();
      return;
    }
    res.writeHead(200, {'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream'});
    res.end(fs.readFileSync(file));
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve(server)));
}

function nativeSummary(name, args) {
  const out = path.join(workDir, name);
  fs.rmSync(out, {recursive: true, force: true});
  execFileSync(afsim, ['run', ...args, '--out', out], {stdio: ['ignore', 'ignore', 'inherit']});
  return JSON.parse(fs.readFileSync(path.join(out, 'summary.json'), 'utf8'));
}

/// The table's values (data-mean, data-sd of each row) against a native summary; returns the
/// number of values outside the tolerance. report = false: count only (the crossed check).
function compareTable(label, table, side, native, report = true) {
  let worst = 0, worstKey = '', outside = 0;
  for (const [key, cells] of Object.entries(table)) {
    const n = native.indexes[key];
    if (!check(!!n, `${label}: ${key} not in summary.json`)) continue;
    for (const field of ['mean', 'sd']) {
      const w = cells[side][field];
      const v = n[field];
      // As wasm_vs_native.js: a mean relative to itself, an SD relative to max(SD, |mean|).
      const rel = Math.abs(w - v) / Math.max(Math.abs(v), field === 'sd' ? Math.abs(n.mean) : 0,
                                             1e-300);
      const ok = rel <= TOLERANCE_REL;  // false for NaN (an empty cell)
      if (!ok) outside++;
      if (report) check(ok, `${label}: ${key} ${field}: page ${w}, native ${v} (rel ${rel})`);
      if (rel > worst) { worst = rel; worstKey = `${key} ${field}`; }
    }
  }
  if (report)
    console.log(`${label}: ${Object.keys(table).length} indexes of the page's table, largest ` +
                `relative difference ${worst.toExponential(2)} (${worstKey})`);
  return outside;
}

async function main() {
  const server = await serve();
  const base = `http://127.0.0.1:${server.address().port}/index.html`;
  const browser = await puppeteer.launch({
    executablePath: CHROMIUM, headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
  });
  try {
    const page = await browser.newPage();
    const consoleErrors = [];
    page.on('pageerror', (e) => consoleErrors.push(String(e)));
    page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
    await page.setViewport({width: 1280, height: 900});  // fullPage: the whole page
    await page.goto(`${base}?beats=${BEATS}`, {waitUntil: 'load'});
    await page.waitForFunction(() => window.afsimPage && window.afsimPage.ready, {timeout: 30000});

    // Move the heart-rate slider: 75 -> 90 bpm, one arrow key (one step of 1 bpm) at a time.
    await page.focus('#hr-range');
    for (let i = 0; i < 15; ++i) await page.keyboard.press('ArrowRight');
    // Count the frames the page draws while it simulates (it must yield between beats).
    await page.evaluate(() => {
      const p = window.afsimPage;
      p.frames = 0;
      p.longestFrameMs = 0;
      let last = performance.now();
      const tick = () => {
        const now = performance.now();
        p.frames++;
        p.longestFrameMs = Math.max(p.longestFrameMs, now - last);
        last = now;
        const moved = p.sides.af && p.sides.af.sets.includes('rhythm.hr_bpm = 90.0');
        if (!(moved && p.sides.af.done && p.sides.nsr.done)) requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    });
    const t0 = Date.now();
    await page.waitForFunction((hr) => {
      const p = window.afsimPage;
      const line = `rhythm.hr_bpm = ${hr.toFixed(1)}`;
      return p.sides.af && p.sides.af.sets.includes(line) && p.sides.nsr.sets.includes(line) &&
             p.sides.af.done && p.sides.nsr.done &&
             document.querySelector('#indexes td.af[data-final="yes"]') &&
             document.querySelector('#indexes td.nsr[data-final="yes"]');
    }, {timeout: 120000, polling: 100}, 90);
    const wallS = (Date.now() - t0) / 1000;
    const state = await page.evaluate(() => {
      const p = window.afsimPage;
      const table = {};
      for (const tr of document.querySelectorAll('#indexes tbody tr')) {
        const cell = (c) => ({mean: Number(tr.querySelector('td.' + c).dataset.mean),
                              sd: Number(tr.querySelector('td.' + c).dataset.sd)});
        table[tr.dataset.key] = {af: cell('af'), nsr: cell('nsr')};
      }
      const side = (s) => ({sets: s.sets, config: s.config, toml: s.toml, error: s.error,
                            beats: s.beats.length, simulated: s.simulatedBeats, stepMs: s.stepMs,
                            wallMs: s.wallMs});
      return {table, url: location.search, af: side(p.sides.af), nsr: side(p.sides.nsr),
              frames: p.frames, longestFrameMs: p.longestFrameMs,
              status: document.getElementById('status').textContent};
    });
    await page.screenshot({path: path.join(workDir, 'page.png'), fullPage: true});
    console.log(`status line: ${state.status}`);
    check(/hr=90(&|$)/.test(state.url), `the URL has the moved slider's value: ${state.url}`);
    check(state.af.sets.includes('rhythm.hr_bpm = 90.0'), `AF side's sets: ${state.af.sets}`);
    check(!state.af.error && !state.nsr.error, `errors: ${state.af.error} ${state.nsr.error}`);
    check(state.af.beats === BEATS && state.nsr.beats === BEATS,
          `beats collected: AF ${state.af.beats}, NSR ${state.nsr.beats}, expected ${BEATS}`);
    check(state.frames >= 5, `the page drew only ${state.frames} frames while simulating`);
    check(state.longestFrameMs < 500, `a frame took ${state.longestFrameMs} ms (the page froze)`);
    console.log(`the page drew ${state.frames} frames while simulating, the longest ` +
                `${state.longestFrameMs.toFixed(0)} ms`);

    const natives = {};
    for (const name of ['af', 'nsr']) {
      const s = state[name];
      const configFile = path.join(workDir, `page-${name}-config.toml`);
      fs.writeFileSync(configFile, s.config);
      const sets = [];
      for (const line of s.sets) sets.push('--set', line);
      natives[name] = nativeSummary(`native-${name}`, ['--config', configFile, ...sets]);
      compareTable(`${name}: page vs afsim run --config (base) with the page's --set lines`,
                   state.table, name, natives[name]);
      const downloaded = path.join(workDir, `page-${name}-downloaded.toml`);
      fs.writeFileSync(downloaded, s.toml);
      compareTable(`${name}: page vs afsim run --config of its downloaded config`,
                   state.table, name, nativeSummary(`downloaded-${name}`, ['--config', downloaded]));
      const perS = s.simulated / (s.stepMs / 1000);
      console.log(`${name}: ${s.simulated} beats simulated in ${(s.stepMs / 1000).toFixed(2)} s of ` +
                  `simulation (${(s.wallMs / 1000).toFixed(2)} s on the page with drawing): ` +
                  `${perS.toFixed(0)} beats/s in headless Chromium, ` +
                  `${(perS / (90 / 60)).toFixed(0)}x real time at 90 bpm`);
    }
    console.log(`both sides done ${wallS.toFixed(1)} s after the slider moved`);
    // The comparison can fail: the page's AF column against the native sinus-rhythm run.
    const crossed = compareTable('crossed', state.table, 'af', natives.nsr, false);
    check(crossed >= Object.keys(state.table).length,
          `the AF column against the native NSR run differs in only ${crossed} values`);

    // An out-of-range value typed into the heart-rate box: the CLI's message next to the field.
    await page.click('#hr', {clickCount: 3});
    await page.keyboard.type('300');
    await page.keyboard.press('Tab');
    await page.waitForFunction(() => {
      const e = document.querySelector('[data-error-for="rhythm.hr_bpm"]');
      return e && e.textContent.length > 0;
    }, {timeout: 10000});
    const shown = await page.$eval('[data-error-for="rhythm.hr_bpm"]', (e) => e.textContent);
    const cli = spawnSync(afsim, ['run', '--preset', 'anselmino2015-af', '--set',
                                  'rhythm.hr_bpm = 300.0', '--out', path.join(workDir, 'refused')],
                          {encoding: 'utf8'});
    const cliLine = cli.stderr.trim().split('\n').pop().replace(/^afsim: error: /, '');
    check(cli.status === 2 && shown.split('\n').includes(cliLine),
          `out of range: the page shows '${shown}', the CLI (exit ${cli.status}) '${cliLine}'`);
    console.log(`out of range: the page shows the CLI's '${cliLine}'`);
    await page.screenshot({path: path.join(workDir, 'page-refused.png')});

    // A recorded RR file chosen for the AF side (the file input), then a malformed one dropped
    // on the drop zone: the AF side runs the recording to the native numbers; the malformed
    // file gets the CLI's file:line message next to the drop zone.
    await page.goto(`${base}?beats=${BEATS}`, {waitUntil: 'load'});
    await page.waitForFunction(() => window.afsimPage && window.afsimPage.ready, {timeout: 30000});
    const rrSource = path.join(sourceDir, 'examples/rr-af-sample.txt');
    await (await page.$('#rr-file')).uploadFile(rrSource);
    await page.waitForFunction(() => {
      const p = window.afsimPage;
      return p.sides.af && p.sides.af.sets.includes('rhythm.kind = "recorded"') &&
             p.sides.af.done && p.sides.nsr.done &&
             document.querySelector('#indexes td.af[data-final="yes"]');
    }, {timeout: 120000, polling: 100});
    const rec = await page.evaluate(() => {
      const p = window.afsimPage;
      const table = {};
      for (const tr of document.querySelectorAll('#indexes tbody tr')) {
        const td = tr.querySelector('td.af');
        table[tr.dataset.key] = {af: {mean: Number(td.dataset.mean), sd: Number(td.dataset.sd)}};
      }
      return {table, toml: p.sides.af.toml, error: p.sides.af.error, beats: p.sides.af.beats.length,
              name: document.getElementById('rr-name').textContent};
    });
    check(!rec.error && /rr-af-sample\.txt/.test(rec.name),
          `recorded RR file: error '${rec.error}', shown '${rec.name}'`);
    const recDir = path.join(workDir, 'recorded');
    fs.rmSync(recDir, {recursive: true, force: true});
    fs.mkdirSync(recDir, {recursive: true});
    fs.writeFileSync(path.join(recDir, 'config.toml'), rec.toml);
    fs.copyFileSync(rrSource, path.join(recDir, 'rr-af-sample.txt'));
    const recNative = nativeSummary('recorded-native', ['--config', path.join(recDir, 'config.toml')]);
    check(rec.beats === recNative.beats,
          `recorded RR file: the page collected ${rec.beats} beats, native ${recNative.beats}`);
    compareTable('af with the recorded RR file: page vs afsim run --config of its downloaded config',
                 rec.table, 'af', recNative);
    await page.screenshot({path: path.join(workDir, 'page-recorded.png'), fullPage: true});

    await page.evaluate(() => {
      const dt = new DataTransfer();
      dt.items.add(new File(['0.8\n0.8x\n'], 'bad.txt', {type: 'text/plain'}));
      document.getElementById('rr-drop').dispatchEvent(
        new DragEvent('drop', {dataTransfer: dt, bubbles: true, cancelable: true}));
    });
    await page.waitForFunction(() => {
      const e = document.querySelector('[data-error-for="rhythm.rr_file"]');
      return e && e.textContent.length > 0;
    }, {timeout: 10000});
    const rrShown = await page.$eval('[data-error-for="rhythm.rr_file"]', (e) => e.textContent);
    const badDir = path.join(workDir, 'bad-rr');
    fs.rmSync(badDir, {recursive: true, force: true});
    fs.mkdirSync(badDir, {recursive: true});
    fs.writeFileSync(path.join(badDir, 'bad.txt'), '0.8\n0.8x\n');
    fs.writeFileSync(path.join(badDir, 'config.toml'),
                     'base = "anselmino2015-af"\n[rhythm]\nkind = "recorded"\nrr_file = "bad.txt"\n');
    const badCli = spawnSync(afsim, ['run', '--config', path.join(badDir, 'config.toml'), '--out',
                                     path.join(badDir, 'out')], {encoding: 'utf8'});
    // The CLI names the file by its path, the page by its name: the same line after that.
    const badLine = badCli.stderr.trim().split('\n').pop()
                      .replace(/^afsim: error: /, '').replace(badDir + path.sep, '');
    check(badCli.status === 2 && /^bad\.txt:2: /.test(badLine) && rrShown.split('\n').includes(badLine),
          `malformed RR file: the page shows '${rrShown}', the CLI (exit ${badCli.status}) '${badLine}'`);
    console.log(`malformed RR file dropped on the page: the page shows the CLI's '${badLine}'`);

    // Phone-sized: the page in one column.
    await page.setViewport({width: 390, height: 844, deviceScaleFactor: 2});
    await page.goto(`${base}?beats=40`, {waitUntil: 'load'});
    await page.waitForFunction(() => window.afsimPage && window.afsimPage.sides.af &&
                               window.afsimPage.sides.af.done, {timeout: 60000});
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    check(overflow <= 1, `on a 390 px screen the page is ${overflow} px wider than the screen`);
    await page.screenshot({path: path.join(workDir, 'page-phone.png'), fullPage: true});
    check(consoleErrors.length === 0, `errors in the page: ${consoleErrors.join(' | ')}`);
    console.log(`screenshots: ${path.join(workDir, 'page.png')}, page-refused.png, ` +
                `page-recorded.png, page-phone.png`);
  } finally {
    await browser.close();
    server.close();
  }
  console.log(`${checks - failures} passed, ${failures} failed`);
  process.exit(failures ? 1 : 0);
}

main().catch((e) => {
  console.log('FAIL ' + (e && e.stack ? e.stack : e));
  process.exit(1);
});
