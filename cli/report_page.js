// cli/report_page.js — the report's behaviour: overlays on a canvas, subtile details, the sortable
// key table, the per-worker funnel table, the colour bar. Reads only the inline JSON; the charts
// are SVG written by the program (cli/report_charts.cpp).
'use strict';
(function () {
  const status = document.getElementById('status');
  let errorCount = 0;
  window.addEventListener('error', function () { status.dataset.errors = String(++errorCount); });

  const D = JSON.parse(document.getElementById('data').textContent);
  const M = D.meta, S = D.subtiles, W = M.width, H = M.height, TX = M.tiles_x;
  const SVGNS = 'http://www.w3.org/2000/svg';
  const el = (tag, attrs, text) => {
    const e = document.createElement(tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const svg = (tag, attrs, text) => {
    const e = document.createElementNS(SVGNS, tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const fmt = (v) => (typeof v === 'number' ? (Number.isInteger(v) ? v.toLocaleString('en-US') : v.toFixed(3)) : String(v));
  const pct = (v) => (100 * v).toFixed(1) + '%';
  const us = (ns) => (ns / 1000).toFixed(1) + ' us';

  document.getElementById('meta').textContent =
    `${M.label}, mode ${M.mode}, ${W}x${H}, ${M.tiles_x}x${M.tiles_y} tiles, ${M.workers} workers, ${M.isa}, ` +
    `${M.lights_in_file} lights, frame ${M.frame_ms.toFixed(2)} ms` +
    (M.debug_pass_ms > 0 ? ` (${M.debug_pass_ms.toFixed(2)} ms of it the recorder's per-pixel passes)` : '') +
    `, ${D.keys.length} keys` +
    ((M.disabled_optimisations || []).length ? `; switched off: ${M.disabled_optimisations.join(', ')}` : '');

  // ---- geometry --------------------------------------------------------------------------------
  const subtileCount = S.key.length;
  function rectOf(i) {
    const t = Math.floor(i / 8), s = i % 8;
    const x0 = (t % TX) * 64 + (s & 1) * 32, y0 = Math.floor(t / TX) * 64 + (s >> 1) * 16;
    return [x0, y0, Math.min(W, x0 + 32) - x0, Math.min(H, y0 + 16) - y0];
  }
  function subtileAt(x, y) {
    const t = Math.floor(y / 64) * TX + Math.floor(x / 64);
    return t * 8 + Math.floor((y % 64) / 16) * 2 + Math.floor((x % 64) / 32);
  }

  // ---- colour maps -----------------------------------------------------------------------------
  const stops = D.heat_stops.map((h) => [1, 3, 5].map((o) => parseInt(h.substr(o, 2), 16)));
  function heat(t) {
    t = Math.max(0, Math.min(1, t || 0));
    const f = t * (stops.length - 1), i = Math.min(stops.length - 2, Math.floor(f)), u = f - i;
    return stops[i].map((c, k) => Math.round(c * (1 - u) + stops[i + 1][k] * u));
  }
  const rgb = (c) => `rgb(${c[0]},${c[1]},${c[2]})`;
  const hexRgb = (h) => [1, 3, 5].map((o) => parseInt(h.substr(o, 2), 16));

  let pixelLights = null, pixelMax = 0, pixelP99 = 0;
  if (D.pixel_lights) {
    const bin = atob(D.pixel_lights), bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    pixelLights = new Uint16Array(bytes.buffer);
    for (const v of pixelLights) pixelMax = Math.max(pixelMax, v);
    const hist = new Uint32Array(pixelMax + 1);
    let lit = 0;
    for (const v of pixelLights) if (v) { ++hist[v]; ++lit; }
    for (let v = 1, seen = 0; v <= pixelMax; ++v) { seen += hist[v]; if (seen >= 0.99 * lit) { pixelP99 = v; break; } }
  }
  const tileCost = D.tiles.map((t) => (t.worker >= 0 ? t.cost : 0));
  const subtileCost = S.cull_ns.map((c, i) => c + S.shade_ns[i]);
  const subtileLights = S.lights[5];
  const tileLights = D.tiles.map((t) => t.lights);
  // Heat maps are scaled to the 99th percentile of their non-zero values (one preempted tile or one
  // crowded subtile would flatten the map); above it, the top colour. The numbers are exact.
  const p99 = (a) => { const s = a.filter((v) => v > 0).sort((x, y) => x - y); return s.length ? s[Math.floor(0.99 * (s.length - 1))] : 0; };

  // ---- views -----------------------------------------------------------------------------------
  const views = [
    { id: 'none', name: 'none' },
    { id: 'key', name: 'permutation key' },
    { id: 'resolution', name: 'resolution kind' },
    { id: 'tile-lights', name: 'lights per tile', heat: () => [tileLights, p99(tileLights), 'lights'] },
    { id: 'subtile-lights', name: 'lights per subtile', heat: () => [subtileLights, p99(subtileLights), 'lights'] },
    { id: 'tile-cost', name: 'cost per tile', heat: () => [tileCost, p99(tileCost), 'us'] },
    { id: 'subtile-cost', name: 'cost per subtile', heat: () => [subtileCost, p99(subtileCost), 'us'] },
    { id: 'overlay-misses', name: 'overlay misses' },
  ];
  if (pixelLights) views.splice(5, 0, { id: 'pixel-lights', name: 'lights per pixel', heat: () => [null, pixelP99, 'lights'] });
  if (M.validated) views.push({ id: 'culling-errors', name: 'culling errors' });

  const params = new URLSearchParams(location.hash.slice(1));
  let current = views.some((v) => v.id === params.get('view')) ? params.get('view') : 'key';
  const opacity = document.getElementById('opacity'), labels = document.getElementById('labels');
  if (params.has('opacity')) opacity.value = params.get('opacity');
  if (params.get('numbers') === '0') labels.checked = false;
  const fs = document.getElementById('views');
  for (const v of views) {
    const input = el('input', { type: 'radio', name: 'view', value: v.id, id: 'view-' + v.id });
    if (v.id === current) input.checked = true;
    input.addEventListener('change', () => { current = v.id; draw(); });
    const label = el('label', { for: 'view-' + v.id });
    label.append(input, ' ' + v.name);
    fs.append(label);
  }
  opacity.addEventListener('input', draw);
  labels.addEventListener('change', draw);

  const frame = document.getElementById('frame'), overlay = document.getElementById('overlay');
  frame.width = overlay.width = W;
  frame.height = overlay.height = H;
  const img = new Image();
  img.onload = () => frame.getContext('2d').drawImage(img, 0, 0);
  if (D.frame_png) img.src = 'data:image/png;base64,' + D.frame_png;

  function colourBar(max, unit) {
    const box = document.getElementById('colourbar');
    box.textContent = '';
    if (max === undefined) return;
    const s = svg('svg', { width: 180, height: 44 });
    const grad = svg('linearGradient', { id: 'heatgrad' });
    stops.forEach((c, i) => grad.append(svg('stop', { offset: i / (stops.length - 1), 'stop-color': rgb(c) })));
    const defs = svg('defs');
    defs.append(grad);
    s.append(defs, svg('rect', { x: 4, y: 4, width: 170, height: 14, fill: 'url(#heatgrad)' }));
    const shown = unit === 'us' ? (max / 1000).toFixed(1) : String(max);
    s.append(svg('text', { x: 4, y: 32 }, '0'), svg('text', { x: 174, y: 32, 'text-anchor': 'end' }, 'p99 ' + shown + ' ' + unit));
    box.append(s);
  }

  function draw() {
    const g = overlay.getContext('2d');
    g.clearRect(0, 0, W, H);
    const view = views.find((v) => v.id === current);
    const a = opacity.value / 100;
    g.globalAlpha = a;
    const text = [];
    if (view.heat) {
      const [values, max, unit] = view.heat();
      colourBar(max, unit);
      if (view.id === 'pixel-lights') {
        const im = g.createImageData(W, H);
        for (let i = 0; i < W * H; ++i) {
          const c = heat(max ? pixelLights[i] / max : 0);
          im.data[i * 4] = c[0]; im.data[i * 4 + 1] = c[1]; im.data[i * 4 + 2] = c[2]; im.data[i * 4 + 3] = Math.round(255 * a);
        }
        g.putImageData(im, 0, 0);
      } else if (view.id.startsWith('tile')) {
        values.forEach((v, t) => {
          if (D.tiles[t].worker < 0) return;
          const x0 = (t % TX) * 64, y0 = Math.floor(t / TX) * 64;
          g.fillStyle = rgb(heat(max ? v / max : 0));
          g.fillRect(x0, y0, Math.min(64, W - x0), Math.min(64, H - y0));
          text.push([x0 + 32, y0 + 32, unit === 'us' ? (v / 1000).toFixed(0) : String(v)]);
        });
      } else {
        for (let i = 0; i < subtileCount; ++i) {
          if (!S.inside[i] && view.id !== 'subtile-cost') continue;
          const [x, y, w, h] = rectOf(i);
          if (w <= 0 || h <= 0) continue;
          g.fillStyle = rgb(heat(max ? values[i] / max : 0));
          g.fillRect(x, y, w, h);
          if (S.inside[i]) text.push([x + 16, y + 8, unit === 'us' ? (values[i] / 1000).toFixed(1) : String(values[i])]);
        }
      }
    } else {
      colourBar(undefined);
      for (let i = 0; i < subtileCount && view.id !== 'none'; ++i) {
        const [x, y, w, h] = rectOf(i);
        if (w <= 0 || h <= 0) continue;
        let c = null;
        if (view.id === 'key' && S.key[i] >= 0) {
          c = D.keys[S.key[i]].colour;
          text.push([x + 16, y + 8, D.keys[S.key[i]].id.slice(1)]);
        } else if (view.id === 'resolution' && S.passes[i]) c = D.resolutions[S.resolution[i]].colour;
        else if (view.id === 'overlay-misses' && S.cache[i] >= 2) c = S.cache[i] === 2 ? '#ff1e1e' : '#e600e6';
        else if (view.id === 'culling-errors' && S.culling_errors[i]) c = '#00ff00';
        if (!c) continue;
        g.fillStyle = c;
        g.fillRect(x, y, w, h);
      }
    }
    g.globalAlpha = 1;
    if (labels.checked && text.length) {
      g.font = '9px monospace';
      g.textAlign = 'center';
      g.textBaseline = 'middle';
      for (const [x, y, s] of text) {
        g.fillStyle = 'rgba(0,0,0,0.75)';
        g.fillText(s, x + 1, y + 1);
        g.fillStyle = '#ffffff';
        g.fillText(s, x, y);
      }
    }
  }

  // ---- details ---------------------------------------------------------------------------------
  const details = document.getElementById('details');
  let pinned = -1;
  function show(i, px, py) {
    const t = Math.floor(i / 8), s = i % 8, tile = D.tiles[t];
    const rows = [
      ['tile', `${t} (${t % TX}, ${Math.floor(t / TX)}), worker ${tile.worker}`],
      ['subtile', `${s} (pixels ${rectOf(i).slice(0, 2).join(', ')})`],
    ];
    if (S.key[i] >= 0) {
      const k = D.keys[S.key[i]], r = D.run_keys[S.run[i]];
      rows.push(['key', `${k.id}: ${k.features}`], ['kernel run', `${r.id}: ${r.features}`],
        ['resolution', D.resolutions[S.resolution[i]].name],
        ['overlay', ['none', 'hit', 'miss', 'too large'][S.cache[i]] + (S.evictions[i] ? `, ${S.evictions[i]} evictions` : '')],
        ['light passes', S.passes[i]]);
    } else rows.push(['key', S.inside[i] ? 'not shaded (all sky)' : 'outside the frame']);
    D.stages.forEach((name, k) => rows.push([k === 0 ? 'lights visible' : 'after ' + name, S.lights[k][i]]));
    rows.push(['shaded light-quads', `${S.lit_light_quads[i]} of ${S.light_quads_tested[i]} tested`],
      ['with the specular lobe', `${S.specular_light_quads[i]} light-quads, ${S.lobe_skipped_light_quads[i]} of them 0 at every pixel (skipped)`],
      ['lit light-pixels', S.lit_light_pixels[i]], ['quads shaded / sky-skipped', `${S.quads_shaded[i]} / ${S.quads_sky_skipped[i]}`],
      ['cost', `cull ${us(S.cull_ns[i])}, shade ${us(S.shade_ns[i])}`], ['tile cost', `${us(tile.cost)} (span ${us(tile.end - tile.start)}, with the recorder's passes)`]);
    if (pixelLights && px !== undefined) rows.push([`lights at (${px}, ${py})`, pixelLights[py * W + px]]);
    if (M.validated) rows.push(['culling errors', S.culling_errors[i]]);
    details.textContent = '';
    details.append(el('h2', {}, pinned >= 0 ? 'subtile (pinned: click to release)' : 'subtile'));
    const tb = el('table');
    for (const [k, v] of rows) {
      const tr = el('tr');
      tr.append(el('td', { class: 'l' }, k), el('td', { class: 'l' }, fmt(v)));
      tb.append(tr);
    }
    details.append(tb);
  }
  function pixelOf(ev) {
    const r = overlay.getBoundingClientRect();
    return [Math.min(W - 1, Math.floor(((ev.clientX - r.left) / r.width) * W)), Math.min(H - 1, Math.floor(((ev.clientY - r.top) / r.height) * H))];
  }
  overlay.addEventListener('mousemove', (ev) => {
    if (pinned >= 0) return;
    const [x, y] = pixelOf(ev);
    show(subtileAt(x, y), x, y);
  });
  overlay.addEventListener('click', (ev) => {
    const [x, y] = pixelOf(ev);
    const i = subtileAt(x, y);
    pinned = pinned === i ? -1 : i;
    show(i, x, y);
  });

  // ---- sortable tables -------------------------------------------------------------------------
  function table(node, columns, rows) {
    node.textContent = '';
    const head = el('tr');
    let sortCol = -1, asc = true;
    const body = el('tbody');
    function fill() {
      const sorted = rows.slice();
      if (sortCol >= 0) {
        const key = columns[sortCol].sort || columns[sortCol].value;
        sorted.sort((a, b) => { const x = key(a), y = key(b); return (x < y ? -1 : x > y ? 1 : 0) * (asc ? 1 : -1); });
      }
      body.textContent = '';
      for (const r of sorted) {
        const tr = el('tr', { class: 'data-row' });
        columns.forEach((c) => {
          const td = el('td', { class: c.left ? 'l' : '' });
          const v = c.render ? c.render(r) : fmt(c.value(r));
          if (v instanceof Node) td.append(v); else td.textContent = v;
          tr.append(td);
        });
        body.append(tr);
      }
    }
    columns.forEach((c, i) => {
      const th = el('th', { class: c.left ? 'l' : '' }, c.name);
      th.addEventListener('click', () => { asc = sortCol === i ? !asc : false; sortCol = i; fill(); });
      head.append(th);
    });
    const thead = el('thead');
    thead.append(head);
    node.append(thead, body);
    fill();
  }
  const resolvedText = (k) => Object.entries(k.resolved).filter(([, n]) => n).map(([name, n]) => `${name} ${n}`).join(', ');
  table(document.getElementById('legend'), [
    { name: '', value: (k) => k.colour, render: (k) => el('span', { class: 'swatch', style: 'background:' + k.colour }) },
    { name: 'key', value: (k) => k.id, left: true },
    { name: 'features', value: (k) => k.features, left: true },
    { name: 'subtiles', value: (k) => k.subtiles },
    { name: 'share of frame', value: (k) => k.share, render: (k) => pct(k.share) },
    { name: 'share of shading', value: (k) => k.shade_share, render: (k) => pct(k.shade_share) },
    { name: 'blob bytes', value: (k) => k.blob_bytes, render: (k) => (k.blob_bytes >= 0 ? fmt(k.blob_bytes) : '(not built)') },
    { name: 'hits', value: (k) => k.hits },
    { name: 'misses', value: (k) => k.misses },
    { name: 'resolved', value: (k) => resolvedText(k), left: true },
    { name: 'kernel run', value: (k) => k.ran.map((r) => r.id).join(' '), left: true },
  ], D.keys);

  // ---- funnel (the chart is SVG written by the program; the table per worker is built here) --
  table(document.getElementById('funnel-table'), [
    { name: 'worker', value: (r) => r.worker, left: true }, { name: 'tile refs', value: (r) => r.tile_refs },
    { name: 'after bounds', value: (r) => r.after_bounds }, { name: 'after clip planes', value: (r) => r.after_clip_planes },
    { name: 'after stencil', value: (r) => r.after_stencil }, { name: 'subtile refs', value: (r) => r.subtile_refs },
    { name: 'lit pairs', value: (r) => r.lit_pairs }], D.funnel);

  if (D.overlay && D.overlay.per_worker) {
    const rows = D.overlay.per_worker.map((o, i) => Object.assign({ worker: String(i) }, o));
    rows.push(Object.assign({ worker: 'all' }, D.overlay.total));
    table(document.getElementById('overlay-table'), [
      { name: 'worker', value: (r) => r.worker, left: true }, { name: 'hits', value: (r) => r.hits },
      { name: 'misses', value: (r) => r.misses }, { name: 'hit rate', value: (r) => r.hit_rate, render: (r) => pct(r.hit_rate) },
      { name: 'evictions', value: (r) => r.evictions }, { name: 'KiB loaded', value: (r) => r.bytes_loaded, render: (r) => (r.bytes_loaded / 1024).toFixed(1) },
      { name: 'exact', value: (r) => r.resolved_exact }, { name: 'superset', value: (r) => r.resolved_superset },
      { name: 'resident subst.', value: (r) => r.resident_substitutes }, { name: 'uber', value: (r) => r.resolved_uber }], rows);
  } else {
    document.getElementById('overlay-table').append(el('caption', { class: 'hint' }, 'no overlay cache in mode ' + M.mode));
  }

  // ---- culling validation ----------------------------------------------------------------------
  const errs = document.getElementById('errors');
  if (!M.validated) errs.append(el('p', { class: 'hint' }, 'not validated (render --validate-culling)'));
  else if (!D.culling_error_total) errs.append(el('p', {}, 'no culled light contributes to any validated subtile'));
  else {
    errs.append(el('p', { class: 'err' }, `${D.culling_error_total} culled light(s) contribute (view "culling errors")`));
    const tb = el('table');
    table(tb, [{ name: 'tile', value: (e) => e.tile }, { name: 'subtile', value: (e) => e.subtile }, { name: 'light', value: (e) => e.light },
      { name: 'stage', value: (e) => e.stage, left: true }, { name: 'pixel', value: (e) => `${e.x}, ${e.y}`, left: true },
      { name: 'value', value: (e) => e.value }], D.culling_errors);
    errs.append(tb);
  }

  draw();
  if (params.has('pin')) {
    const i = Number(params.get('pin'));
    if (i >= 0 && i < subtileCount) { pinned = i; const r = rectOf(i); show(i, r[0], r[1]); }
  }
  status.dataset.resources = String(performance.getEntriesByType('resource').length);
  status.dataset.keys = String(D.keys.length);
  // The SVG charts as laid out: "id:width:height" each, for the browser test.
  status.dataset.charts = Array.from(document.querySelectorAll('svg.chart'))
    .map((c) => { const r = c.getBoundingClientRect(); return `${c.id}:${Math.round(r.width)}:${Math.round(r.height)}`; }).join(' ');
  status.dataset.ready = '1';
})();
