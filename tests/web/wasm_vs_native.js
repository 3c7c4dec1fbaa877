#!/usr/bin/env node
// The WebAssembly module against the native program (issue 21, docs/web.md "Same numbers"):
// each case of cases.json is run by the module (WebRun, web/binding/afsim_web.cpp) and by
// `afsim run --config`, and every index's mean and SD over the collected beats must agree
// within the cases' tolerance (a mean relative to itself, an SD relative to max(SD, |mean|):
// see compare()). Also: the module's configToml() run by `afsim run --config` gives the same
// numbers ("download config"), a refused value gives the CLI's message word for word, and a
// comparison of two different cases fails (the check can fail).
// Usage: node wasm_vs_native.js SITE_DIR AFSIM_BINARY SOURCE_DIR WORK_DIR
'use strict';
const fs = require('fs');
const path = require('path');
const {execFileSync, spawnSync} = require('child_process');

const [siteDir, afsim, sourceDir, workDir] = process.argv.slice(2).map((a) => path.resolve(a));
if (!workDir) {
  console.error('usage: node wasm_vs_native.js SITE_DIR AFSIM_BINARY SOURCE_DIR WORK_DIR');
  process.exit(2);
}
if (!fs.existsSync(path.join(siteDir, 'afsim_web.wasm'))) {
  console.log(`FAIL ${siteDir}/afsim_web.wasm is missing: build the site with make web`);
  process.exit(1);
}
const cases = JSON.parse(fs.readFileSync(path.join(__dirname, 'cases.json'), 'utf8'));
let failures = 0;
let checks = 0;
function fail(msg) {
  console.log('FAIL ' + msg);
  failures++;
}

function nativeSummary(name, configText, sets, rrFile) {
  const dir = path.join(workDir, name);
  fs.rmSync(dir, {recursive: true, force: true});
  fs.mkdirSync(dir, {recursive: true});
  fs.writeFileSync(path.join(dir, 'config.toml'), configText);
  if (rrFile) fs.copyFileSync(path.join(sourceDir, rrFile), path.join(dir, path.basename(rrFile)));
  const args = ['run', '--config', path.join(dir, 'config.toml'), '--out', path.join(dir, 'out')];
  for (const s of sets) args.push('--set', s);
  const t0 = process.hrtime.bigint();
  execFileSync(afsim, args, {stdio: ['ignore', 'ignore', 'inherit']});
  const seconds = Number(process.hrtime.bigint() - t0) / 1e9;
  return {summary: JSON.parse(fs.readFileSync(path.join(dir, 'out', 'summary.json'), 'utf8')), seconds};
}

function wasmRun(m, c, traceDt = 0) {
  const rrText = c.rr_file ? fs.readFileSync(path.join(sourceDir, c.rr_file), 'latin1') : '';
  const rrName = c.rr_file ? path.basename(c.rr_file) : '';
  const run = new m.WebRun(c.config, c.sets.join('\n'), rrName, rrText, traceDt);
  if (run.error()) throw new Error(c.name + ': ' + run.error());
  let beats = 0;
  const t0 = process.hrtime.bigint();
  for (;;) {
    const s = run.step(25);
    beats += s.beats.length;
    if (s.error) throw new Error(c.name + ': ' + s.error);
    if (s.done) break;
  }
  const seconds = Number(process.hrtime.bigint() - t0) / 1e9;
  const summary = run.summary();
  const toml = run.configToml();
  run.delete();
  if (summary.error) throw new Error(c.name + ': ' + summary.error);
  return {summary, beats, seconds, toml};
}

/// Compares every index's mean and SD; fails those above tol, reports the largest differences.
/// A mean: relative to itself. An SD: relative to the larger of itself and |mean| (per-beat values
/// that move by a relative e in the last digits move the SD by up to about e |mean|, so an SD
/// that is a small fraction of its mean, as in sinus rhythm, is compared at the index's scale).
function compare(label, catalog, wasm, native, tol, report) {
  const worst = {mean: [0, ''], sd: [0, ''], sdOwn: [0, '']};
  let bad = 0;
  catalog.forEach((info, i) => {
    const n = native.indexes[info.key];
    if (!n) {
      if (report) fail(`${label}: ${info.key} missing in summary.json`);
      bad++;
      return;
    }
    for (const field of ['mean', 'sd']) {
      const w = wasm.indexes[i][field];
      const v = n[field];
      const scale = Math.max(Math.abs(v), field === 'sd' ? Math.abs(n.mean) : 0, 1e-300);
      const rel = Math.abs(w - v) / scale;
      if (!(rel <= tol)) {
        bad++;
        if (report) fail(`${label}: ${info.key} ${field}: wasm ${w} native ${v} (rel ${rel.toExponential(2)})`);
      }
      if (rel > worst[field][0]) worst[field] = [rel, info.key];
      if (field === 'sd') {
        const own = Math.abs(w - v) / Math.max(Math.abs(v), 1e-300);
        if (own > worst.sdOwn[0]) worst.sdOwn = [own, info.key];
      }
      checks++;
    }
  });
  if (report)
    console.log(`${label}: ${catalog.length} indexes, largest difference of a mean ` +
                `${worst.mean[0].toExponential(2)} (${worst.mean[1]}), of an SD ` +
                `${worst.sd[0].toExponential(2)} of max(SD, |mean|) (${worst.sd[1]}), ` +
                `${worst.sdOwn[0].toExponential(2)} of the SD itself (${worst.sdOwn[1]})`);
  return bad;
}

const createAfsim = require(path.join(siteDir, 'afsim_web.js'));
createAfsim({wasmBinary: fs.readFileSync(path.join(siteDir, 'afsim_web.wasm'))}).then((m) => {
  const catalog = m.indexCatalog();
  const tol = cases.tolerance_rel;
  const results = [];
  for (const c of cases.cases) {
    const w = wasmRun(m, c);
    const n = nativeSummary(c.name, c.config, c.sets, c.rr_file);
    if (w.beats !== n.summary.beats) fail(`${c.name}: wasm collected ${w.beats} beats, native ${n.summary.beats}`);
    if (w.summary.beats !== n.summary.beats) fail(`${c.name}: wasm summary has ${w.summary.beats} beats`);
    compare(c.name, catalog, w.summary, n.summary, tol, true);
    const simulated = n.summary.beats + n.summary.transient_beats;
    console.log(`${c.name}: ${simulated} beats simulated: wasm (node) ${(simulated / w.seconds).toFixed(0)} beats/s, ` +
                `native afsim run ${(simulated / n.seconds).toFixed(0)} beats/s (whole process)`);
    // "download config": the complete set the module loaded, run by the native program.
    const d = nativeSummary(c.name + '-downloaded', w.toml, [], c.rr_file);
    compare(c.name + ' (configToml via afsim run --config)', catalog, w.summary, d.summary, tol, true);
    // The page traces every beat (P_lv, P_sas, P_la, V_lv every 2 ms): the same numbers.
    const traced = wasmRun(m, c, 0.002);
    compare(c.name + ' (traced as on the page)', catalog, traced.summary, n.summary, tol, true);
    results.push({c, w, n});
  }
  // The check can fail: the first case's module numbers against the second case's native ones.
  const crossed = compare('crossed', catalog, results[0].w.summary, results[1].n.summary, tol, false);
  if (crossed < catalog.length) fail(`a comparison of two different cases found only ${crossed} differences`);

  // A refused value: the module's message is the CLI's (after "afsim: error: ").
  const badSet = 'rhythm.hr_bpm = 300';
  const r = new m.WebRun('base = "anselmino2015-af"\n', badSet, '', '', 0);
  const wasmError = r.error();
  r.delete();
  const cli = spawnSync(afsim, ['run', '--preset', 'anselmino2015-af', '--set', badSet, '--out',
                                path.join(workDir, 'refused')], {encoding: 'utf8'});
  const cliLine = cli.stderr.trim().split('\n').pop();
  if (cli.status !== 2 || cliLine !== 'afsim: error: ' + wasmError)
    fail(`refused value: CLI (exit ${cli.status}) said '${cliLine}', module said '${wasmError}'`);
  else
    console.log(`refused value: both say '${wasmError}'`);
  checks++;
  // A malformed RR file: file:line.
  const rr = new m.WebRun('base = "anselmino2015-af"\n[rhythm]\nkind = "recorded"\nrr_file = "bad.txt"\n',
                          '', 'bad.txt', '0.8\n0.8x\n', 0);
  const rrError = rr.error();
  rr.delete();
  if (!/bad\.txt:2: /.test(rrError)) fail(`malformed RR file: '${rrError}' does not name bad.txt:2`);
  else console.log(`malformed RR file: '${rrError}'`);
  checks++;

  console.log(`${checks - failures} passed, ${failures} failed`);
  process.exit(failures ? 1 : 0);
}).catch((e) => {
  console.log('FAIL ' + (e && e.stack ? e.stack : e));
  process.exit(1);
});
