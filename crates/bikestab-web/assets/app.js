// bikestab workbench: the page over the JSON API (POST /api/<command>). Every number
// shown is computed by the server; this script only edits the bicycle file's text, asks,
// and draws.
'use strict';

const $ = (id) => document.getElementById(id);
const SVGNS = 'http://www.w3.org/2000/svg';
// Okabe-Ito, by continuity track.
const PALETTE = ['#0072B2', '#56B4E9', '#E69F00', '#CC79A7', '#D55E00', '#009E73', '#F0E442', '#000000'];
const SPEED_PER_MS = { 'mph': 1 / 0.44704, 'km/h': 3.6, 'm/s': 1, 'ft/s': 1 / 0.3048 };
const MARKS = { 'mph': [10, 20, 30], 'km/h': [15, 30, 45], 'm/s': [4, 8, 12], 'ft/s': [15, 30, 45] };
const INDEX_KINDS = ['stable-range-width', 'stable-range-low', 'stable-range-high', 'weave-speed', 'capsize-speed',
  'inversion-speed', 'vg-speed', 'onset-speed', 'onset-frequency', 'oscillatory-frequency', 'oscillatory-damping',
  'capsize-time-constant'];

const state = {
  base: 'baseline', // label: preset name or file stem
  text: '', // the bicycle file (TOML) being edited
  fields: [],
  pins: [],
  sweep: null,
  overlay: null,
  table: null,
  job: null,
  pending: null,
  timer: 0,
  serverPlots: {},
};
window.workbench = state; // for tests and the curious

class ApiError extends Error {
  constructor(status, message) { super(message); this.status = status; }
}

async function api(cmd, body, opts = {}) {
  const r = await fetch('/api/' + cmd, {
    method: opts.method || 'POST',
    headers: { 'content-type': 'application/json' },
    body: body === undefined ? undefined : JSON.stringify(body),
    signal: opts.signal,
  });
  if (!r.ok) {
    let m = r.statusText;
    try { m = (await r.json()).error; } catch (_) { /* not JSON */ }
    throw new ApiError(r.status, m);
  }
  if (opts.blob) return r.blob();
  const ct = r.headers.get('content-type') || '';
  return ct.startsWith('application/json') ? r.json() : r.text();
}

function status(msg, error) {
  const s = $('status');
  s.textContent = msg || '';
  s.className = error ? 'error' : '';
}

function fileName() { return state.base + '.toml'; }
function current() { return { bicycle_toml: state.text, bicycle_name: fileName() }; }
function pinBody(p) { return { bicycle_toml: p.text, bicycle_name: p.name + '.toml' }; }
function model() { return $('model').value || undefined; }
function withModel(body, m) { if (m) body.model = m; return body; }

// ------------------------------------------------------------------ the bicycle's text

function quantity(s) {
  const m = s.trim().match(/^(-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s+(\S.*)$/);
  return m ? { value: parseFloat(m[1]), unit: m[2] } : null;
}

// Every `key = "number unit"` of the file (sections and inline tables included), with
// the key as the bicycle file writes it (`rear_wheel.radius`, `rear_frame.inertia.xx`).
function parseFields(text) {
  const fields = [];
  let section = '';
  text.split('\n').forEach((line, i) => {
    const sec = line.match(/^\s*\[([^\]]+)\]/);
    if (sec) { section = sec[1].trim(); return; }
    const m = line.match(/^\s*([A-Za-z_][\w-]*)\s*=\s*(.*)$/);
    if (!m) return;
    const key = section ? section + '.' + m[1] : m[1];
    const rest = m[2];
    const hash = rest.lastIndexOf('#');
    const comment = hash >= 0 && rest.slice(hash).indexOf('"') < 0 ? rest.slice(hash + 1).trim() : '';
    if (rest.startsWith('{')) {
      const re = /([A-Za-z_][\w-]*)\s*=\s*"([^"]*)"/g;
      let mm;
      while ((mm = re.exec(rest))) {
        const q = quantity(mm[2]);
        if (q) fields.push({ key: key + '.' + mm[1], line: i, sub: mm[1], comment, section, ...q });
      }
    } else if (rest.startsWith('"')) {
      const mm = rest.match(/^"([^"]*)"/);
      const q = mm && quantity(mm[1]);
      if (q) fields.push({ key, line: i, sub: null, comment, section, ...q });
    }
  });
  return fields;
}

function fmtNum(x) {
  if (x === 0) return '0';
  return String(Number(x.toPrecision(7)));
}

function setField(f, value) {
  f.value = value;
  const lines = state.text.split('\n');
  const v = '"' + fmtNum(value) + ' ' + f.unit + '"';
  if (f.sub) {
    lines[f.line] = lines[f.line].replace(new RegExp('(\\b' + f.sub + '\\s*=\\s*)"[^"]*"'), (_, a) => a + v);
  } else {
    lines[f.line] = lines[f.line].replace(/=\s*"[^"]*"/, '= ' + v);
  }
  state.text = lines.join('\n');
}

function range(f) {
  const v = f.value;
  if (/^(deg|rad)$/.test(f.unit)) {
    const d = f.unit === 'deg' ? 15 : 0.25;
    return [v - d, v + d];
  }
  if (v === 0) return [0, 1];
  const a = v * 0.4, b = v * 1.6;
  return [Math.min(a, b), Math.max(a, b)];
}

function buildEditor() {
  state.fields = parseFields(state.text);
  const box = $('params');
  box.textContent = '';
  let section = null;
  state.fields.forEach((f, k) => {
    if (f.section !== section) {
      section = f.section;
      if (section) {
        const h = document.createElement('div');
        h.className = 'section-h';
        h.textContent = section;
        box.appendChild(h);
      }
    }
    const [lo, hi] = range(f);
    const row = document.createElement('div');
    row.className = 'param';
    const id = 'p' + k;
    const label = document.createElement('label');
    label.htmlFor = id + 'n';
    label.textContent = f.key.split('.').slice(section ? 1 : 0).join('.') + ' ';
    if (f.comment) {
      const s = document.createElement('small');
      s.textContent = f.comment;
      label.appendChild(s);
    }
    const slider = document.createElement('input');
    slider.type = 'range';
    slider.id = id + 'r';
    slider.min = lo; slider.max = hi; slider.step = (hi - lo) / 400;
    slider.value = f.value;
    slider.dataset.key = f.key;
    slider.setAttribute('aria-label', f.key + ' (' + f.unit + ') slider');
    const num = document.createElement('input');
    num.type = 'number';
    num.id = id + 'n';
    num.step = 'any';
    num.value = fmtNum(f.value);
    num.dataset.key = f.key;
    const unit = document.createElement('span');
    unit.className = 'unit';
    unit.textContent = f.unit;
    unit.title = f.unit;
    slider.addEventListener('input', () => {
      const x = parseFloat(slider.value);
      num.value = fmtNum(x);
      setField(f, x);
      schedule();
    });
    num.addEventListener('change', () => {
      const x = parseFloat(num.value);
      if (!Number.isFinite(x)) { status(f.key + ': give a number (' + f.unit + ')', true); return; }
      if (x < parseFloat(slider.min)) slider.min = x;
      if (x > parseFloat(slider.max)) slider.max = x;
      slider.value = x;
      setField(f, x);
      schedule();
    });
    row.append(label, slider, num, unit);
    box.appendChild(row);
  });
  const calspan = !/^\s*parameterization\s*=/m.test(state.text);
  $('units').disabled = !calspan;
  $('units').title = calspan ? '' : 'the benchmark and geometry forms are written in SI';
  if (calspan) $('units').value = /"[^"]*\b(in|lbf)\b/.test(state.text) ? 'imperial' : 'metric';
  const name = state.text.match(/^\s*name\s*=\s*"([^"]*)"/m);
  $('bike-name').textContent = name ? name[1] : state.base;
}

// ------------------------------------------------------------------ opening bicycles

async function openPreset(name) {
  const text = await api('show', { bicycle: name, format: 'toml' });
  setDesign(name, text);
}

async function openFile(name, text) {
  const lower = name.toLowerCase();
  const stem = name.replace(/^.*[\\/]/, '').replace(/\.(toml|txt|ya?ml|m)$/i, '') || 'bicycle';
  let toml = text;
  const format = lower.endsWith('.txt') ? 'bicycleparameters'
    : /\.ya?ml$/.test(lower) ? 'yaml' : lower.endsWith('.m') ? 'jbike6' : null;
  if (format) {
    // Other formats are edited as the benchmark TOML they convert to.
    toml = await api('convert', { bicycle_text: text, bicycle_format: format, bicycle_name: name, to: 'benchmark' });
  } else {
    await api('show', { bicycle_toml: text, bicycle_name: stem + '.toml' }); // loads and validates, or says why
  }
  $('preset').value = '';
  setDesign(stem, toml);
  status('opened ' + name);
}

function setDesign(base, text) {
  state.base = base.replace(/[^A-Za-z0-9._ -]/g, '') || 'bicycle';
  state.text = text;
  buildEditor();
  update();
}

async function readFile(file) {
  const buf = await file.arrayBuffer();
  let text;
  try { text = new TextDecoder('utf-8', { fatal: true }).decode(buf); } catch (_) {
    text = new TextDecoder('latin1').decode(buf); // JBike6 files are often Latin-1
  }
  try { await openFile(file.name, text); } catch (e) { status(file.name + ': ' + e.message, true); }
}

// ------------------------------------------------------------------ live update

function schedule() {
  clearTimeout(state.timer);
  state.timer = setTimeout(update, 120);
}

async function update() {
  if (state.pending) state.pending.abort();
  const ctl = new AbortController();
  state.pending = ctl;
  saveHash();
  const m = model();
  const ov = $('overlay').value;
  try {
    const [sweep, table, overlay] = await Promise.all([
      api('sweep', withModel({ ...current(), points: 400 }, m), { signal: ctl.signal }),
      api('workbench/table', withModel({ bicycles: [current()] }, m), { signal: ctl.signal }),
      ov && ov !== m ? api('sweep', withModel({ ...current(), points: 400 }, ov), { signal: ctl.signal })
        .catch((e) => ({ error: e.message })) : Promise.resolve(null),
    ]);
    if (ctl.signal.aborted) return;
    state.sweep = sweep;
    state.overlay = overlay && !overlay.error ? overlay : null;
    state.table = table;
    drawIndices(table);
    drawEigen();
    drawLocus();
    fillModes();
    if (state.pins.length) updateCompare();
    status(overlay && overlay.error ? 'overlay: ' + overlay.error : '', !!(overlay && overlay.error));
    document.body.dataset.updated = String(Date.now());
  } catch (e) {
    if (e.name === 'AbortError') return;
    status(e.message, true);
  }
}

function drawIndices(table) {
  const tb = $('indices').tBodies[0];
  tb.textContent = '';
  for (const [label, cells] of table.rows) {
    const tr = tb.insertRow();
    tr.insertCell().textContent = label;
    const td = tr.insertCell();
    td.className = 'num';
    td.textContent = cells[0];
  }
  const cap = $('indices').createCaption();
  cap.textContent = table.labels[0] + ', model ' + table.compare.columns[0].model + ' (speeds in ' + table.unit + ')';
}

// ------------------------------------------------------------------ charts (SVG)

function el(name, attrs, parent) {
  const e = document.createElementNS(SVGNS, name);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}

function ticks(lo, hi, n) {
  const span = hi - lo;
  const step0 = span / Math.max(n, 1);
  const mag = Math.pow(10, Math.floor(Math.log10(step0)));
  const step = [1, 2, 2.5, 5, 10].map((f) => f * mag).find((s) => s >= step0) || 10 * mag;
  const out = [];
  for (let t = Math.ceil(lo / step) * step, k = 0; t <= hi + 1e-9 * span && k < 50; t += step, k++) out.push(Math.abs(t) < 1e-12 ? 0 : t);
  return out;
}

// A line chart: series [{points: [[x, y] | null], colour, dash, name}], shaded x bands.
function lineChart(o) {
  const W = o.width || 560, H = o.height || 250;
  const m = { l: 52, r: 12, t: 10, b: 38 };
  const svg = el('svg', { xmlns: SVGNS, viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': o.title, 'font-family': 'sans-serif', 'font-size': 11 });
  const bg = el('rect', { x: 0, y: 0, width: W, height: H, fill: '#fff' }, svg);
  const [x0, x1] = o.xr, [y0, y1] = o.yr;
  const X = (x) => m.l + (x - x0) / (x1 - x0) * (W - m.l - m.r);
  const Y = (y) => H - m.b - (y - y0) / (y1 - y0) * (H - m.t - m.b);
  const clipId = 'c' + Math.random().toString(36).slice(2);
  const defs = el('defs', {}, svg);
  const cp = el('clipPath', { id: clipId }, defs);
  el('rect', { x: m.l, y: m.t, width: W - m.l - m.r, height: H - m.t - m.b }, cp);
  for (const [a, b] of o.bands || []) {
    const xa = X(Math.max(a, x0)), xb = X(Math.min(b, x1));
    if (xb > xa) el('rect', { x: xa, y: m.t, width: xb - xa, height: H - m.t - m.b, fill: 'rgba(0,158,115,0.14)', class: 'stable-band' }, svg);
  }
  const g = el('g', { stroke: '#e3e7eb' }, svg);
  for (const t of ticks(x0, x1, 8)) {
    el('line', { x1: X(t), x2: X(t), y1: m.t, y2: H - m.b }, g);
    el('text', { x: X(t), y: H - m.b + 14, 'text-anchor': 'middle', fill: '#333', stroke: 'none' }, svg).textContent = +t.toPrecision(6);
  }
  for (const t of ticks(y0, y1, 6)) {
    el('line', { x1: m.l, x2: W - m.r, y1: Y(t), y2: Y(t), stroke: t === 0 ? '#888' : '#e3e7eb' }, g);
    el('text', { x: m.l - 5, y: Y(t) + 4, 'text-anchor': 'end', fill: '#333' }, svg).textContent = +t.toPrecision(6);
  }
  if (o.vzero && x0 < 0 && x1 > 0) el('line', { x1: X(0), x2: X(0), y1: m.t, y2: H - m.b, stroke: '#888' }, svg);
  el('rect', { x: m.l, y: m.t, width: W - m.l - m.r, height: H - m.t - m.b, fill: 'none', stroke: '#999' }, svg);
  el('text', { x: (m.l + W - m.r) / 2, y: H - 6, 'text-anchor': 'middle', fill: '#333' }, svg).textContent = o.xlabel;
  el('text', { x: 12, y: (m.t + H - m.b) / 2, 'text-anchor': 'middle', transform: `rotate(-90 12 ${(m.t + H - m.b) / 2})`, fill: '#333' }, svg).textContent = o.ylabel;
  const plot = el('g', { 'clip-path': `url(#${clipId})` }, svg);
  for (const s of o.series) {
    let d = '', pen = false;
    for (const p of s.points) {
      if (!p) { pen = false; continue; }
      d += (pen ? 'L' : 'M') + X(p[0]).toFixed(1) + ' ' + Y(p[1]).toFixed(1);
      pen = true;
    }
    if (d) el('path', { d, fill: 'none', stroke: s.colour, 'stroke-width': s.width || 1.8, 'stroke-dasharray': s.dash || '', class: 'series', 'data-name': s.name }, plot);
  }
  for (const mk of o.marks || []) {
    el('circle', { cx: X(mk.x), cy: Y(mk.y), r: 3.5, fill: '#fff', stroke: mk.colour, 'stroke-width': 1.5 }, plot);
    el('text', { x: X(mk.x) + 5, y: Y(mk.y) - 5, fill: '#333' }, plot).textContent = mk.label;
  }
  // Legend under the axes, in rows (it never covers a curve).
  const names = o.legend || [];
  const lg = el('g', { class: 'legend' }, svg);
  let lx = m.l, ly = H + 12;
  for (const n of names) {
    const w = 34 + 6.2 * n.name.length;
    if (lx + w > W - m.r) { lx = m.l; ly += 15; }
    el('line', { x1: lx, x2: lx + 20, y1: ly - 4, y2: ly - 4, stroke: n.colour, 'stroke-width': 2, 'stroke-dasharray': n.dash || '' }, lg);
    el('text', { x: lx + 24, y: ly, fill: '#333' }, lg).textContent = n.name;
    lx += w;
  }
  const total = names.length ? ly + 8 : H;
  svg.setAttribute('viewBox', `0 0 ${W} ${total}`);
  bg.setAttribute('height', total);
  return svg;
}

function unitOf(sweep) { return sweep.speed_unit; }

// Tracks of a sweep: track id -> {mode at the top speed, points}.
const COLOURS = new Map();
function colourOf(mode) {
  if (!COLOURS.has(mode)) COLOURS.set(mode, PALETTE[COLOURS.size % PALETTE.length]);
  return COLOURS.get(mode);
}

function tracks(sweep) {
  const t = new Map();
  sweep.points.forEach((p, k) => {
    for (const r of p.roots) {
      if (!t.has(r.track)) t.set(r.track, { mode: r.mode, rows: new Array(sweep.points.length).fill(null) });
      const tr = t.get(r.track);
      tr.rows[k] = r;
      tr.mode = r.mode;
    }
  });
  return [...t.entries()].sort((a, b) => a[0] - b[0]);
}

function bands() {
  const u = unitOf(state.sweep), f = SPEED_PER_MS[u] || 1;
  const col = state.table && state.table.compare.columns[0];
  return ((col && col.stable_speed_windows_m_per_s) || []).map(([a, b]) => [a * f, b * f]);
}

function drawEigen() {
  const s = state.sweep, u = unitOf(s), f = SPEED_PER_MS[u] || 1;
  const xs = s.points.map((p) => p.speed_m_per_s * f);
  const xr = [xs[0], xs[xs.length - 1]];
  const reSeries = [], imSeries = [], legend = [];
  const add = (sw, dash, suffix) => {
    for (const [, tr] of tracks(sw)) {
      const colour = colourOf(tr.mode);
      const x = sw.points.map((p) => p.speed_m_per_s * f);
      reSeries.push({ name: tr.mode + suffix, colour, dash, points: tr.rows.map((r, k) => r && [x[k], r.re]) });
      imSeries.push({ name: tr.mode + suffix, colour, dash, points: tr.rows.map((r, k) => r && r.im > 0 ? [x[k], r.im / (2 * Math.PI)] : null) });
      if (!legend.some((l) => l.name === tr.mode + suffix)) legend.push({ name: tr.mode + suffix, colour, dash });
    }
  };
  add(s, '', '');
  if (state.overlay) add(state.overlay, '5 3', ' [' + state.overlay.model + ']');
  const re = $('eig-re'), im = $('eig-im');
  re.textContent = ''; im.textContent = '';
  re.appendChild(lineChart({ title: 'Real parts against speed, ' + s.model, xr, yr: [-20, 10], series: reSeries, bands: bands(),
    xlabel: 'speed (' + u + ')', ylabel: 'Re λ (1/s)', legend: legend.slice(0, 10) }));
  let fmax = 0.5;
  for (const se of imSeries) for (const p of se.points) if (p && p[1] < 20) fmax = Math.max(fmax, p[1]);
  im.appendChild(lineChart({ title: 'Frequencies against speed', xr, yr: [0, Math.min(fmax * 1.1, 12)], series: imSeries, bands: bands(),
    xlabel: 'speed (' + u + ')  — shaded: stable speeds', ylabel: 'Im λ / 2π (Hz)', height: 200 }));
}

function drawLocus() {
  const s = state.sweep, u = unitOf(s), f = SPEED_PER_MS[u] || 1;
  const series = [], marks = [], legend = [];
  const add = (sw, dash, suffix) => {
    const x = sw.points.map((p) => p.speed_m_per_s * f);
    for (const [, tr] of tracks(sw)) {
      const colour = colourOf(tr.mode);
      series.push({ name: tr.mode, colour, dash, points: tr.rows.map((r) => r && [r.re, r.im]) });
      if (!legend.some((l) => l.name === tr.mode + suffix)) legend.push({ name: tr.mode + suffix, colour, dash });
      if (dash) continue;
      for (const mk of MARKS[u] || []) {
        let best = -1, d = Infinity;
        x.forEach((v, k) => { if (Math.abs(v - mk) < d) { d = Math.abs(v - mk); best = k; } });
        const r = tr.rows[best];
        if (r && r.im > 1e-9 && d < (x[1] - x[0]) * 1.01) marks.push({ x: r.re, y: r.im, colour, label: mk + ' ' + u });
      }
    }
  };
  add(s, '', '');
  if (state.overlay) add(state.overlay, '5 3', ' [' + state.overlay.model + ']');
  const box = $('locus');
  box.textContent = '';
  box.appendChild(lineChart({ title: 'Root locus, ' + s.model, xr: [-16, 6], yr: [-14, 14], series, marks, vzero: true,
    xlabel: 'Re λ (1/s)', ylabel: 'Im λ (1/s)', height: 470, legend: legend.slice(0, 10) }));
}

// ------------------------------------------------------------------ pins and compare

function renderPins() {
  const ul = $('pins');
  ul.textContent = '';
  state.pins.forEach((p, k) => {
    const li = document.createElement('li');
    li.textContent = p.name + ' ';
    const reset = document.createElement('button');
    reset.type = 'button';
    reset.textContent = 'Reset to this';
    reset.setAttribute('aria-label', 'Reset the design to ' + p.name);
    reset.addEventListener('click', () => setDesign(p.base, p.text));
    const rm = document.createElement('button');
    rm.type = 'button';
    rm.textContent = '×';
    rm.setAttribute('aria-label', 'Remove ' + p.name);
    rm.addEventListener('click', () => { state.pins.splice(k, 1); renderPins(); updateCompare(); });
    li.append(reset, rm);
    ul.appendChild(li);
  });
}

function pin() {
  const n = state.pins.length + 1;
  state.pins.push({ name: state.base + '-pin' + n, base: state.base, text: state.text });
  renderPins();
  updateCompare();
  status('pinned ' + state.base + '-pin' + n);
}

async function updateCompare() {
  const t = $('compare');
  if (!state.pins.length) { t.tHead.textContent = ''; t.tBodies[0].textContent = ''; return; }
  try {
    const r = await api('workbench/table', withModel({ bicycles: [current(), ...state.pins.map(pinBody)] }, model()));
    t.tHead.textContent = '';
    const hr = t.tHead.insertRow();
    const th0 = document.createElement('th');
    th0.textContent = 'index (' + r.unit + ')';
    hr.appendChild(th0);
    r.labels.forEach((l, k) => {
      const th = document.createElement('th');
      th.textContent = k === 0 ? l + ' (current)' : l;
      hr.appendChild(th);
    });
    const tb = t.tBodies[0];
    tb.textContent = '';
    for (const [label, cells] of r.rows) {
      const tr = tb.insertRow();
      tr.insertCell().textContent = label;
      for (const c of cells) {
        const td = tr.insertCell();
        td.className = 'num';
        const [v, diff] = c.split('\n');
        td.textContent = v;
        if (diff) {
          const s = document.createElement('div');
          s.className = 'diff';
          s.textContent = diff;
          td.appendChild(s);
        }
      }
    }
  } catch (e) { status('compare: ' + e.message, true); }
}

// ------------------------------------------------------------------ server-drawn plots

function plotBody(kind) {
  const b = { kind, format: 'json', width: 900, height: 560 };
  const m = model();
  if (m) b.model = m;
  if (kind === 'design-chart') {
    b.bicycles = [current(), ...state.pins.map(pinBody)];
    b.trail = $('rule-trail').value;
  } else {
    b.bicycles = [current()];
  }
  if (kind === 'response') {
    if ($('resp-speed').value.trim()) b.speed = [$('resp-speed').value.trim()];
    b.input = $('resp-input').value;
    b.excitation = $('resp-excitation').value;
  }
  if (kind === 'bode') {
    if ($('bode-speed').value.trim()) b.speed = $('bode-speed').value.split(',').map((x) => x.trim());
    b['output-variable'] = $('bode-output').value;
    b.input = $('bode-input').value;
  }
  if (kind === 'sensitivity') b.of = $('tornado-of').value;
  if (kind === 'map') {
    const n = $('map-steps').value;
    Object.assign(b, { x: $('map-x').value, 'x-range': $('map-x-range').value, y: $('map-y').value,
      'y-range': $('map-y-range').value, 'x-steps': n, 'y-steps': n, index: $('map-index').value });
    if (!b.model || b.model === 'whipple') b.model = 'calspan-reduced';
  }
  return b;
}

function showServerPlot(kind, boxId, r) {
  state.serverPlots[kind] = r;
  const box = $(boxId);
  box.innerHTML = r.svg; // our own server's SVG
  const svg = box.querySelector('svg');
  if (svg) { svg.setAttribute('role', 'img'); svg.setAttribute('aria-label', kind + ' plot'); }
}

async function serverPlot(kind, boxId, after) {
  try {
    status('drawing ' + kind + '…');
    const body = plotBody(kind);
    const r = await api('plot', body);
    state.serverPlots[kind + ':body'] = body;
    showServerPlot(kind, boxId, r);
    if (after) after(r);
    status('');
  } catch (e) { status(kind + ': ' + e.message, true); }
}

// An HTML element (el makes SVG ones).
function hel(name, attrs, parent) {
  const e = document.createElement(name);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}

// The acceptance criteria with margins (`bikestab check`).
async function showCheck() {
  try {
    status('checking…');
    const r = await api('check', withModel({ ...current() }, model()));
    const tb = $('check').tBodies[0];
    tb.innerHTML = '';
    const f = (x) => (x === null || x === undefined ? '—' : fmtNum(x));
    for (const v of r.criteria) {
      const tr = hel('tr', {}, tb);
      const u = v.unit ? ' ' + v.unit : '';
      hel('td', {}, tr).textContent = v.index + ' ' + v.bound;
      hel('td', {}, tr).textContent = v.value !== null ? f(v.value) + u : (v.why || '—');
      hel('td', {}, tr).textContent = v.limit.map(f).join('–') + u;
      hel('td', {}, tr).textContent = v.margin !== null ? f(v.margin) + u : '—';
      const p = hel('td', { class: v.pass ? 'pass' : 'fail' }, tr);
      p.textContent = v.pass ? 'pass' : 'FAIL';
    }
    $('check-verdict').textContent = (r.pass ? 'PASS' : 'FAIL') + ': ' + r.criteria.filter((v) => v.pass).length + ' of ' + r.criteria.length + ' criteria pass.';
    status('');
  } catch (e) { status('check: ' + e.message, true); }
}

// The smallest change that passes (`bikestab improve`); the result can be opened.
async function showImprove() {
  try {
    status('searching…');
    const body = withModel({ ...current(), vary: $('improve-vary').value.split(',').map((x) => x.trim()).filter(Boolean) }, model());
    const w = $('improve-within').value.trim();
    if (w) body.within = w.split(';').map((x) => x.trim()).filter(Boolean);
    const r = await api('improve', body);
    const box = $('improve');
    box.innerHTML = '';
    const p = hel('p', {}, box);
    p.textContent = r.already_passed ? 'The design already passes every criterion.'
      : r.pass ? 'Passes every criterion with a change of size ' + r.norm.toFixed(3) + ' (relative to the searched ranges):'
        : 'No design within the bounds passes; this one fails least:';
    const t = hel('table', {}, box);
    const head = hel('tr', {}, t);
    for (const h of ['parameter', 'from', 'to']) hel('th', {}, head).textContent = h;
    for (const c of r.changes) {
      const tr = hel('tr', {}, t);
      hel('td', {}, tr).textContent = c.parameter;
      hel('td', {}, tr).textContent = fmtNum(c.from) + ' ' + c.unit;
      hel('td', {}, tr).textContent = fmtNum(c.to) + ' ' + c.unit;
    }
    if (!r.already_passed) {
      const open = hel('button', { type: 'button' }, box);
      open.textContent = 'Open the changed design';
      open.addEventListener('click', () => setDesign(state.base + '-improved', r.file));
    }
    status('');
  } catch (e) { status('improve: ' + e.message, true); }
}

async function startMap() {
  const body = plotBody('map');
  const go = $('map-go'), cancel = $('map-cancel'), prog = $('map-progress');
  try {
    const { job } = await api('jobs/map', body);
    state.job = job;
    state.serverPlots['map:body'] = body;
    go.disabled = true; cancel.disabled = false;
    status('computing the map…');
    for (let k = 0; k < 100000; k++) {
      await new Promise((res) => setTimeout(res, 250));
      const s = await api('jobs/' + job, undefined, { method: 'GET' });
      if (s.state === 'running') { prog.max = s.total || 1; prog.value = s.done; continue; }
      if (s.state === 'done') { prog.value = prog.max; showServerPlot('map', 'map', s.result); status((s.result.messages || []).join(' ')); }
      else if (s.state === 'cancelled') status('map cancelled');
      else status('map: ' + s.error, true);
      break;
    }
  } catch (e) { status('map: ' + e.message, true); }
  state.job = null;
  go.disabled = false; cancel.disabled = true;
}

async function cancelMap() {
  if (state.job) await api('jobs/' + state.job, undefined, { method: 'DELETE' }).catch(() => {});
}

// ------------------------------------------------------------------ mode shapes

function fillModes() {
  const sel = $('modes-mode');
  if (!sel || !state.sweep) return;
  const seen = new Set([...sel.options].map((o) => o.value));
  for (const [, tr] of tracks(state.sweep)) {
    if (!seen.has(tr.mode)) { seen.add(tr.mode); sel.add(new Option(tr.mode, tr.mode)); }
  }
  if (!$('modes-speed').value) $('modes-speed').placeholder = (MARKS[unitOf(state.sweep)] || [12])[0] + ' ' + unitOf(state.sweep);
}

// The eigenvector of the chosen mode at the chosen speed (`bikestab modes`), as a phasor
// plot: one arrow per state, its angle the phase, its length the amplitude relative to
// the largest (the states have different units: the table gives each).
async function showModes() {
  const speed = $('modes-speed').value.trim() || $('modes-speed').placeholder;
  let m = model();
  // The reduced expression has no eigenvectors: its bicycles' shapes come from the full model.
  if (!m || m === 'calspan-reduced') m = /^\s*parameterization\s*=/m.test(state.text) ? 'whipple' : 'calspan-full';
  try {
    const r = await api('modes', { ...current(), speed, model: m });
    const want = $('modes-mode').value;
    const shape = r.modes.find((x) => x.mode === want) || r.modes[0];
    if (!shape) throw new Error('no modes at ' + speed);
    if ($('modes-mode').value !== shape.mode) {
      if (![...$('modes-mode').options].some((o) => o.value === shape.mode)) $('modes-mode').add(new Option(shape.mode, shape.mode));
      $('modes-mode').value = shape.mode;
    }
    state.modes = r;
    drawPhasors(shape, r);
  } catch (e) { status('modes: ' + e.message, true); }
}

function drawPhasors(shape, r) {
  const W = 340, H = 340, cx = W / 2, cy = H / 2, R = 105;
  const svg = el('svg', { xmlns: SVGNS, viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': 'Mode shape phasors, ' + shape.mode, 'font-family': 'sans-serif', 'font-size': 11 });
  el('rect', { x: 0, y: 0, width: W, height: H, fill: '#fff' }, svg);
  for (const f of [0.5, 1]) el('circle', { cx, cy, r: R * f, fill: 'none', stroke: '#e3e7eb' }, svg);
  el('line', { x1: cx - R - 8, x2: cx + R + 8, y1: cy, y2: cy, stroke: '#bbb' }, svg);
  el('line', { x1: cx, x2: cx, y1: cy - R - 8, y2: cy + R + 8, stroke: '#bbb' }, svg);
  // Angles (the unit of the normalising state) share one scale; a state of another unit
  // (a rate) is drawn dashed on its own scale, reaching 0.9 of the circle.
  const ref = (shape.components.find((c) => c.state === shape.normalised_to) || shape.components[0]).unit;
  const amax = Math.max(...shape.components.filter((c) => c.unit === ref).map((c) => c.amplitude), 1e-300);
  shape.components.forEach((c, k) => {
    const same = c.unit === ref;
    const a = (same ? c.amplitude / amax : 0.9) * R, th = c.phase_deg * Math.PI / 180;
    const x = cx + a * Math.cos(th), y = cy - a * Math.sin(th);
    const colour = PALETTE[k % PALETTE.length];
    el('line', { x1: cx, y1: cy, x2: x, y2: y, stroke: colour, 'stroke-width': 2.5, 'stroke-dasharray': same ? '' : '6 3', class: 'phasor', 'data-state': c.state }, svg);
    el('circle', { cx: x, cy: y, r: 3.5, fill: colour }, svg);
    const left = x < cx - 1;
    el('text', { x: x + (left ? -6 : 6), y: y + 4 + 12 * (k - 1.5) * (Math.abs(y - cy) < 20 ? 1 : 0), 'text-anchor': left ? 'end' : 'start', fill: colour }, svg).textContent = c.state;
  });
  el('text', { x: 8, y: 16, fill: '#333' }, svg).textContent = shape.mode + ', ' + r.model + ', ' + fmtNum(r.speed_m_per_s) + ' m/s';
  el('text', { x: 8, y: H - 8, fill: '#666' }, svg).textContent = 'λ = ' + fmtNum(shape.eigenvalue.re) + (shape.eigenvalue.im >= 0 ? ' + ' : ' − ') + fmtNum(Math.abs(shape.eigenvalue.im)) + 'i 1/s';
  const box = $('modes');
  box.textContent = '';
  box.appendChild(svg);
  const tb = $('modes-table').tBodies[0];
  tb.textContent = '';
  for (const c of shape.components) {
    const tr = tb.insertRow();
    tr.insertCell().textContent = c.state;
    const a = tr.insertCell(); a.className = 'num'; a.textContent = fmtNum(+c.amplitude.toPrecision(4)) + ' ' + c.unit;
    const p = tr.insertCell(); p.className = 'num'; p.textContent = c.phase_deg.toFixed(1);
  }
  $('modes-note').textContent = 'Normalised to ' + shape.normalised_to + '; arrows in ' + ref + ' to scale; dashed arrows (other units) show phase only, their amplitude is in the table; residual ' + shape.residual.toExponential(1) + '.';
}

// ------------------------------------------------------------------ downloads

function save(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

async function download(what) {
  try {
    const b = withModel(current(), model());
    if (what === 'toml') save(fileName(), new Blob([state.text], { type: 'application/toml' }));
    if (what === 'json') save(state.base + '-indices.json', new Blob([JSON.stringify(await api('indices', b), null, 2) + '\n'], { type: 'application/json' }));
    if (what === 'csv') save(state.base + '-indices.csv', new Blob([await api('indices', { ...b, format: 'csv' })], { type: 'text/csv' }));
    if (what === 'sweep') save(state.base + '-sweep.csv', new Blob([await api('sweep', { ...b, points: 400, format: 'csv' })], { type: 'text/csv' }));
    if (what === 'report') {
      const html = await api('report', withModel({ bicycles: [current(), ...state.pins.map(pinBody)] }, model()));
      save(state.base + '-report.html', new Blob([html], { type: 'text/html' }));
    }
  } catch (e) { status(what + ': ' + e.message, true); }
}

function svgOf(container) {
  const svgs = [...container.querySelectorAll('svg')];
  if (svgs.length === 1) return new XMLSerializer().serializeToString(svgs[0]);
  // Several charts stacked: one document.
  let y = 0, inner = '', w = 0;
  for (const s of svgs) {
    const [, , sw, sh] = s.getAttribute('viewBox').split(' ').map(Number);
    inner += `<g transform="translate(0 ${y})">${s.innerHTML}</g>`;
    y += sh; w = Math.max(w, sw);
  }
  return `<svg xmlns="${SVGNS}" viewBox="0 0 ${w} ${y}" width="${w}" height="${y}" font-family="sans-serif" font-size="11">${inner}</svg>`;
}

function pngOf(svgText, name) {
  const img = new Image();
  const url = URL.createObjectURL(new Blob([svgText], { type: 'image/svg+xml' }));
  img.onload = () => {
    const c = document.createElement('canvas');
    c.width = img.naturalWidth * 2 || 1200; c.height = img.naturalHeight * 2 || 800;
    const g = c.getContext('2d');
    g.fillStyle = '#fff'; g.fillRect(0, 0, c.width, c.height);
    g.drawImage(img, 0, 0, c.width, c.height);
    URL.revokeObjectURL(url);
    c.toBlob((b) => save(name, b), 'image/png');
  };
  img.src = url;
}

async function downloadPlot(kind, fmt) {
  const name = state.base + '-' + kind + '.' + fmt;
  if (kind === 'eig' || kind === 'locus' || kind === 'modes') {
    const text = svgOf($(kind === 'eig' ? 'fig-eig' : kind));
    if (fmt === 'svg') save(name, new Blob([text], { type: 'image/svg+xml' }));
    else pngOf(text, name);
    return;
  }
  const body = state.serverPlots[kind + ':body'];
  if (!body) { status('draw the ' + kind + ' first', true); return; }
  try { save(name, await api('plot', { ...body, format: fmt }, { blob: true })); } catch (e) { status(e.message, true); }
}

// ------------------------------------------------------------------ the URL holds the design

function b64encode(s) {
  const bytes = new TextEncoder().encode(s);
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}
function b64decode(s) {
  const bin = atob(s.replace(/-/g, '+').replace(/_/g, '/'));
  return new TextDecoder().decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}

function saveHash() {
  const p = new URLSearchParams();
  p.set('name', state.base);
  if (model()) p.set('model', model());
  if ($('overlay').value) p.set('overlay', $('overlay').value);
  p.set('design', b64encode(state.text));
  const h = '#' + p.toString();
  if (location.hash !== h) history.replaceState(null, '', h);
  state.hash = h;
}

function loadHash() {
  if (!location.hash || location.hash === state.hash) return false;
  const p = new URLSearchParams(location.hash.slice(1));
  if (!p.get('design')) return false;
  try {
    $('model').value = p.get('model') || '';
    $('overlay').value = p.get('overlay') || '';
    setDesign(p.get('name') || 'bicycle', b64decode(p.get('design')));
    return true;
  } catch (e) { status('the link does not hold a design: ' + e.message, true); return false; }
}

// ------------------------------------------------------------------ start

async function start() {
  const presets = await api('presets', {});
  for (const p of presets.presets) $('preset').add(new Option(p.preset + ' — ' + p.summary, p.preset));
  for (const k of INDEX_KINDS) $('map-index').add(new Option(k, k));
  $('preset').add(new Option('(a file)', ''), 0);
  $('preset').addEventListener('change', () => { if ($('preset').value) openPreset($('preset').value).catch((e) => status(e.message, true)); });
  $('template').addEventListener('change', async () => {
    const t = $('template').value;
    if (!t) return;
    try {
      // The geometry form: a bicycle as built (head angle, fork offset, wheels, bodies, rider).
      const text = t === 'benchmark-geometry'
        ? await api('convert', { bicycle: t, to: 'geometry' })
        : await api('new', { template: t });
      $('preset').value = '';
      setDesign(t, text);
      status('new ' + t + ' bicycle (geometry form)');
    } catch (e) { status(e.message, true); }
    $('template').value = '';
  });
  $('file').addEventListener('change', () => { const f = $('file').files[0]; if (f) readFile(f); $('file').value = ''; });
  $('model').addEventListener('change', update);
  $('overlay').addEventListener('change', update);
  $('units').addEventListener('change', async () => {
    try { setDesign(state.base, await api('show', { ...current(), format: 'toml', units: $('units').value })); } catch (e) { status(e.message, true); }
  });
  $('pin').addEventListener('click', pin);
  for (const w of ['toml', 'json', 'csv', 'sweep', 'report']) $('dl-' + w).addEventListener('click', () => download(w));
  for (const span of document.querySelectorAll('.dl')) {
    for (const fmt of ['svg', 'png']) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = fmt.toUpperCase();
      b.setAttribute('aria-label', 'Download the ' + span.dataset.plot + ' plot as ' + fmt.toUpperCase());
      b.addEventListener('click', () => downloadPlot(span.dataset.plot, fmt));
      span.appendChild(b);
    }
  }
  $('rule-go').addEventListener('click', () => serverPlot('design-chart', 'rule', (r) => { $('rule-messages').textContent = (r.messages || []).join('\n'); }));
  $('resp-go').addEventListener('click', () => serverPlot('response', 'response'));
  $('bode-go').addEventListener('click', () => serverPlot('bode', 'bode'));
  $('map-go').addEventListener('click', startMap);
  $('map-cancel').addEventListener('click', cancelMap);
  $('modes-go').addEventListener('click', showModes);
  $('check-go').addEventListener('click', showCheck);
  $('improve-go').addEventListener('click', showImprove);
  $('tornado-go').addEventListener('click', () => serverPlot('sensitivity', 'tornado'));
  // Drag and drop anywhere.
  let depth = 0;
  document.addEventListener('dragenter', (e) => { e.preventDefault(); depth++; $('drop').hidden = false; });
  document.addEventListener('dragleave', () => { if (--depth <= 0) { depth = 0; $('drop').hidden = true; } });
  document.addEventListener('dragover', (e) => e.preventDefault());
  document.addEventListener('drop', (e) => {
    e.preventDefault(); depth = 0; $('drop').hidden = true;
    const f = e.dataTransfer.files[0];
    if (f) readFile(f);
  });
  window.addEventListener('hashchange', loadHash);
  if (loadHash()) return;
  const init = await api('initial', undefined, { method: 'GET' });
  const [first, ...rest] = init.bicycles;
  const formatOf = (name) => /\.txt$/i.test(name) ? 'bicycleparameters' : /\.ya?ml$/i.test(name) ? 'yaml' : /\.m$/i.test(name) ? 'jbike6' : null;
  const asDesign = async (b) => {
    if (b.text === null || b.text === undefined) return { name: b.name, text: await api('show', { bicycle: b.name, format: 'toml' }) };
    const f = formatOf(b.name);
    return f ? { name: b.name, text: await api('convert', { bicycle_text: b.text, bicycle_format: f, bicycle_name: b.name, to: 'benchmark' }) } : b;
  };
  for (const b of rest) {
    const d = await asDesign(b);
    const base = d.name.replace(/\.(toml|txt|ya?ml|m)$/i, '');
    state.pins.push({ name: base, base, text: d.text });
  }
  renderPins();
  if (first.text === null || first.text === undefined) {
    $('preset').value = first.name;
    await openPreset(first.name);
  } else {
    await openFile(first.name, first.text);
  }
}

start().catch((e) => status('cannot start: ' + e.message, true));
