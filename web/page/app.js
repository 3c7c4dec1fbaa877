// The afsim page (docs/web.md): AF beside sinus rhythm with the same heart, beat by beat.
// Each side is a WebRun of the module (web/binding/afsim_web.cpp): the config is the preset
// plus `--set` lines made from the fields, loaded by the library's own loader, so a refused
// value gets the CLI's message and "download config" gives the complete set that
// `afsim run --config` runs to the same numbers. The runs advance a few beats per animation
// frame (at most FRAME_BUDGET_MS of simulation), so the page stays responsive.
'use strict';

const FRAME_BUDGET_MS = 12;  // simulation per frame; the rest of the frame draws
const TRACE_DT_S = 0.002;    // interval of the traces (P_lv, P_sas, P_la, V_lv)
const PRESSURE_WINDOW_S = 4;

// The fields: id, the key each sets (the --set line), its slider's range and step, and the
// preset value it starts from (read from the preset's complete TOML). The number box beside a
// slider takes any value: the loader refuses one out of the key's range, with its message.
const FIELDS = [
  {id: 'hr', label: 'heart rate [bpm]', key: 'rhythm.hr_bpm', min: 40, max: 160, step: 1},
  {id: 'cv', label: 'AF irregularity: cv of RR [1]', key: 'rhythm.af_cv', min: 0.05, max: 0.5,
   step: 0.01},
  {id: 'ea', label: 'LV contractility: E_active [mmHg/ml]', key: 'heart.lv.E_active_mmHg_per_ml',
   min: 0.5, max: 5, step: 0.01},
  {id: 'ep', label: 'LV stiffness: E_passive [mmHg/ml]', key: 'heart.lv.E_passive_mmHg_per_ml',
   min: 0.02, max: 0.4, step: 0.005},
  {id: 'vol', label: 'blood volume [ml] (added to or taken from both ventricles at the start)',
   key: 'initial.V_lv_ml', min: 800, max: 1500, step: 5},
  {id: 'svr', label: 'systemic resistance: arterioles R [mmHg s/ml]',
   key: 'systemic.arterioles_R_mmHg_s_per_ml', min: 0.2, max: 1.5, step: 0.01},
  {id: 'beats', label: 'beats to collect', key: 'simulation.beats', min: 20, max: 2000, step: 10,
   integer: true},
  {id: 'loops', label: 'PV loops drawn (last N beats)', key: null, min: 1, max: 50, step: 1,
   integer: true},
];
const DEFAULTS = {beats: 200, loops: 10};

// Teaching cases: a link a teacher could send (each only sets fields; the rest stay).
const CASES = [
  {id: 'rest', label: 'AF vs NSR at 75 bpm', note: 'The reference heart at rest: AF\'s ' +
   'irregular filling spreads stroke volume and pressure from beat to beat; sinus rhythm barely ' +
   'varies.', set: {preset: 'anselmino2015-af', hr: 75, cv: 0.24}},
  {id: 'slow', label: 'AF at 50 bpm', note: 'Slow AF: long, variable RR intervals; the loops ' +
   'spread mostly in end-diastolic volume.', set: {preset: 'anselmino2015-af', hr: 50}},
  {id: 'fast', label: 'AF at 130 bpm', note: 'Fast AF: short filling times cut stroke volume, ' +
   'and the short beats after short beats eject little: cardiac output falls behind sinus ' +
   'rhythm.', set: {preset: 'anselmino2015-af', hr: 130}},
  {id: 'stiff', label: 'stiff ventricle', note: 'Diastolic dysfunction: E_passive doubled. ' +
   'Filling pressures rise; compare the end-diastolic pressure with the reference.',
   set: {preset: 'anselmino2015-af', hr: 75, ep: 0.14}},
  {id: 'nsr', label: 'NSR heart', note: 'The nsr preset (active atria in sinus rhythm); the AF ' +
   'side of the same heart loses the atrial kick.', set: {preset: 'nsr', hr: 75}},
];

const TABLE_KEYS = ['SV', 'EF', 'CO', 'P_sas_syst', 'P_sas_dias', 'P_sas', 'V_lved', 'V_lves',
                    'P_lved', 'P_la', 'SW', 'SW_PVA', 'TTI_min', 'RPP'];

const page = {
  module: null,
  catalog: [],
  presetDefaults: {},  // preset -> {fieldId: value, V_lv, V_rv, volume}
  values: {},          // fieldId -> number; plus preset
  rr: null,            // {name, text} of a dropped RR file
  sides: {},           // af, nsr -> side state
  paused: false,
  generation: 0,
};
window.afsimPage = page;  // read by the browser test (tests/web/browser_test.js)

const $ = (id) => document.getElementById(id);

// ---- parameters ----

/// The numbers of a TOML document as parameters_to_toml writes it: "section.key" -> number.
function tomlNumbers(text) {
  const out = {};
  let section = '';
  for (const line of text.split('\n')) {
    const s = line.match(/^\[(.+)\]\s*$/);
    if (s) { section = s[1]; continue; }
    const kv = line.match(/^([A-Za-z0-9_]+) = (-?[0-9.eE+-]+|inf|nan)/);
    if (kv) out[(section ? section + '.' : '') + kv[1]] = Number(kv[2]);
  }
  return out;
}

/// A TOML float ("75.0", not "75", which the loader reads as an integer).
function tomlFloat(v) {
  const s = String(v);
  return /[.eE]|inf|nan/i.test(s) ? s : s + '.0';
}

function presetDefaults(preset) {
  if (page.presetDefaults[preset]) return page.presetDefaults[preset];
  const run = new page.module.WebRun(`base = "${preset}"\n`, '', '', '', 0);
  const error = run.error();
  const numbers = error ? {} : tomlNumbers(run.configToml());
  const volume = run.initialVolumeMl();
  run.delete();
  if (error) throw new Error(error);
  const d = {volume: Math.round(volume * 10) / 10, exactVolume: volume,
             V_lv: numbers['initial.V_lv_ml'], V_rv: numbers['initial.V_rv_ml']};
  for (const f of FIELDS) {
    if (f.key && f.id !== 'vol' && f.id !== 'beats') d[f.id] = numbers[f.key];
  }
  d.vol = d.volume;
  page.presetDefaults[preset] = d;
  return d;
}

/// The `--set` lines of one side (rhythm "af" or "nsr"), in the fields' order.
function setLines(rhythm) {
  const v = page.values;
  const d = presetDefaults(v.preset);
  const lines = [];
  const recorded = rhythm === 'af' && page.rr;
  if (recorded) {
    lines.push('rhythm.kind = "recorded"', `rhythm.rr_file = ${JSON.stringify(page.rr.name)}`);
  } else {
    lines.push(`rhythm.kind = "${rhythm}"`);
    lines.push(`rhythm.hr_bpm = ${tomlFloat(v.hr)}`);
  }
  lines.push(`rhythm.af_cv = ${tomlFloat(v.cv)}`);
  lines.push(`heart.lv.E_active_mmHg_per_ml = ${tomlFloat(v.ea)}`);
  lines.push(`heart.lv.E_passive_mmHg_per_ml = ${tomlFloat(v.ep)}`);
  lines.push(`systemic.arterioles_R_mmHg_s_per_ml = ${tomlFloat(v.svr)}`);
  if (Math.abs(v.vol - d.volume) > 1e-9) {
    const half = (v.vol - d.exactVolume) / 2;
    lines.push(`initial.V_lv_ml = ${tomlFloat(d.V_lv + half)}`);
    lines.push(`initial.V_rv_ml = ${tomlFloat(d.V_rv + half)}`);
  }
  if (!recorded) lines.push(`simulation.beats = ${Math.round(v.beats)}`);
  return lines;
}

// ---- the runs ----

function newSide(name) {
  const sets = setLines(name);
  const config = `base = "${page.values.preset}"\n`;
  const rrName = name === 'af' && page.rr ? page.rr.name : '';
  const rrText = name === 'af' && page.rr ? page.rr.text : '';
  const run = new page.module.WebRun(config, sets.join('\n'), rrName, rrText, TRACE_DT_S);
  const side = {name, run, config, sets, error: run.error(), done: false, beats: [],
                trace: {tS: [], pLv: [], pSas: [], pLa: [], vLv: []}, summary: null,
                stepMs: 0, simulatedBeats: 0, wallStart: performance.now(), wallMs: 0,
                toml: '', hist: new Array(HIST_BINS).fill(0), stats: []};
  if (side.error) {
    side.done = true;
  } else {
    side.toml = run.configToml();
    const n = tomlNumbers(side.toml);
    side.totalBeats = n['simulation.beats'];
    side.transientBeats = n['simulation.transient_beats'];
  }
  return side;
}

function appendTrace(side, t) {
  const tr = side.trace;
  for (const k of ['tS', 'pLv', 'pSas', 'pLa', 'vLv'])
    for (let i = 0; i < t[k].length; ++i) tr[k].push(t[k][i]);
  // Keep what the plots need: the pressure window and the loops' beats.
  const loops = page.values.loops || 10;
  const b = side.beats;
  const tKeepLoops = b.length > loops ? b[b.length - loops].onsetS : -Infinity;
  const tLast = tr.tS.length ? tr.tS[tr.tS.length - 1] : 0;
  const tKeep = Math.min(tKeepLoops, tLast - PRESSURE_WINDOW_S);
  let drop = 0;
  while (drop < tr.tS.length && tr.tS[drop] < tKeep) ++drop;
  if (drop > 0) for (const k of Object.keys(tr)) tr[k].splice(0, drop);
}

function stepSide(side) {
  const t0 = performance.now();
  const r = side.run.step(1);
  side.stepMs += performance.now() - t0;
  for (const b of r.beats) {
    side.beats.push(b);
    countBeat(side, b);
  }
  side.simulatedBeats = r.simulated;
  appendTrace(side, r.trace);
  if (r.error) {
    side.error = r.error;
    side.done = true;
  } else if (r.done) {
    side.done = true;
    side.summary = side.run.summary();
    if (side.summary.error) side.error = side.summary.error;
  }
  if (side.done) side.wallMs = performance.now() - side.wallStart;
}

function restart() {
  for (const s of Object.values(page.sides)) if (s.run) s.run.delete();
  page.sides = {};
  page.generation++;
  clearErrors();
  try {
    page.sides.af = newSide('af');
    page.sides.nsr = newSide('nsr');
  } catch (e) {
    showStatus(String(e.message || e), true);
    return;
  }
  for (const s of Object.values(page.sides)) if (s.error) showError(s.error, s.name);
  writeUrl();
  const gen = page.generation;
  requestAnimationFrame(() => frame(gen));
}

function frame(gen) {
  if (gen !== page.generation) return;
  const sides = Object.values(page.sides);
  if (!page.paused) {
    const t0 = performance.now();
    while (performance.now() - t0 < FRAME_BUDGET_MS) {
      let any = false;
      for (const s of sides) if (!s.done) { stepSide(s); any = true; }
      if (!any) break;
    }
  }
  draw();
  if (sides.some((s) => !s.done)) requestAnimationFrame(() => frame(gen));
}

// ---- statistics for the table while running ----

// Kept up to date as beats arrive (countBeat), so that a frame costs the same after 20 beats
// as after 5000: the histogram's counts and, per index, Welford's running mean and M2 over the
// finite values, in beat order (the numbers of a pass over all beats, to the bit).
const HIST_LO_S = 0.2, HIST_HI_S = 2.0, HIST_WIDTH_S = 0.05;
const HIST_BINS = Math.round((HIST_HI_S - HIST_LO_S) / HIST_WIDTH_S);

function countBeat(side, b) {
  const k = Math.min(HIST_BINS - 1, Math.max(0, Math.floor((b.rrS - HIST_LO_S) / HIST_WIDTH_S)));
  side.hist[k]++;
  for (let i = 0; i < b.values.length; ++i) {
    const x = b.values[i];
    if (!Number.isFinite(x)) continue;
    const st = side.stats[i] || (side.stats[i] = {n: 0, mean: 0, m2: 0});
    ++st.n;
    const d = x - st.mean;
    st.mean += d / st.n;
    st.m2 += d * (x - st.mean);
  }
}

function runningStats(side, index) {
  const st = side.stats[index] || {n: 0, mean: 0, m2: 0};
  return {mean: st.mean, sd: st.n > 1 ? Math.sqrt(st.m2 / (st.n - 1)) : NaN, count: st.n};
}

function formatNumber(x) {
  if (!Number.isFinite(x)) return '–';
  const a = Math.abs(x);
  return a >= 1000 ? x.toFixed(0) : a >= 100 ? x.toFixed(1) : a >= 1 ? x.toFixed(2) : x.toFixed(3);
}

// ---- drawing ----

const plots = {};

function pressurePlot(el, title) {
  return new uPlot({
    width: el.clientWidth || 480, height: 220, title: '',
    scales: {x: {time: false}},
    axes: [{label: 't [s]'}, {label: 'mmHg'}],
    series: [{}, {label: 'P_lv', stroke: '#1c2833', width: 1.5},
             {label: 'P_sas', stroke: '#c0392b', width: 1.5},
             {label: 'P_la', stroke: '#2471a3', width: 1.5}],
  }, [[], [], [], []], el);
}

function histogramPlot(el) {
  const bars = uPlot.paths.bars({size: [0.9, 40]});
  return new uPlot({
    width: el.clientWidth || 480, height: 220,
    scales: {x: {time: false}},
    axes: [{label: 'RR [s]'}, {label: 'beats'}],
    series: [{}, {label: 'AF', stroke: '#c0392b', fill: 'rgba(192,57,43,0.35)', paths: bars,
                  points: {show: false}},
             {label: 'sinus rhythm', stroke: '#2471a3', fill: 'rgba(36,113,163,0.35)',
              paths: bars, points: {show: false}}],
  }, [[], [], []], el);
}

function makePlots() {
  plots.pAf = pressurePlot($('p-af'));
  plots.pNsr = pressurePlot($('p-nsr'));
  plots.hist = histogramPlot($('rr-hist'));
  window.addEventListener('resize', () => {
    for (const [k, el] of [['pAf', 'p-af'], ['pNsr', 'p-nsr'], ['hist', 'rr-hist']])
      plots[k].setSize({width: $(el).clientWidth, height: 220});
  });
}

function drawPressures(plot, side) {
  const tr = side.trace;
  if (!tr.tS.length) { plot.setData([[], [], [], []]); return; }
  const tEnd = tr.tS[tr.tS.length - 1];
  let i0 = 0;
  while (i0 < tr.tS.length && tr.tS[i0] < tEnd - PRESSURE_WINDOW_S) ++i0;
  plot.setData([tr.tS.slice(i0), tr.pLv.slice(i0), tr.pSas.slice(i0), tr.pLa.slice(i0)]);
}

function drawHistogram() {
  const x = [];
  for (let i = 0; i < HIST_BINS; ++i) x.push(+(HIST_LO_S + (i + 0.5) * HIST_WIDTH_S).toFixed(3));
  const counts = (side) => (side ? side.hist.slice() : new Array(HIST_BINS).fill(0));
  plots.hist.setData([x, counts(page.sides.af), counts(page.sides.nsr)]);
}

function drawLoops(canvas, side, color) {
  const ctx = canvas.getContext('2d');
  const W = canvas.width, H = canvas.height;
  ctx.clearRect(0, 0, W, H);
  const m = {l: 48, r: 22, t: 10, b: 34};  // r: room for the last tick label
  const loops = page.values.loops || 10;
  const beats = side.beats.slice(-loops);
  const tr = side.trace;
  // Axes over fixed, readable ranges that grow with the data.
  let vMax = 160, pMax = 140;
  for (let i = 0; i < tr.tS.length; ++i) {
    vMax = Math.max(vMax, tr.vLv[i]);
    pMax = Math.max(pMax, tr.pLv[i]);
  }
  vMax = Math.ceil(vMax / 20) * 20;
  pMax = Math.ceil(pMax / 20) * 20;
  const X = (v) => m.l + (v / vMax) * (W - m.l - m.r);
  const Y = (p) => H - m.b - (p / pMax) * (H - m.t - m.b);
  ctx.strokeStyle = '#aab7b8';
  ctx.fillStyle = '#5d6d7e';
  ctx.font = '12px sans-serif';
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(m.l, m.t);
  ctx.lineTo(m.l, H - m.b);
  ctx.lineTo(W - m.r, H - m.b);
  ctx.stroke();
  for (let v = 0; v <= vMax; v += 40) ctx.fillText(String(v), X(v) - 8, H - m.b + 14);
  for (let p = 0; p <= pMax; p += 40) ctx.fillText(String(p), 20, Y(p) + 4);
  ctx.fillText('V_lv [ml]', W / 2 - 24, H - 4);
  ctx.save();
  ctx.translate(12, (H - m.b + m.t) / 2 + 30);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText('P_lv [mmHg]', 0, 0);
  ctx.restore();
  // One loop per collected beat window, older ones lighter.
  let j = 0;
  beats.forEach((b, k) => {
    const t1 = b.onsetS + b.rrS;
    while (j < tr.tS.length && tr.tS[j] < b.onsetS) ++j;
    ctx.globalAlpha = 0.25 + 0.75 * (k + 1) / beats.length;
    ctx.strokeStyle = color;
    ctx.lineWidth = k === beats.length - 1 ? 2 : 1;
    ctx.beginPath();
    let first = true;
    for (let i = j; i < tr.tS.length && tr.tS[i] < t1; ++i) {
      if (first) { ctx.moveTo(X(tr.vLv[i]), Y(tr.pLv[i])); first = false; }
      else ctx.lineTo(X(tr.vLv[i]), Y(tr.pLv[i]));
    }
    ctx.stroke();
  });
  ctx.globalAlpha = 1;
}

function drawTable() {
  const body = document.querySelector('#indexes tbody');
  if (!body.children.length) {
    for (const key of TABLE_KEYS) {
      const i = page.catalog.findIndex((c) => c.key === key);
      const tr = document.createElement('tr');
      tr.dataset.key = key;
      tr.innerHTML = `<td title="${page.catalog[i].description}">${key}</td>` +
                     `<td>${page.catalog[i].unit}</td><td class="af"></td><td class="nsr"></td>`;
      body.appendChild(tr);
    }
  }
  for (const tr of body.children) {
    const i = page.catalog.findIndex((c) => c.key === tr.dataset.key);
    for (const name of ['af', 'nsr']) {
      const side = page.sides[name];
      const td = tr.querySelector('td.' + name);
      if (!side || side.error) { td.textContent = '–'; continue; }
      const st = side.summary ? side.summary.indexes[i] : runningStats(side, i);
      // Full precision for readers (the browser test), rounded for people.
      td.dataset.mean = String(st.mean);
      td.dataset.sd = String(st.sd);
      td.dataset.final = side.summary ? 'yes' : 'no';
      td.textContent = `${formatNumber(st.mean)} ± ${formatNumber(st.sd)}`;
    }
  }
}

function draw() {
  const af = page.sides.af, nsr = page.sides.nsr;
  if (!af || !nsr) return;
  drawLoops($('pv-af'), af, '#c0392b');
  drawLoops($('pv-nsr'), nsr, '#2471a3');
  drawPressures(plots.pAf, af);
  drawPressures(plots.pNsr, nsr);
  drawHistogram();
  drawTable();
  for (const el of document.querySelectorAll('.loops-n')) el.textContent = page.values.loops;
  const part = (s, label) => {
    if (s.error) return `${label}: stopped`;
    const n = s.beats.length;
    const rate = beatsPerSecond(s);
    return `${label}: ${n}/${s.totalBeats} beats${s.done ? ' (done)' : ''}, ` +
           `${rate.toFixed(0)} simulated beats/s`;
  };
  const failed = af.error || nsr.error;
  // A refused value stops both sides with the same message: say it once.
  const errors = [...new Set([af.error, nsr.error].filter((e) => e))];
  showStatus(`${part(af, 'AF')}; ${part(nsr, 'sinus rhythm')}` +
             (errors.length ? `: ${errors.join('; ')}` : '') +
             (page.paused ? ' (paused)' : ''), !!failed);
}

/// Beats integrated (transient included) per second of time spent in step().
function beatsPerSecond(s) {
  return s.stepMs > 0 ? s.simulatedBeats / (s.stepMs / 1000) : 0;
}

// ---- errors, status ----

function clearErrors() {
  for (const el of document.querySelectorAll('.error')) el.textContent = '';
}

/// Shows a loading or run error next to the field whose key it names (else at the top).
function showError(message, sideName) {
  const label = sideName === 'af' ? 'AF side' : 'sinus rhythm side';
  let target = null;
  for (const el of document.querySelectorAll('.field[data-key]')) {
    const key = el.dataset.key;
    if (key && message.includes(`'${key}`)) target = el.querySelector('.error');
  }
  if (!target && /rr_file|RR file|\.txt:|\.csv:/.test(message))
    target = document.querySelector('[data-error-for="rhythm.rr_file"]');
  if (target) {
    if (!target.textContent.includes(message)) target.textContent += (target.textContent ? '\n' : '') + message;
  }
  showStatus(`${label}: ${message}`, true);
}

function showStatus(text, failed) {
  const el = $('status');
  el.textContent = text;
  el.classList.toggle('failed', !!failed);
}

// ---- fields, URL, files ----

function buildFields() {
  const form = $('controls');
  const anchor = $('rr-drop');
  for (const f of FIELDS) {
    const div = document.createElement('div');
    div.className = 'field';
    if (f.key) div.dataset.key = f.key;
    div.innerHTML = `<label for="${f.id}">${f.label}</label>` +
      `<input type="range" id="${f.id}-range" min="${f.min}" max="${f.max}" step="${f.step}" ` +
      `aria-label="${f.label}">` +
      `<input type="number" id="${f.id}" step="any" inputmode="decimal">` +
      `<span class="error" data-error-for="${f.key || f.id}"></span>`;
    form.insertBefore(div, anchor);
    const range = div.querySelector('input[type=range]');
    const box = div.querySelector('input[type=number]');
    range.addEventListener('input', () => { box.value = range.value; changed(f, range.value); });
    box.addEventListener('change', () => { range.value = box.value; changed(f, box.value); });
  }
  for (const c of CASES) {
    const b = document.createElement('button');
    b.type = 'button';
    b.id = 'case-' + c.id;
    b.textContent = c.label;
    b.addEventListener('click', () => applyCase(c));
    $('cases').appendChild(b);
  }
}

function setField(id, value) {
  page.values[id] = Number(value);
  const box = $(id), range = $(id + '-range');
  if (box) box.value = String(value);
  if (range) range.value = String(value);
}

let restartTimer = null;
function changed(f, text) {
  const v = Number(text);
  if (text === '' || !Number.isFinite(v)) {
    document.querySelector(`[data-error-for="${f.key || f.id}"]`).textContent =
      `'${text}' is not a number`;
    return;
  }
  page.values[f.id] = f.integer ? Math.round(v) : v;
  if (!f.key) { writeUrl(); draw(); return; }  // drawing only
  // Restart once the slider rests for a moment.
  clearTimeout(restartTimer);
  restartTimer = setTimeout(restart, 150);
}

function applyPreset(preset, keep) {
  page.values.preset = preset;
  $('preset').value = preset;
  const d = presetDefaults(preset);
  for (const f of FIELDS) {
    if (keep && keep[f.id] !== undefined) setField(f.id, keep[f.id]);
    else if (d[f.id] !== undefined) setField(f.id, d[f.id]);
    else setField(f.id, DEFAULTS[f.id]);
  }
}

function applyCase(c) {
  const keep = {beats: page.values.beats, loops: page.values.loops};
  for (const [k, v] of Object.entries(c.set)) if (k !== 'preset') keep[k] = v;
  applyPreset(c.set.preset || page.values.preset, keep);
  $('case-note').textContent = c.note;
  page.caseId = c.id;
  restart();
}

function writeUrl() {
  const q = new URLSearchParams();
  q.set('preset', page.values.preset);
  for (const f of FIELDS) q.set(f.id, String(page.values[f.id]));
  if (page.caseId) q.set('case', page.caseId);
  history.replaceState(null, '', '?' + q.toString());
}

function readUrl() {
  const q = new URLSearchParams(location.search);
  const preset = q.get('preset');
  const keep = {};
  for (const f of FIELDS) if (q.has(f.id) && q.get(f.id) !== '') keep[f.id] = Number(q.get(f.id));
  const names = page.module.presetNames();
  applyPreset(names.includes(preset) ? preset : 'anselmino2015-af', keep);
  const c = CASES.find((x) => x.id === q.get('case'));
  if (c) { $('case-note').textContent = c.note; page.caseId = c.id; }
}

function download(side) {
  const s = page.sides[side];
  if (!s || !s.toml) return;
  let text = `# afsim config from the page (${side === 'af' ? 'AF' : 'sinus rhythm'} side): ` +
             `afsim run --config afsim-${side}.toml --out OUT runs it to the page's numbers.\n`;
  if (side === 'af' && page.rr) text += `# Put ${page.rr.name} beside this file.\n`;
  text += s.toml;
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], {type: 'application/toml'}));
  a.download = `afsim-${side}.toml`;
  document.body.appendChild(a);
  a.click();
  a.remove();
}

function useRrFile(file) {
  const reader = new FileReader();
  reader.onload = () => {
    page.rr = {name: file.name, text: reader.result};
    $('rr-name').textContent = `${file.name} drives the AF side`;
    $('rr-clear').hidden = false;
    restart();
  };
  reader.readAsText(file);
}

function wireInputs() {
  const sel = $('preset');
  for (const n of page.module.presetNames()) {
    const o = document.createElement('option');
    o.value = n;
    o.textContent = n;
    sel.appendChild(o);
  }
  sel.addEventListener('change', () => {
    const keep = {beats: page.values.beats, loops: page.values.loops};
    page.caseId = null;
    $('case-note').textContent = '';
    try { applyPreset(sel.value, keep); } catch (e) { showError(String(e.message || e), 'af'); return; }
    restart();
  });
  $('restart').addEventListener('click', restart);
  $('pause').addEventListener('click', () => {
    page.paused = !page.paused;
    $('pause').textContent = page.paused ? 'resume' : 'pause';
    if (!page.paused) { const gen = page.generation; requestAnimationFrame(() => frame(gen)); }
  });
  $('download-af').addEventListener('click', () => download('af'));
  $('download-nsr').addEventListener('click', () => download('nsr'));
  $('rr-file').addEventListener('change', (e) => { if (e.target.files[0]) useRrFile(e.target.files[0]); });
  $('rr-clear').addEventListener('click', () => {
    page.rr = null;
    $('rr-name').textContent = '';
    $('rr-clear').hidden = true;
    $('rr-file').value = '';
    restart();
  });
  const drop = $('rr-drop');
  for (const ev of ['dragenter', 'dragover'])
    drop.addEventListener(ev, (e) => { e.preventDefault(); drop.classList.add('over'); });
  for (const ev of ['dragleave', 'drop'])
    drop.addEventListener(ev, () => drop.classList.remove('over'));
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    if (e.dataTransfer.files[0]) useRrFile(e.dataTransfer.files[0]);
  });
}

createAfsim().then((m) => {
  page.module = m;
  page.catalog = m.indexCatalog();
  buildFields();
  wireInputs();
  makePlots();
  readUrl();
  page.ready = true;
  restart();
}).catch((e) => showStatus('the simulator did not load: ' + (e && e.message ? e.message : e), true));
