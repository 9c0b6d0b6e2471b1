// The arm in motion: plays the runs embedded in #spacearm-data in the groups of the page.
// Hand-written, no dependency. The drawing knows points, links, joints and bodies only (see
// spacearm_plot::animation), so any chain and, with three coordinates, three orthographic
// views need no change here.
(function () {
  'use strict';
  var SVG = 'http://www.w3.org/2000/svg';
  // Replaced by the page's own (the figures' palette, spacearm_plot::palette::JOINTS).
  var COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#7f7f7f'];
  // Pixels of an arm view: the label row on top, the scale bar's strip at the bottom, the
  // room around a drawn point (joint circles, the link's width) and around a ground mark.
  var LABEL_ROW = 18, SCALE_STRIP = 22, POINT_PAD = 8;
  var GROUND = { side: 18, below: 20 };
  // Pixels between legend rows: an 11-px label's box is 13 px tall.
  var LEGEND_ROW = 14;
  var SPEEDS = [0.25, 0.5, 1, 2, 4];

  function el(tag, attrs, parent) {
    var e = document.createElementNS(SVG, tag);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function html(tag, cls, parent, text) {
    var e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  function fmt(v) { return (Math.round(v * 100) / 100).toFixed(2); }

  // A series: {c} constant, or {o, s, b} 16-bit little-endian steps above o, base64.
  function decode(ch, n) {
    var out = new Float64Array(n);
    if (ch.c !== undefined) { out.fill(ch.c); return out; }
    var bin = atob(ch.b);
    for (var i = 0; i < n; i++) {
      out[i] = ch.o + ch.s * (bin.charCodeAt(2 * i) | (bin.charCodeAt(2 * i + 1) << 8));
    }
    return out;
  }

  // Uniform times t0 + k dt, computed as the simulation does.
  function uniform(ch, n) {
    var out = new Float64Array(n);
    for (var k = 0; k < n; k++) out[k] = ch.t0 + k * ch.dt;
    return out;
  }

  function loadRun(r) {
    var n = r.n;
    return {
      src: r, n: n, t: r.t.dt !== undefined ? uniform(r.t, n) : decode(r.t, n),
      points: r.points.map(function (axes) { return axes.map(function (c) { return decode(c, n); }); }),
      desired: r.desired.map(function (c) { return decode(c, n); }),
      plots: r.plots.map(function (p) {
        return { id: p.id, label: p.label, lines: p.lines.map(function (l) { return { label: l.label, v: decode(l.v, n) }; }) };
      })
    };
  }

  // Last kept sample at or before t.
  function sampleAt(run, t) {
    var lo = 0, hi = run.n - 1;
    if (t <= run.t[0]) return 0;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (run.t[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  function views(dims) {
    if (dims === 3) {
      // The ground mark only where up is up (z): a top view looks down on it.
      return [{ h: 0, v: 2, name: 'front (x–z)', ground: true }, { h: 1, v: 2, name: 'side (y–z)', ground: true },
        { h: 0, v: 1, name: 'top (x–y)', ground: false }];
    }
    return [{ h: 0, v: 1, name: 'plane of the arm (x–y)', ground: true }];
  }

  // What a view must show of the runs, per axis: [coordinate, pixels before, pixels after]
  // (drawn points with room for their circles; ground marks with room for the hatching).
  function extents(runs, view) {
    var hs = [], vs = [];
    function add(xs, ys, ph, pv) {
      var lo = [Infinity, -Infinity, Infinity, -Infinity];
      for (var i = 0; i < xs.length; i++) {
        lo[0] = Math.min(lo[0], xs[i]); lo[1] = Math.max(lo[1], xs[i]);
        lo[2] = Math.min(lo[2], ys[i]); lo[3] = Math.max(lo[3], ys[i]);
      }
      hs.push([lo[0]].concat(ph), [lo[1]].concat(ph)); vs.push([lo[2]].concat(pv), [lo[3]].concat(pv));
    }
    runs.forEach(function (r) {
      var sk = r.src.skeleton;
      r.points.forEach(function (p) { add(p[view.h], p[view.v], [POINT_PAD, POINT_PAD], [POINT_PAD, POINT_PAD]); });
      add(r.desired[view.h], r.desired[view.v], [POINT_PAD, POINT_PAD], [POINT_PAD, POINT_PAD]);
      if (view.ground) {
        sk.anchors.forEach(function (a) {
          add(r.points[a][view.h], r.points[a][view.v], [GROUND.side, GROUND.side], [GROUND.below, POINT_PAD]);
        });
      }
    });
    return { h: hs, v: vs };
  }
  // Pixel span of items [c, before, after] at scale s: [low, high].
  function span(items, s) {
    var lo = Infinity, hi = -Infinity;
    items.forEach(function (it) { lo = Math.min(lo, it[0] * s - it[1]); hi = Math.max(hi, it[0] * s + it[2]); });
    return [lo, hi];
  }
  // One scale for every view of a group (so a metre is as long in the front, side and top views
  // and in every column): the largest at which each view's extents fit its box, found by
  // bisection (the spans grow with s). Each view centred in its box; returns the maps.
  function fitViews(all, w, h) {
    var boxW = w, boxH = h - LABEL_ROW - SCALE_STRIP;
    var fits = function (s) {
      return all.every(function (e) {
        var a = span(e.h, s), b = span(e.v, s);
        return a[1] - a[0] <= boxW && b[1] - b[0] <= boxH;
      });
    };
    var lo = 0, hi = 1;
    while (fits(hi) && hi < 1e9) hi *= 2;
    for (var i = 0; i < 60; i++) { var mid = (lo + hi) / 2; if (fits(mid)) lo = mid; else hi = mid; }
    var s = lo > 0 ? lo : 1;
    return all.map(function (e) {
      var a = span(e.h, s), b = span(e.v, s);
      // px = ox + (x - hmin) s, py = oy + (vmax - y) s, with hmin = vmax = 0.
      return { s: s, hmin: 0, vmax: 0, ox: (boxW - (a[1] - a[0])) / 2 - a[0],
        oy: LABEL_ROW + (boxH - (b[1] - b[0])) / 2 + b[1] };
    });
  }

  // An arm view: world to pixel by `map` (see fitViews). Drawn bottom up: bodies and the ground,
  // the arm, then the paths and the markers, so that no body hides a path or the end effector.
  function ArmView(parent, run, view, map, w, h) {
    this.run = run; this.view = view; this.w = w; this.h = h; this.map = map;
    var svg = this.svg = el('svg', { width: w, height: h, viewBox: '0 0 ' + w + ' ' + h, class: 'sa-arm' }, parent);
    el('rect', { x: 0, y: 0, width: w, height: h, class: 'sa-bg' }, svg);
    var label = el('text', { x: 6, y: 13, class: 'sa-label' }, svg);
    label.textContent = view.name;
    this.state = el('text', { x: w - 6, y: 13, class: 'sa-label sa-state', 'text-anchor': 'end' }, svg);
    this.scaleBar(svg);
    var sk = run.src.skeleton, self = this;
    this.bodies = sk.bodies.map(function () { return el('polygon', { class: 'sa-body' }, svg); });
    this.anchors = view.ground ? sk.anchors.map(function () { return el('path', { class: 'sa-ground' }, svg); }) : [];
    this.mounts = sk.mounts.map(function () { return el('line', { class: 'sa-mount' }, svg); });
    this.links = sk.links.map(function () { return el('line', { class: 'sa-link' }, svg); });
    this.joints = sk.joints.map(function () { return el('circle', { r: 5, class: 'sa-joint' }, svg); });
    // The desired path once: one lap when it repeats (its dashes would fill their own gaps).
    var d = run.desired, pts = [], lap = Math.min(run.n, run.src.lap || run.n);
    for (var k = 0; k < lap; k++) pts.push(this.px(d[view.h][k], d[view.v][k]).join(','));
    this.desired = el('polyline', { points: pts.join(' '), class: 'sa-desired' }, svg);
    this.trace = el('polyline', { points: '', class: 'sa-trace' }, svg);
    this.target = el('circle', { r: 4, class: 'sa-target' }, svg);
    this.ee = el('circle', { r: 4.5, class: 'sa-ee' }, svg);
    this.tracePts = [];
    for (k = 0; k < run.n; k++) this.tracePts.push(self.pointPx(sk.ee, k).join(','));
  }
  ArmView.prototype.px = function (x, y) {
    var m = this.map;
    return [m.ox + (x - m.hmin) * m.s, m.oy + (m.vmax - y) * m.s];
  };
  // In the strip below the drawing, which nothing else enters.
  ArmView.prototype.scaleBar = function (svg) {
    var max = 0.3 * this.w / this.map.s, len = Math.pow(10, Math.floor(Math.log10(max)));
    if (5 * len <= max) len *= 5; else if (2 * len <= max) len *= 2;
    var x = 10, y = this.h - 10, L = len * this.map.s;
    this.scale = { m: len, line: el('line', { x1: x, y1: y, x2: x + L, y2: y, class: 'sa-scale' }, svg) };
    this.scale.text = el('text', { x: x + L + 4, y: y + 4, class: 'sa-label' }, svg);
    this.scale.text.textContent = +len.toPrecision(6) + ' m';
  };
  ArmView.prototype.pointPx = function (i, k) {
    var p = this.run.points[i];
    return this.px(p[this.view.h][k], p[this.view.v][k]);
  };
  ArmView.prototype.draw = function (k, t) {
    var sk = this.run.src.skeleton, self = this, v = this.view;
    sk.bodies.forEach(function (b, i) {
      self.bodies[i].setAttribute('points', b.map(function (p) { return self.pointPx(p, k).join(','); }).join(' '));
    });
    var segment = function (l, e) {
      var a = self.pointPx(l[0], k), b = self.pointPx(l[1], k);
      e.setAttribute('x1', a[0]); e.setAttribute('y1', a[1]); e.setAttribute('x2', b[0]); e.setAttribute('y2', b[1]);
    };
    sk.mounts.forEach(function (l, i) { segment(l, self.mounts[i]); });
    sk.anchors.forEach(function (a, i) {
      if (!self.anchors[i]) return;
      var p = self.pointPx(a, k), x = p[0], y = p[1], d = 'M' + x + ' ' + y + 'l-9 13h18z M' + (x - 15) + ' ' + (y + 13) + 'h30';
      for (var j = 0; j < 5; j++) d += 'M' + (x - 12 + 6 * j) + ' ' + (y + 13) + 'l-5 6';
      self.anchors[i].setAttribute('d', d);
    });
    sk.links.forEach(function (l, i) { segment(l, self.links[i]); });
    sk.joints.forEach(function (j, i) {
      var a = self.pointPx(j, k);
      self.joints[i].setAttribute('cx', a[0]); self.joints[i].setAttribute('cy', a[1]);
    });
    var e = this.pointPx(sk.ee, k), d = this.px(this.run.desired[v.h][k], this.run.desired[v.v][k]);
    this.ee.setAttribute('cx', e[0]); this.ee.setAttribute('cy', e[1]);
    this.target.setAttribute('cx', d[0]); this.target.setAttribute('cy', d[1]);
    this.trace.setAttribute('points', this.tracePts.slice(0, k + 1).join(' '));
    var rel = this.run.src.release;
    this.state.textContent = rel === null ? '' : (t < rel ? 'bolted to the ground' : 'released into orbit');
  };

  // Ticks of [lo, hi]: the largest step 1, 2, 2.5 or 5 × 10^k that puts at least four inside
  // it (as many as the figures get, spacearm_plot::scale); each tick k × step, labelled with
  // the decimals the step needs. Steps shrink by at most half, so there are at most eight.
  function ticks(lo, hi) {
    var e = Math.floor(Math.log10(hi - lo));
    for (var p = e + 1; p >= e - 2; p--) {
      var steps = [5, 2.5, 2, 1];
      for (var i = 0; i < steps.length; i++) {
        var step = steps[i] * Math.pow(10, p), a = Math.ceil(lo / step - 1e-9), b = Math.floor(hi / step + 1e-9);
        if (b - a + 1 < 4) continue;
        var dec = Math.max(0, -p + (steps[i] === 2.5 ? 1 : 0)), out = [];
        for (var k = a; k <= b; k++) {
          var v = k * step;
          out.push({ v: v, label: k === 0 ? '0' : v.toFixed(dec) });
        }
        return out;
      }
    }
    return [];
  }

  // Width of a label (.sa-label's font) in px, measured on a canvas: asking the SVG text for
  // its length would lay the page out again for every key.
  var measure = null;
  function labelWidth(text) {
    if (!measure) {
      measure = document.createElement('canvas').getContext('2d');
      if (measure) measure.font = '11px system-ui, sans-serif';
    }
    return (measure ? measure.measureText(text).width : 6.5 * text.length) + 1;
  }

  // The title and, for several lines, a key per line after it, wrapped onto more rows when
  // they do not fit in `width`; returns the rows used.
  function legend(svg, plot, x0, width) {
    var title = el('text', { x: x0, y: 12, class: 'sa-label sa-ptitle' }, svg);
    title.textContent = plot.label;
    if (plot.lines.length < 2) return 1;
    var x = x0 + labelWidth(plot.label) + 10, row = 0;
    plot.lines.forEach(function (l, i) {
      var text = '■ ' + l.label, wk = labelWidth(text);
      if (x + wk > x0 + width && x > x0) { row += 1; x = x0; }
      var key = el('text', { x: x, y: 12 + LEGEND_ROW * row, class: 'sa-label sa-key' }, svg);
      key.textContent = text;
      // A style, not an attribute: the class's fill would win over an attribute.
      key.style.fill = COLORS[i % COLORS.length];
      x += wk + 8;
    });
    return row + 1;
  }

  // A time plot with a cursor; pressing or dragging on it sets the group's time. The legend
  // rows on top, then the plot area, then the time axis (labelled "t (s)" past its end).
  function Plot(parent, plot, times, span, w, release, group) {
    // The left margin holds an 8-character tick label ("249.9075") at 10 px.
    var ml = 58, mr = 34, mb = 18, ph = 84, self = this;
    var svg = this.svg = el('svg', { width: w, class: 'sa-plot' }, parent);
    svg.dataset.plot = plot.id;
    var rows = legend(svg, plot, ml + 4, w - ml - 12), mt = 16 + LEGEND_ROW * (rows - 1), h = mt + ph + mb;
    svg.setAttribute('height', h); svg.setAttribute('viewBox', '0 0 ' + w + ' ' + h);
    this.span = span; this.ml = ml; this.pw = w - ml - mr; this.mt = mt; this.ph = ph; this.h = h;
    var lo = Infinity, hi = -Infinity;
    plot.lines.forEach(function (l) { for (var i = 0; i < l.v.length; i++) { lo = Math.min(lo, l.v[i]); hi = Math.max(hi, l.v[i]); } });
    if (!(hi > lo)) { lo -= 1; hi += 1; }
    var pad = 0.05 * (hi - lo); lo -= pad; hi += pad;
    var X = function (t) { return ml + (t - span[0]) / (span[1] - span[0]) * self.pw; };
    var Y = function (v) { return mt + (hi - v) / (hi - lo) * ph; };
    this.X = X;
    svg.insertBefore(el('rect', { x: ml, y: mt, width: this.pw, height: ph, class: 'sa-bg' }), svg.firstChild);
    ticks(lo, hi).forEach(function (tk) {
      el('line', { x1: ml, x2: ml + self.pw, y1: Y(tk.v), y2: Y(tk.v), class: 'sa-grid' }, svg);
      el('text', { x: ml - 4, y: Y(tk.v) + 4, class: 'sa-tick sa-ytick', 'text-anchor': 'end' }, svg).textContent = tk.label;
    });
    ticks(span[0], span[1]).forEach(function (tk) {
      el('text', { x: X(tk.v), y: h - 5, class: 'sa-tick sa-ttick', 'text-anchor': 'middle' }, svg).textContent = +tk.label;
    });
    el('text', { x: ml + self.pw + 12, y: h - 5, class: 'sa-tick sa-taxis' }, svg).textContent = 't (s)';
    if (release !== null) el('line', { x1: X(release), x2: X(release), y1: mt, y2: mt + ph, class: 'sa-release' }, svg);
    plot.lines.forEach(function (l, i) {
      var pts = [];
      for (var k = 0; k < l.v.length; k++) pts.push(X(times[k]).toFixed(1) + ',' + Y(l.v[k]).toFixed(1));
      el('polyline', { points: pts.join(' '), class: 'sa-line', stroke: COLORS[i % COLORS.length] }, svg);
    });
    this.cursor = el('line', { y1: mt, y2: mt + ph, class: 'sa-cursor' }, svg);
    var press = function (ev) {
      if (ev.type === 'pointermove' && !(ev.buttons & 1)) return;
      var r = svg.getBoundingClientRect(), ratio = r.width / w;
      var f = ((ev.clientX - r.left) / ratio - ml) / self.pw;
      group.pause();
      group.setTime(span[0] + Math.min(1, Math.max(0, f)) * (span[1] - span[0]));
    };
    svg.addEventListener('pointerdown', press);
    svg.addEventListener('pointermove', press);
  }
  Plot.prototype.draw = function (t) {
    var x = this.X(t);
    this.cursor.setAttribute('x1', x); this.cursor.setAttribute('x2', x);
  };

  function Group(root, data, spec, runs) {
    this.root = root; this.spec = spec; this.allRuns = runs; this.t = 0; this.speed = 1;
    this.playing = false; this.last = null;
    html('h3', 'sa-title', root, spec.title);
    if (spec.note) html('p', 'sa-note', root, spec.note);
    this.controls(root);
    this.cols = html('div', 'sa-cols', root);
    this.show(spec.pick ? [0] : spec.runs);
  }
  Group.prototype.controls = function (root) {
    var self = this, bar = html('div', 'sa-controls', root);
    this.playButton = html('button', 'sa-play', bar, '▶ play');
    this.playButton.type = 'button';
    this.playButton.addEventListener('click', function () { if (self.playing) self.pause(); else self.play(); });
    var sl = html('label', '', bar, 'speed ');
    var sp = this.speedSelect = html('select', 'sa-speed', sl);
    SPEEDS.forEach(function (s) { var o = html('option', '', sp, s + '×'); o.value = s; if (s === 1) o.selected = true; });
    sp.addEventListener('change', function () { self.speed = +sp.value; });
    this.slider = html('input', 'sa-slider', bar);
    this.slider.type = 'range'; this.slider.min = 0; this.slider.max = 1000; this.slider.value = 0;
    this.slider.addEventListener('input', function () {
      self.pause();
      self.setTime(self.span[0] + self.slider.value / 1000 * (self.span[1] - self.span[0]));
    });
    this.readout = html('span', 'sa-time', bar, 't = 0.00 s');
    if (this.spec.pick) {
      var pick = html('select', 'sa-pick', bar);
      this.allRuns.forEach(function (r, i) { var o = html('option', '', pick, r.src.name); o.value = i; });
      pick.addEventListener('change', function () { self.show([+pick.value]); });
    }
  };
  // Build the columns for the runs with indices `ids`.
  Group.prototype.show = function (ids) {
    var self = this;
    this.runs = ids.map(function (i) { return self.allRuns[i]; }).filter(Boolean);
    this.cols.textContent = '';
    if (!this.runs.length) {
      this.span = [0, 1]; this.columns = [];
      html('p', 'sa-note', this.cols, 'No run to show.');
      return;
    }
    var lo = Infinity, hi = -Infinity;
    this.runs.forEach(function (r) { lo = Math.min(lo, r.t[0]); hi = Math.max(hi, r.t[r.n - 1]); });
    if (!(hi > lo)) hi = lo + 1;
    this.span = [lo, hi];
    var n = this.runs.length, w = n === 1 ? 520 : n === 2 ? 500 : 330, armH = n === 1 ? 380 : n === 2 ? 360 : 300;
    // A spatial arm: three orthographic views, two to a row; one scale for all of them.
    var vs = views(this.runs[0].src.dims), vw = vs.length > 1 ? Math.floor(w / 2) - 4 : w, vh = vs.length > 1 ? vw : armH;
    var maps = fitViews(vs.map(function (v) { return extents(self.runs, v); }), vw, vh);
    this.columns = this.runs.map(function (run) {
      var col = html('div', 'sa-col', self.cols);
      col.style.width = w + 'px';
      var head = html('div', 'sa-head', col);
      html('h4', '', head, run.src.title);
      html('div', 'sa-name', head, run.src.name);
      var box = html('div', 'sa-views', col);
      var arms = vs.map(function (v, i) { return new ArmView(box, run, v, maps[i], vw, vh); });
      var plots = run.plots.map(function (p) {
        return new Plot(col, p, run.t, self.span, w, run.src.release, self);
      });
      return { run: run, head: head, arms: arms, plots: plots, k: 0 };
    });
    alignColumns(this.columns);
    this.setTime(this.t);
  };
  // Side by side, the columns line up: every header as tall as the tallest (titles wrap to
  // different line counts), the i-th plots' areas at one height (legends take different rows).
  function alignColumns(columns) {
    if (columns.length < 2) return;
    var most = 0;
    columns.forEach(function (c) { most = Math.max(most, c.head.getBoundingClientRect().height); });
    columns.forEach(function (c) { c.head.style.minHeight = most + 'px'; });
    for (var i = 0; ; i++) {
      var row = columns.map(function (c) { return c.plots[i]; }).filter(Boolean);
      if (!row.length) break;
      var top = Math.max.apply(null, row.map(function (p) { return p.mt; }));
      var bottom = Math.max.apply(null, row.map(function (p) { return p.h - p.mt; }));
      row.forEach(function (p) {
        p.svg.style.marginTop = (top - p.mt) + 'px';
        p.svg.style.marginBottom = 'calc(0.3rem + ' + (bottom - (p.h - p.mt)) + 'px)';
      });
    }
  }
  Group.prototype.setTime = function (t) {
    t = Math.min(this.span[1], Math.max(this.span[0], t));
    this.t = t;
    this.columns.forEach(function (c) {
      c.k = sampleAt(c.run, t);
      c.arms.forEach(function (a) { a.draw(c.k, t); });
      c.plots.forEach(function (p) { p.draw(t); });
    });
    this.slider.value = Math.round((t - this.span[0]) / (this.span[1] - this.span[0]) * 1000);
    this.readout.textContent = 't = ' + fmt(t) + ' s';
  };
  Group.prototype.play = function () {
    var self = this;
    if (this.t >= this.span[1]) this.setTime(this.span[0]);
    this.playing = true; this.last = null; this.playButton.textContent = '❚❚ pause';
    // Timer ticks, not animation frames: those stop in hidden and headless pages.
    var step = function () {
      if (!self.playing) return;
      var now = performance.now();
      if (self.last !== null) self.setTime(self.t + (now - self.last) / 1000 * self.speed);
      self.last = now;
      if (self.t >= self.span[1]) { self.pause(); return; }
      self.timer = setTimeout(step, 16);
    };
    clearTimeout(this.timer);
    step();
  };
  Group.prototype.pause = function () {
    clearTimeout(this.timer);
    this.playing = false; this.playButton.textContent = '▶ play';
  };

  // Test hook: #test&focus=0&t=1,2.5&click=0.25&slider=0.3&speed=2&play=1000 shows only group 0,
  // probes what is drawn at those times in every group, presses the first plot of the first
  // group at that fraction of its width, drags its slider to that fraction, picks that speed,
  // plays for that many ms; results as JSON in the text of a new element with id sa-test.
  function box(e) {
    var r = e.getBoundingClientRect();
    return [r.left, r.top, r.right, r.bottom];
  }
  // One arm view as drawn: the end effector, the map, the scale bar, the desired path's drawn
  // length, the ground marks, and which element is on top at the end effector's centre.
  function probeView(a) {
    // The hit test only sees the viewport: scrolled there and back.
    var sx = window.scrollX, sy = window.scrollY;
    a.ee.scrollIntoView({ block: 'center', inline: 'center' });
    var c = a.ee.getBoundingClientRect(), top = document.elementFromPoint(c.left + c.width / 2, c.top + c.height / 2);
    window.scrollTo(sx, sy);
    var r = a.svg.getBoundingClientRect(), e = a.ee.getBoundingClientRect(), ratio = r.width / a.w;
    var ee = [e.left + e.width / 2, e.top + e.height / 2];
    var order = Array.prototype.map.call(a.svg.children, function (c) { return c.getAttribute('class') || ''; });
    var sl = a.scale.line;
    return { h: a.view.h, v: a.view.v, name: a.view.name, ee: ee, svg: box(a.svg), on_top: top ? top.getAttribute('class') : null,
      order: order, desired_px: a.desired.getTotalLength() * ratio, desired_points: a.desired.points.numberOfItems,
      scale: { m: +a.scale.text.textContent.split(' ')[0], px: (+sl.getAttribute('x2') - +sl.getAttribute('x1')) * ratio,
        box: [box(sl), box(a.scale.text)] },
      ground: a.anchors.map(box),
      map: { left: r.left, top: r.top, ratio: ratio, s: a.map.s, hmin: a.map.hmin, vmax: a.map.vmax, ox: a.map.ox, oy: a.map.oy } };
  }
  // One time plot as drawn: where its area and cursor are, its labels, its lines' colours.
  function probePlot(p) {
    var r = p.svg.getBoundingClientRect(), ratio = r.width / p.svg.width.baseVal.value;
    var texts = function (cls) {
      return Array.prototype.map.call(p.svg.querySelectorAll('.' + cls), function (t) { return t.textContent; });
    };
    return { id: p.svg.dataset.plot, area_top: r.top + p.mt * ratio, left: r.left, right: r.right,
      cursor: +p.cursor.getAttribute('x1') * ratio, yticks: texts('sa-ytick'), tticks: texts('sa-ttick'), taxis: texts('sa-taxis'),
      title: box(p.svg.querySelector('.sa-ptitle')),
      ytick_boxes: Array.prototype.map.call(p.svg.querySelectorAll('.sa-ytick'), box),
      keys: Array.prototype.map.call(p.svg.querySelectorAll('.sa-key'), function (k) { return { text: k.textContent, fill: getComputedStyle(k).fill, box: box(k) }; }),
      strokes: Array.prototype.map.call(p.svg.querySelectorAll('.sa-line'), function (l) { return getComputedStyle(l).stroke; }) };
  }
  function probe(groups) {
    return groups.map(function (g) {
      return g.columns.map(function (c) {
        var views = c.arms.map(probeView);
        return { run: c.run.src.name, k: c.k, row: c.k * c.run.src.stride, t: c.run.t[c.k], time: g.t,
          ee: views[0].ee, map: views[0].map, views: views, plots: c.plots.map(probePlot) };
      });
    });
  }
  // Only group `i` on the page (for screenshots).
  function focus(i) {
    var section = document.getElementById('motion');
    document.querySelectorAll('main > *').forEach(function (e) { if (e !== section) e.style.display = 'none'; });
    section.querySelectorAll(':scope > *').forEach(function (e) {
      if (!(e.classList.contains('sa-group') && +e.dataset.group === i)) e.style.display = 'none';
    });
  }
  function testHook(groups, errors) {
    var h = location.hash;
    if (h.indexOf('#test') !== 0) return;
    var args = {};
    h.slice(1).split('&').forEach(function (kv) { var p = kv.split('='); args[p[0]] = p[1]; });
    // Milliseconds from navigation to the viewers drawn.
    var out = { probes: [], errors: errors, ready_ms: performance.now() };
    if (args.focus !== undefined) focus(+args.focus);
    (args.t ? args.t.split(',') : []).forEach(function (t) {
      groups.forEach(function (g) { g.setTime(+t); });
      out.probes.push({ at: +t, groups: probe(groups) });
    });
    var g = groups[0], done = function () {
      out.groups = groups.length;
      html('pre', '', document.body, '').id = 'sa-test';
      document.getElementById('sa-test').textContent = JSON.stringify(out);
    };
    if (args.click !== undefined && g) {
      var p = g.columns[0].plots[0], r = p.svg.getBoundingClientRect(), ratio = r.width / p.svg.width.baseVal.value;
      var x = r.left + (p.ml + (+args.click) * p.pw) * ratio, y = r.top + (p.mt + p.ph / 2) * ratio;
      p.svg.dispatchEvent(new PointerEvent('pointerdown', { clientX: x, clientY: y, buttons: 1, bubbles: true }));
      out.click = { fraction: +args.click, span: g.span, time: g.t, probe: probe([g])[0] };
    }
    if (args.slider !== undefined && g) {
      // As a user drags it: the value, then the input event.
      g.slider.value = Math.round(+args.slider * 1000);
      g.slider.dispatchEvent(new Event('input', { bubbles: true }));
      out.slider = { fraction: +args.slider, span: g.span, time: g.t, probe: probe([g])[0] };
    }
    if (args.speed !== undefined && g) {
      g.speedSelect.value = args.speed;
      g.speedSelect.dispatchEvent(new Event('change', { bubbles: true }));
    }
    if (args.play !== undefined && g) {
      var before = g.t;
      g.playButton.click();
      setTimeout(function () {
        out.play = { before: before, after: g.t, ms: +args.play, playing: g.playing, speed: g.speed };
        g.pause();
        done();
      }, +args.play);
    } else {
      done();
    }
  }

  function start() {
    var errors = window.__saErrors || [];
    var node = document.getElementById('spacearm-data');
    if (!node) return;
    var data = JSON.parse(node.textContent);
    if (data.colors && data.colors.length) COLORS = data.colors;
    var runs = data.runs.map(loadRun);
    var groups = [];
    document.querySelectorAll('.sa-group').forEach(function (root) {
      var spec = data.groups[+root.dataset.group];
      if (spec) groups.push(new Group(root, data, spec, runs));
    });
    window.spacearmGroups = groups;
    testHook(groups, errors);
  }
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start); else start();
})();
