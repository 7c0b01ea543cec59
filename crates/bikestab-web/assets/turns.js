// bikestab workbench: the Turns panel. The steady turns of the nonlinear Whipple bicycle
// (`POST /api/turns`, what `bikestab turns … --format json` prints): the region of stable
// turns over speed × lean (weave and capsize boundaries, their tips, the largest stable
// lean and lateral acceleration, every part of the region) and the steer torque against
// lateral acceleration at several speeds. Every number shown is the server's; this script
// only asks and draws. It builds its own section, appends it after the page's last panel,
// and follows the page through what app.js exposes (`window.workbench`: the bicycle's text,
// its name, the sweep's speed unit) and the events of its parameter sliders: no edit of
// app.js. Open, it recomputes (debounced) whenever the bicycle or a parameter changes.
'use strict';

(() => {
  const SVGNS = 'http://www.w3.org/2000/svg';
  const SPEED_PER_MS = { 'mph': 1 / 0.44704, 'km/h': 3.6, 'm/s': 1, 'ft/s': 1 / 0.3048 };
  // The torque map's speeds in each unit (at most 8: the server's bound).
  const TORQUE_SPEEDS = {
    'm/s': [2, 4, 6, 8, 10, 12], 'mph': [5, 10, 15, 20, 25, 30], 'km/h': [10, 15, 20, 30, 40, 45],
    'ft/s': [10, 15, 20, 30, 40],
  };
  const KIND_COLOUR = { weave: '#E69F00', capsize: '#0072B2' };
  const CURVE_COLOURS = ['#0072B2', '#56B4E9', '#009E73', '#E69F00', '#D55E00', '#CC79A7', '#000000', '#999999'];
  const END_TEXT = {
    'meets-other': 'meets the other boundary (a tip)',
    'upright': 'returns to upright',
    'closed': 'closes on itself',
    'stops-bounding': 'stops bounding stable turns (another Hurwitz condition fails there)',
    'lean-limit': 'leaves the lean range traced',
    'speed-limit': 'leaves the speed range traced',
    'no-turn': 'the turns stop existing',
    'point-limit': 'the point bound was reached',
  };
  const DEBOUNCE_MS = 350;
  const DEG = 180 / Math.PI;

  // The panel's state, for tests and the curious.
  const T = {
    open: false,
    state: 'idle', // idle | computing | done | error
    body: null, // the last request sent
    key: null, // its JSON: what was asked last
    result: null, // the last answer
    unit: 'm/s',
    g: 9.81,
    drawn: null, // what the drawing shows (in the page's units)
    error: null,
    computed: 0, // answers drawn so far
    pending: null,
    timer: 0,
    speedsEdited: false,
  };
  window.bikestabTurns = T;

  const $ = (id) => document.getElementById(id);
  const wb = () => window.workbench || {};

  function hel(name, attrs, parent, text) {
    const e = document.createElement(name);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  function sel(name, attrs, parent, text) {
    const e = document.createElementNS(SVGNS, name);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  const fmt = (x, d) => (x === null || x === undefined || !Number.isFinite(x) ? '—' : (Math.abs(x) < 0.5 * Math.pow(10, -d) ? 0 : x).toFixed(d));

  // ---------------------------------------------------------------- the section

  function build() {
    const link = hel('link', { rel: 'stylesheet', href: '/turns.css' });
    document.head.appendChild(link);
    const s = hel('section', { id: 'turns-section', 'aria-labelledby': 'turns-h', 'data-state': 'idle' });
    const h = hel('h2', { id: 'turns-h' }, s, 'Turns ');
    hel('small', {}, h, 'steady turns of the nonlinear Whipple bicycle: where they are stable, and the steer torque that holds them');
    const bar = hel('div', { class: 'bar' }, s);
    const toggle = hel('button', { id: 'turns-toggle', type: 'button', 'aria-expanded': 'false', 'aria-controls': 'turns-body' }, bar, 'Show the turns');
    hel('span', { id: 'turns-status', role: 'status', 'aria-live': 'polite' }, bar);
    const body = hel('div', { id: 'turns-body', hidden: '' }, s);
    hel('p', { id: 'turns-caption', class: 'turns-caption' }, body);
    const inputs = hel('div', { class: 'bar', id: 'turns-inputs' }, body);
    const field = () => hel('span', { class: 'turns-field' }, inputs);
    let fl = field();
    hel('label', { for: 'turns-mode' }, fl, 'Stability');
    const mode = hel('select', { id: 'turns-mode', 'data-key': 'turns-mode' }, fl);
    mode.add(new Option('free rolling', 'free'));
    mode.add(new Option('rear wheel rate held', 'held'));
    fl = field();
    hel('label', { for: 'turns-to' }, fl, 'Speeds up to');
    hel('input', { id: 'turns-to', 'data-key': 'turns-to', type: 'number', step: 'any', min: '0', placeholder: '15' }, fl);
    hel('span', { id: 'turns-to-unit', class: 'unit' }, fl, 'm/s');
    fl = field();
    hel('label', { for: 'turns-max-lean' }, fl, 'Lean up to');
    hel('input', { id: 'turns-max-lean', 'data-key': 'turns-max-lean', type: 'number', step: 'any', min: '1', max: '89', value: '70' }, fl);
    hel('span', { class: 'unit' }, fl, 'deg');
    fl = field();
    hel('label', { for: 'turns-view' }, fl, 'View');
    const view = hel('select', { id: 'turns-view', 'data-key': 'turns-view' }, fl);
    view.add(new Option('the whole region', 'all'));
    view.add(new Option('near upright', 'upright'));
    fl = field();
    hel('label', { for: 'turns-speeds' }, fl, 'Torque at');
    hel('input', { id: 'turns-speeds', 'data-key': 'turns-speeds', size: '14', value: TORQUE_SPEEDS['m/s'].join(', ') }, fl);
    hel('span', { id: 'turns-speeds-unit', class: 'unit' }, fl, 'm/s');
    fl = field();
    hel('label', { for: 'turns-max-acc' }, fl, 'up to');
    hel('input', { id: 'turns-max-acc', 'data-key': 'turns-max-acc', type: 'number', step: 'any', min: '0.01', max: '5', value: '0.5' }, fl);
    hel('span', { class: 'unit' }, fl, 'g');
    hel('p', { id: 'turns-error', class: 'turns-error', role: 'alert', hidden: '' }, body);
    const plots = hel('div', { class: 'turns-plots', id: 'turns-plots', hidden: '' }, body);
    const f1 = hel('figure', { class: 'plot turns-plot', id: 'turns-fig-region' }, plots);
    hel('figcaption', {}, f1, 'Region of stable turns (right turns; left ones mirror them)');
    hel('div', { id: 'turns-region', class: 'chart' }, f1);
    const f2 = hel('figure', { class: 'plot turns-plot', id: 'turns-fig-torque' }, plots);
    hel('figcaption', {}, f2, 'Steer torque against lateral acceleration');
    hel('div', { id: 'turns-torque', class: 'chart' }, f2);
    const tables = hel('div', { class: 'turns-tables', id: 'turns-tables', hidden: '' }, body);
    hel('table', { id: 'turns-points' }, tables);
    hel('table', { id: 'turns-handling' }, tables);
    hel('ul', { id: 'turns-boundaries', class: 'hint' }, body);
    hel('p', { id: 'turns-notes', class: 'hint' }, body);

    // After the page's last panel.
    const results = $('results') || document.querySelector('main') || document.body;
    results.appendChild(s);

    toggle.addEventListener('click', () => setOpen(!T.open));
    for (const id of ['turns-mode', 'turns-to', 'turns-max-lean', 'turns-max-acc']) $(id).addEventListener('change', () => schedule(0));
    $('turns-speeds').addEventListener('change', () => { T.speedsEdited = true; schedule(0); });
    // The view is the drawing's alone: redrawn, not recomputed.
    $('turns-view').addEventListener('change', () => { if (T.result && T.drawn) draw(T.result); });
  }

  function setOpen(open) {
    T.open = open;
    $('turns-body').hidden = !open;
    $('turns-toggle').setAttribute('aria-expanded', String(open));
    $('turns-toggle').textContent = open ? 'Hide the turns' : 'Show the turns';
    if (open) schedule(0);
    else cancel();
  }

  // ---------------------------------------------------------------- following the page

  function pageUnit() {
    const s = wb().sweep;
    const u = s && s.speed_unit;
    return SPEED_PER_MS[u] ? u : 'm/s';
  }

  // The page's speed unit changed: the boxes in speeds keep their speeds.
  function followUnit() {
    const u = pageUnit();
    if (u === T.unit) return;
    const k = SPEED_PER_MS[u] / SPEED_PER_MS[T.unit];
    const to = $('turns-to');
    if (to.value.trim() && Number.isFinite(parseFloat(to.value))) to.value = String(+(parseFloat(to.value) * k).toFixed(2));
    const sp = $('turns-speeds');
    if (!T.speedsEdited) sp.value = TORQUE_SPEEDS[u].join(', ');
    else sp.value = sp.value.split(',').map((x) => parseFloat(x)).filter(Number.isFinite).map((x) => String(+(x * k).toFixed(2))).join(', ');
    to.placeholder = String(+(15 * SPEED_PER_MS[u]).toFixed(1));
    $('turns-to-unit').textContent = u;
    $('turns-speeds-unit').textContent = u;
    T.unit = u;
  }

  // The request for the page's bicycle and the panel's options, or a message saying what
  // is wrong with an option.
  function request() {
    followUnit();
    const w = wb();
    const u = T.unit;
    const body = { bicycle_toml: w.text || '', bicycle_name: (w.base || 'bicycle') + '.toml' };
    if ($('turns-mode').value === 'held') body['hold-speed'] = true;
    const to = $('turns-to').value.trim();
    if (to) {
      const v = parseFloat(to);
      if (!(v > 0)) return { error: 'Speeds up to: give a speed above 0 (' + u + ')' };
      body.to = v + ' ' + u;
    }
    const lean = parseFloat($('turns-max-lean').value);
    if (!(lean > 0 && lean < 90)) return { error: 'Lean up to: give an angle between 0 and 90 deg' };
    body['max-lean'] = lean + ' deg';
    const speeds = $('turns-speeds').value.split(',').map((x) => x.trim()).filter(Boolean);
    if (!speeds.length) return { error: 'Torque at: give 1 to 8 speeds (' + u + '), comma-separated' };
    const bad = speeds.find((x) => !(parseFloat(x) > 0) || !/^[0-9.eE+-]+$/.test(x));
    if (bad !== undefined) return { error: 'Torque at: "' + bad + '" is not a speed above 0 (' + u + ')' };
    body['torque-speeds'] = speeds.map((x) => parseFloat(x) + ' ' + u);
    const acc = parseFloat($('turns-max-acc').value);
    if (!(acc > 0)) return { error: 'up to: give a lateral acceleration above 0 (g)' };
    // In g of the bicycle (the server's default is 0.5 of it).
    if (acc !== 0.5) body['max-lateral-acceleration'] = +(acc * gOf(w.text || '')).toPrecision(10) + ' m/s^2';
    return { body };
  }

  // The bicycle's g (m/s²): its file's `g` key when given in m/s², else the last answer's.
  function gOf(text) {
    const m = text.match(/^\s*g\s*=\s*"\s*([0-9.]+(?:[eE][-+]?\d+)?)\s*m\/s\^2\s*"/m);
    const g = m ? parseFloat(m[1]) : NaN;
    return g > 0 ? g : T.g;
  }

  // Something of the page may have changed: recompute if what would be asked differs.
  function check() {
    if (!T.open || !wb().text) return;
    const r = request();
    const key = r.body ? JSON.stringify(r.body) : 'error:' + r.error;
    if (key !== T.key) schedule(DEBOUNCE_MS);
  }

  function schedule(ms) {
    clearTimeout(T.timer);
    T.timer = setTimeout(compute, ms);
  }

  function cancel() {
    clearTimeout(T.timer);
    if (T.pending) { T.pending.abort(); T.pending = null; }
    T.key = null;
    if (T.state === 'computing') setState(T.result ? 'done' : 'idle');
    status('');
  }

  function setState(s) {
    T.state = s;
    $('turns-section').dataset.state = s;
  }

  function status(msg) { $('turns-status').textContent = msg; }

  function showError(msg) {
    T.error = msg;
    const p = $('turns-error');
    p.textContent = msg;
    p.hidden = !msg;
  }

  async function compute() {
    if (!T.open) return;
    const w = wb();
    if (!w.text) { schedule(300); return; } // the page has not opened a bicycle yet
    const r = request();
    if (T.pending) { T.pending.abort(); T.pending = null; }
    if (r.error) {
      T.key = 'error:' + r.error;
      T.body = null;
      clearDrawing();
      showError(r.error);
      setState('error');
      status('');
      return;
    }
    const key = JSON.stringify(r.body);
    T.key = key;
    T.body = r.body;
    const ctl = new AbortController();
    T.pending = ctl;
    setState('computing');
    status('computing the turns…');
    $('turns-section').classList.add('stale');
    try {
      const resp = await fetch('/api/turns', {
        method: 'POST', headers: { 'content-type': 'application/json' }, body: key, signal: ctl.signal,
      });
      if (resp.status === 429) {
        // The server's heavy queue is full: ask again shortly.
        if (T.pending === ctl) { T.pending = null; status('the server is busy: asking again…'); schedule(2000); }
        return;
      }
      let data;
      try { data = await resp.json(); } catch (_) { data = { error: resp.statusText || 'no answer' }; }
      if (ctl.signal.aborted || T.pending !== ctl) return;
      T.pending = null;
      if (!resp.ok) throw new Error(data.error || resp.statusText);
      T.result = data;
      T.g = (data.handling && data.handling.g_m_per_s2) || 9.81;
      showError('');
      draw(data);
      setState('done');
      status('');
      T.computed += 1;
      $('turns-section').dataset.computed = String(T.computed);
    } catch (e) {
      if (e.name === 'AbortError' || T.pending !== null && T.pending !== ctl) return;
      T.pending = null;
      T.result = null;
      clearDrawing();
      showError(e.message);
      setState('error');
      status('');
      T.computed += 1;
      $('turns-section').dataset.computed = String(T.computed);
    } finally {
      if (T.pending === null) $('turns-section').classList.remove('stale');
    }
  }

  // ---------------------------------------------------------------- drawing

  function clearDrawing() {
    T.drawn = null;
    for (const id of ['turns-region', 'turns-torque', 'turns-points', 'turns-handling', 'turns-boundaries', 'turns-notes']) $(id).textContent = '';
    $('turns-caption').textContent = '';
    $('turns-plots').hidden = true;
    $('turns-tables').hidden = true;
    const s = $('turns-section');
    for (const k of ['weaveSpeed', 'capsizeSpeed', 'tipSpeed', 'tipLean', 'model', 'bicycle']) delete s.dataset[k];
  }

  function ticks(lo, hi, n) {
    const span = hi - lo;
    const step0 = span / Math.max(n, 1);
    const mag = Math.pow(10, Math.floor(Math.log10(step0)));
    const step = [1, 2, 2.5, 5, 10].map((f) => f * mag).find((s) => s >= step0) || 10 * mag;
    const out = [];
    for (let t = Math.ceil(lo / step - 1e-9) * step, k = 0; t <= hi + 1e-9 * span && k < 60; t += step, k++) out.push(Math.abs(t) < 1e-12 * span ? 0 : t);
    return out;
  }

  // A chart: polygons [{points, fill}], series [{points, colour, dash, name, cls}], marks
  // [{x, y, colour, label, shape}], a legend under the axes.
  function chart(o) {
    const W = 500, H = o.height || 340;
    const m = { l: 54, r: 14, t: 12, b: 40 };
    const svg = sel('svg', { xmlns: SVGNS, viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': o.title, 'font-family': 'sans-serif', 'font-size': 12 });
    const bg = sel('rect', { x: 0, y: 0, width: W, height: H, fill: '#fff' }, svg);
    const [x0, x1] = o.xr, [y0, y1] = o.yr;
    const X = (x) => m.l + (x - x0) / (x1 - x0) * (W - m.l - m.r);
    const Y = (y) => H - m.b - (y - y0) / (y1 - y0) * (H - m.t - m.b);
    const clipId = 'tc' + Math.random().toString(36).slice(2);
    const cp = sel('clipPath', { id: clipId }, sel('defs', {}, svg));
    sel('rect', { x: m.l, y: m.t, width: W - m.l - m.r, height: H - m.t - m.b }, cp);
    const plot = sel('g', { 'clip-path': `url(#${clipId})` });
    for (const p of o.polygons || []) {
      if (p.points.length < 3) continue;
      const d = p.points.map((q, i) => (i ? 'L' : 'M') + X(q[0]).toFixed(1) + ' ' + Y(q[1]).toFixed(1)).join('') + 'Z';
      sel('path', { d, fill: p.fill, stroke: 'none', class: p.cls || '' }, plot);
    }
    const g = sel('g', { stroke: '#e3e7eb' }, svg);
    for (const t of ticks(x0, x1, 8)) {
      sel('line', { x1: X(t), x2: X(t), y1: m.t, y2: H - m.b }, g);
      sel('text', { x: X(t), y: H - m.b + 15, 'text-anchor': 'middle', fill: '#333', stroke: 'none' }, svg, String(+t.toPrecision(6)));
    }
    for (const t of ticks(y0, y1, 6)) {
      sel('line', { x1: m.l, x2: W - m.r, y1: Y(t), y2: Y(t), stroke: t === 0 ? '#888' : '#e3e7eb' }, g);
      sel('text', { x: m.l - 5, y: Y(t) + 4, 'text-anchor': 'end', fill: '#333' }, svg, String(+t.toPrecision(6)));
    }
    svg.appendChild(plot);
    sel('rect', { x: m.l, y: m.t, width: W - m.l - m.r, height: H - m.t - m.b, fill: 'none', stroke: '#999' }, svg);
    sel('text', { x: (m.l + W - m.r) / 2, y: H - 7, 'text-anchor': 'middle', fill: '#333' }, svg, o.xlabel);
    const yc = (m.t + H - m.b) / 2;
    sel('text', { x: 14, y: yc, 'text-anchor': 'middle', transform: `rotate(-90 14 ${yc})`, fill: '#333' }, svg, o.ylabel);
    for (const s of o.series) {
      let d = '';
      s.points.forEach((p, i) => { d += (i ? 'L' : 'M') + X(p[0]).toFixed(1) + ' ' + Y(p[1]).toFixed(1); });
      if (d) sel('path', { d, fill: 'none', stroke: s.colour, 'stroke-width': s.width || 2, 'stroke-dasharray': s.dash || '', 'stroke-linejoin': 'round', class: s.cls || 'series', 'data-name': s.name }, plot);
    }
    // Marks on top, labels kept inside the axes.
    const labels = sel('g', {}, svg);
    for (const mk of o.marks || []) {
      const cx = X(mk.x), cy = Y(mk.y);
      if (mk.shape === 'diamond') sel('path', { d: `M${cx} ${cy - 5}L${cx + 5} ${cy}L${cx} ${cy + 5}L${cx - 5} ${cy}Z`, fill: mk.colour, stroke: '#fff', 'stroke-width': 1, class: 'mark' }, plot);
      else sel('circle', { cx, cy, r: mk.r || 4, fill: mk.fill || '#fff', stroke: mk.colour, 'stroke-width': 1.8, class: 'mark' }, plot);
      if (!mk.label) continue;
      let right = cx > (m.l + W - m.r) / 2 + 60;
      let dy = mk.dy === undefined ? -8 : mk.dy;
      // A label that fits to the left of its mark goes there when asked (the tip: the
      // boundaries leave it to the right).
      if (mk.left && cx - 12 - 6.4 * mk.label.length > m.l) { right = true; dy = 4; }
      const t = sel('text', { x: cx + (right ? -8 : 8), y: Math.max(m.t + 12, Math.min(H - m.b - 4, cy + dy)), 'text-anchor': right ? 'end' : 'start', fill: '#1d232a', class: 'mark-label', 'paint-order': 'stroke', stroke: '#fff', 'stroke-width': 4, 'stroke-linejoin': 'round' }, labels, mk.label);
      t.setAttribute('data-mark', mk.id || '');
    }
    const lg = sel('g', { class: 'legend' }, svg);
    let lx = m.l, ly = H + 14;
    for (const n of o.legend || []) {
      const w = 34 + 6.6 * n.name.length;
      if (lx + w > W - m.r) { lx = m.l; ly += 17; }
      if (n.fill) sel('rect', { x: lx, y: ly - 10, width: 20, height: 10, fill: n.fill, stroke: n.colour || 'none' }, lg);
      else sel('line', { x1: lx, x2: lx + 20, y1: ly - 4, y2: ly - 4, stroke: n.colour, 'stroke-width': 2.2, 'stroke-dasharray': n.dash || '' }, lg);
      sel('text', { x: lx + 25, y: ly, fill: '#333' }, lg, n.name);
      lx += w;
    }
    const total = (o.legend || []).length ? ly + 9 : H;
    svg.setAttribute('viewBox', `0 0 ${W} ${total}`);
    bg.setAttribute('height', total);
    return svg;
  }

  // The boundaries leaving the speed axis (the part of the region with upright running).
  function uprightBoundary(r, kind) {
    return r.boundaries.find((b) => b.kind === kind && b.points.length && b.points[0].lean_rad === 0) || null;
  }

  function draw(r) {
    const u = T.unit, f = SPEED_PER_MS[u], g = T.g;
    const V = (p) => p.speed_m_per_s * f;
    const L = (p) => p.lean_rad * DEG;
    const A = (p) => p.lateral_acceleration_m_per_s2 / g;
    const sp = (v) => fmt(v * f, 2) + ' ' + u;
    const sec = $('turns-section');
    // Model and bicycle, named.
    const modeText = r.speed_mode === 'rear-wheel-rate-held' ? 'rear wheel rate held' : 'free rolling';
    const cap = $('turns-caption');
    cap.textContent = '';
    hel('span', { class: 'turns-label' }, cap, 'Model ');
    hel('strong', { id: 'turns-model' }, cap, 'nonlinear Whipple (' + r.model + ')');
    cap.appendChild(document.createTextNode(', stability ' + modeText + ' · '));
    hel('span', { class: 'turns-label' }, cap, 'Bicycle ');
    hel('strong', { id: 'turns-bicycle' }, cap, r.bicycle);
    cap.appendChild(document.createTextNode(' · speeds in ' + u + ', lean and steer in degrees, lateral acceleration in g (' + fmt(g, 3) + ' m/s²)'));
    sec.dataset.model = r.model;
    $('turns-plots').hidden = false;
    $('turns-tables').hidden = false;
    sec.dataset.bicycle = r.bicycle;

    // The region over speed × lean.
    const bw = uprightBoundary(r, 'weave'), bc = uprightBoundary(r, 'capsize');
    const xr = [r.speeds_traced_m_per_s[0] * f, r.speeds_traced_m_per_s[1] * f];
    const leanTop = r.max_lean_traced_rad * DEG;
    const polygons = [], series = [], marks = [];
    const same = (a, b) => a && b && a.speed_m_per_s === b.speed_m_per_s && a.lean_rad === b.lean_rad;
    if (bw && bc) {
      // Stable between the weave and capsize speeds upright, up to where the two meet (or
      // the lean range's top).
      const wp = bw.points.map((p) => [V(p), L(p)]), cp = bc.points.map((p) => [V(p), L(p)]);
      const closes = bw.end === 'meets-other' && bc.end === 'meets-other';
      const atTop = bw.end === 'lean-limit' && bc.end === 'lean-limit';
      if (closes || atTop) polygons.push({ points: wp.concat(cp.reverse()), fill: 'rgba(0,158,115,0.16)', cls: 'turns-stable' });
    }
    // Another part of the region closed by a tip: a weave and a capsize boundary not from
    // upright that meet there, their free ends on the traced range's edges (the lean or the
    // speed limit), enclose stable turns as the upright part's two do; shaded alike.
    const vTop = xr[1];
    const close = (p, t) => Math.abs(V(p) - V(t)) < 0.01 * vTop && Math.abs(L(p) - L(t)) < 0.01 * leanTop;
    const onEdge = (q) => Math.abs(q[0] - vTop) < 0.01 * vTop ? 'right' : Math.abs(q[1] - leanTop) < 0.01 * leanTop ? 'top' : null;
    const others = r.boundaries.filter((b) => b !== bw && b !== bc && b.points.length > 1);
    // Each tip once (one may be listed by each of its two boundaries).
    const tips = [];
    for (const t of r.tips || []) if (!tips.some((u) => close(u, t))) tips.push(t);
    const used = new Set();
    for (const t of r.tips || []) {
      if (same(t, r.tip)) continue;
      const at = (b) => (close(b.points[0], t) ? 'first' : close(b.points[b.points.length - 1], t) ? 'last' : null);
      const w = others.find((b) => b.kind === 'weave' && at(b)), c = others.find((b) => b.kind === 'capsize' && at(b));
      if (!w || !c || used.has(w) || used.has(c)) continue; // (a tip may be listed once per boundary)
      const toTip = (b) => (at(b) === 'last' ? b.points : [...b.points].reverse()).map((p) => [V(p), L(p)]);
      const wp = toTip(w), cp = toTip(c).reverse(); // free end -> tip, tip -> free end
      const a = cp[cp.length - 1], z = wp[0], ea = onEdge(a), ez = onEdge(z);
      if (!ea || !ez) continue;
      const pts = wp.concat(cp);
      if (ea !== ez) pts.push([vTop, leanTop]); // around the corner
      polygons.push({ points: pts, fill: 'rgba(0,158,115,0.16)', cls: 'turns-stable other' });
      used.add(w); used.add(c);
    }
    const drawnBoundaries = [];
    r.boundaries.forEach((b, i) => {
      const upright = b === bw || b === bc;
      const pts = b.points.map((p) => [V(p), L(p)]);
      series.push({ points: pts, colour: KIND_COLOUR[b.kind] || '#333', dash: upright ? '' : '6 3', name: b.kind, cls: 'turns-boundary ' + b.kind + (upright ? ' upright' : ' other') });
      drawnBoundaries.push({ index: i, kind: b.kind, part: upright ? 'upright' : 'other', end: b.end, points: pts.length, first: pts[0], last: pts[pts.length - 1] });
    });
    if (bw) marks.push({ x: V(bw.points[0]), y: 0, colour: KIND_COLOUR.weave, label: fmt(V(bw.points[0]), 2), dy: -8, id: 'weave' });
    if (bc) marks.push({ x: V(bc.points[0]), y: 0, colour: KIND_COLOUR.capsize, label: fmt(V(bc.points[0]), 2), dy: -8, id: 'capsize' });
    for (const tp of tips) {
      const main = same(tp, r.tip);
      marks.push({ x: V(tp), y: L(tp), colour: '#1d232a', fill: main ? '#1d232a' : '#fff', r: 4.5, label: 'tip ' + fmt(V(tp), 2) + ' ' + u + ', ' + fmt(L(tp), 1) + '°', dy: -14, left: true, id: main ? 'tip' : 'tip-other' });
    }
    if (r.tip && !tips.some((t) => same(t, r.tip))) {
      marks.push({ x: V(r.tip), y: L(r.tip), colour: '#1d232a', fill: '#1d232a', r: 4.5, label: 'tip ' + fmt(V(r.tip), 2) + ' ' + u + ', ' + fmt(L(r.tip), 1) + '°', dy: -14, left: true, id: 'tip' });
    }
    const ml = r.max_stable_lean, ma = r.max_stable_lateral_acceleration;
    if (ml) marks.push({ x: V(ml), y: L(ml), colour: '#CC79A7', shape: 'diamond', label: 'largest stable lean ' + fmt(L(ml), 1) + '° (' + fmt(A(ml), 2) + ' g)', dy: 16, id: 'max-lean' });
    if (ma && !same(ma, ml)) marks.push({ x: V(ma), y: L(ma), colour: '#D55E00', shape: 'diamond', label: 'largest stable ' + fmt(A(ma), 2) + ' g', dy: 16, id: 'max-acc' });
    // The largest stable lean and lateral acceleration of the part with upright running
    // (labelled near upright; the whole region's view has no room beside the tip).
    const uml = r.upright_part_max_stable_lean, ua = r.upright_part_max_stable_lateral_acceleration;
    const zoomed = $('turns-view').value === 'upright';
    if (uml && !same(uml, ml)) marks.push({ x: V(uml), y: L(uml), colour: '#CC79A7', shape: 'diamond', label: zoomed ? 'largest lean ' + fmt(L(uml), 1) + '°' : '', dy: -10, id: 'upright-max-lean' });
    if (ua && !same(ua, uml) && !same(ua, ma)) marks.push({ x: V(ua), y: L(ua), colour: '#D55E00', shape: 'diamond', label: zoomed ? 'largest ' + fmt(A(ua), 2) + ' g' : '', dy: 16, id: 'upright-max-acc' });
    const legend = [
      { name: 'weave boundary', colour: KIND_COLOUR.weave },
      { name: 'capsize boundary', colour: KIND_COLOUR.capsize },
      { name: polygons.length > 1 ? 'stable (closed parts)' : 'stable, from upright', fill: 'rgba(0,158,115,0.16)' },
    ];
    if (drawnBoundaries.some((b) => b.part === 'other')) legend.push({ name: 'other parts of the region (dashed)', colour: '#5b6570', dash: '6 3' });
    const region = $('turns-region');
    region.textContent = '';
    // The whole traced range, or the part around upright running (to the upright
    // boundaries' largest speed and lean, with a margin).
    let vr = [0, xr[1]], lr = [0, Math.ceil((leanTop + 3) / 10) * 10];
    if ($('turns-view').value === 'upright' && (bw || bc)) {
      const near = [bw, bc].filter(Boolean).flatMap((b) => b.points);
      const vmax = Math.max(...near.map(V)), lmax = Math.max(...near.map(L), 1);
      vr = [0, Math.min(xr[1], vmax * 1.25)];
      lr = [0, Math.min(lr[1], lmax * 1.35)];
    }
    region.appendChild(chart({ title: 'Region of stable turns over speed and lean, ' + r.bicycle, xr: vr, yr: lr,
      polygons, series, marks, legend, xlabel: 'speed (' + u + ')', ylabel: 'lean φ (deg)' }));

    // The torque map: one curve per speed.
    const tseries = [], tmarks = [], tlegend = [];
    let ymin = 0, ymax = 0, amax = 0;
    const curves = (r.handling && r.handling.curves) || [];
    curves.forEach((c, k) => {
      const colour = CURVE_COLOURS[k % CURVE_COLOURS.length];
      const pts = c.lateral_acceleration_m_per_s2.map((a, j) => [a / g, c.steer_torque_n_m[j]]);
      for (const p of pts) { ymin = Math.min(ymin, p[1]); ymax = Math.max(ymax, p[1]); amax = Math.max(amax, p[0]); }
      const name = fmt(c.speed_m_per_s * f, 3).replace(/\.?0+$/, '') + ' ' + u;
      tseries.push({ points: pts, colour, name, cls: 'turns-torque-curve' });
      tlegend.push({ name, colour });
      for (const a of c.sign_changes_m_per_s2 || []) tmarks.push({ x: a / g, y: 0, colour, r: 3.5 });
    });
    const pad = Math.max((ymax - ymin) * 0.08, 0.05);
    const torque = $('turns-torque');
    torque.textContent = '';
    torque.appendChild(chart({ title: 'Steer torque against lateral acceleration, ' + r.bicycle, xr: [0, amax > 0 ? amax : 0.5], yr: [ymin - pad, ymax + pad],
      series: tseries, marks: tmarks, legend: tlegend, xlabel: 'lateral acceleration (g)', ylabel: 'steer torque (N·m), + steers right' }));

    // The points of the region, and the torque's measures.
    const pt = $('turns-points');
    pt.textContent = '';
    pt.createCaption().textContent = 'The region of stable turns';
    const head = pt.createTHead().insertRow();
    for (const h of ['point', 'speed (' + u + ')', 'lean (deg)', 'lateral acc. (g)', 'steer (deg)', 'steer torque (N·m)']) hel('th', {}, head, h);
    const tb = pt.createTBody();
    const row = (name, p, id) => {
      const tr = tb.insertRow();
      if (id) tr.dataset.point = id;
      tr.insertCell().textContent = name;
      for (const [v, d] of [[V(p), 3], [L(p), 2], [A(p), 3], [p.steer_rad * DEG, 2], [p.steer_torque_n_m, 3]]) {
        const td = tr.insertCell();
        td.className = 'num';
        td.textContent = fmt(v, d);
      }
    };
    if (bw) row('upright weave speed', bw.points[0], 'weave');
    if (bc) row('upright capsize speed', bc.points[0], 'capsize');
    if (r.tip) row('tip (weave meets capsize)', r.tip, 'tip');
    for (const tp of tips) if (!same(tp, r.tip)) row('tip of another part', tp, 'tip-other');
    if (uml) row('largest stable lean from upright', uml, 'upright-max-lean');
    if (ua) row('largest stable lateral acc. from upright', ua, 'upright-max-acc');
    if (ml) row('largest stable lean', ml, 'max-lean');
    if (ma) row('largest stable lateral acc.', ma, 'max-acc');
    const ht = $('turns-handling');
    ht.textContent = '';
    ht.createCaption().textContent = 'Steer torque per lateral acceleration';
    const hh = ht.createTHead().insertRow();
    for (const h of ['speed (' + u + ')', 'near upright (N·m/g)', 'linear model (N·m/g)', 'torque changes sign at (g)']) hel('th', {}, hh, h);
    const hb = ht.createTBody();
    for (const c of curves) {
      const tr = hb.insertRow();
      const cells = [fmt(c.speed_m_per_s * f, 2), fmt(c.slope_n_m_per_g, 3), fmt(c.linear_slope_n_m_per_g, 3),
        c.sign_changes_m_per_s2.length ? c.sign_changes_m_per_s2.map((a) => fmt(a / g, 3)).join(', ') : 'no change'];
      cells.forEach((t, j) => { const td = tr.insertCell(); td.textContent = t; if (j < 3) td.className = 'num'; });
      if (c.stopped) { const td = tr.insertCell(); td.textContent = 'stopped: ' + c.stopped; }
    }
    // Every boundary, in words.
    const ul = $('turns-boundaries');
    ul.textContent = '';
    drawnBoundaries.forEach((b) => {
      const li = hel('li', {}, ul);
      const [a, z] = [b.first, b.last];
      li.textContent = b.kind + ' boundary' + (b.part === 'upright' ? ' from the upright ' + b.kind + ' speed' : ' of another part') + ': ' +
        b.points + ' points from ' + fmt(a[0], 2) + ' ' + u + ', ' + fmt(a[1], 1) + '° to ' + fmt(z[0], 2) + ' ' + u + ', ' + fmt(z[1], 1) + '°; ' + (END_TEXT[b.end] || b.end) + '.';
    });
    $('turns-notes').textContent = [r.region + '.', 'Stability ' + r.speed_assumption + '.', r.drive_torque_note + '.', ...(r.notes || [])].join(' ');

    // What was drawn, for tests and the curious.
    T.drawn = {
      unit: u,
      weave_speed: bw ? V(bw.points[0]) : null,
      capsize_speed: bc ? V(bc.points[0]) : null,
      tip: r.tip ? { speed: V(r.tip), lean_deg: L(r.tip) } : null,
      tips: tips.map((t) => ({ speed: V(t), lean_deg: L(t) })),
      max_lean: ml ? { speed: V(ml), lean_deg: L(ml), lateral_acceleration_g: A(ml) } : null,
      max_lateral_acceleration: ma ? { speed: V(ma), lean_deg: L(ma), lateral_acceleration_g: A(ma) } : null,
      stable_parts: polygons.map((p) => p.points),
      boundaries: drawnBoundaries,
      torque_curves: curves.map((c) => ({ speed: c.speed_m_per_s * f, points: c.steer_torque_n_m.length })),
      bicycle: r.bicycle,
      model: r.model,
      view: $('turns-view').value,
      region_axes: { speed: vr, lean_deg: lr },
    };
    const set = (k, v) => { if (v === null || v === undefined) delete sec.dataset[k]; else sec.dataset[k] = String(v); };
    set('weaveSpeed', T.drawn.weave_speed);
    set('capsizeSpeed', T.drawn.capsize_speed);
    set('tipSpeed', T.drawn.tip && T.drawn.tip.speed);
    set('tipLean', T.drawn.tip && T.drawn.tip.lean_deg);
    set('unit', u);
  }

  // ---------------------------------------------------------------- start

  function start() {
    build();
    // A slider or box of the parameters: the page's own handler has already edited the
    // bicycle's text when the event reaches the document.
    for (const ev of ['input', 'change']) {
      document.addEventListener(ev, (e) => { if (e.target && e.target.closest && e.target.closest('#params')) check(); });
    }
    // Every redraw of the page (a bicycle opened, a unit or model changed, a slider's
    // update landed) sets body[data-updated].
    new MutationObserver(check).observe(document.body, { attributes: true, attributeFilter: ['data-updated'] });
    // And whatever else replaces the design (a pin reset, a link): a cheap comparison.
    setInterval(check, 1000);
  }

  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
  else start();
})();
