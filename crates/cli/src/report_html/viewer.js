// The arm in motion: plays the runs embedded in #spacearm-data in the groups of the page.
// Hand-written, no dependency. The drawing knows points, links, joints and bodies only (see
// spacearm_plot::animation), so any chain and, with three coordinates, three orthographic
// views need no change here.
(function () {
  'use strict';
  var SVG = 'http://www.w3.org/2000/svg';
  var COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b'];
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
      return [{ h: 0, v: 2, name: 'front (x–z)' }, { h: 1, v: 2, name: 'side (y–z)' }, { h: 0, v: 1, name: 'top (x–y)' }];
    }
    return [{ h: 0, v: 1, name: 'plane of the arm (x–y)' }];
  }

  // World bounds of the runs along axes h and v, padded, as [hmin, hmax, vmin, vmax].
  function bounds(runs, view) {
    var b = [Infinity, -Infinity, Infinity, -Infinity];
    function add(xs, ys) {
      for (var i = 0; i < xs.length; i++) {
        b[0] = Math.min(b[0], xs[i]); b[1] = Math.max(b[1], xs[i]);
        b[2] = Math.min(b[2], ys[i]); b[3] = Math.max(b[3], ys[i]);
      }
    }
    runs.forEach(function (r) {
      r.points.forEach(function (p) { add(p[view.h], p[view.v]); });
      add(r.desired[view.h], r.desired[view.v]);
    });
    var pad = 0.08 * Math.max(b[1] - b[0], b[3] - b[2], 0.1);
    return [b[0] - pad, b[1] + pad, b[2] - pad, b[3] + pad];
  }

  // An arm view: world to pixel with equal scale, centred.
  function ArmView(parent, run, view, world, w, h) {
    this.run = run; this.view = view; this.w = w; this.h = h;
    var s = Math.min(w / (world[1] - world[0]), (h - 18) / (world[3] - world[2]));
    this.map = { s: s, hmin: world[0], vmax: world[3],
      ox: (w - s * (world[1] - world[0])) / 2, oy: 18 + (h - 18 - s * (world[3] - world[2])) / 2 };
    var svg = this.svg = el('svg', { width: w, height: h, viewBox: '0 0 ' + w + ' ' + h, class: 'sa-arm' }, parent);
    el('rect', { x: 0, y: 0, width: w, height: h, class: 'sa-bg' }, svg);
    var label = el('text', { x: 6, y: 13, class: 'sa-label' }, svg);
    label.textContent = view.name;
    this.state = el('text', { x: w - 6, y: 13, class: 'sa-label sa-state', 'text-anchor': 'end' }, svg);
    this.scaleBar(svg);
    var d = run.desired, self = this, pts = [];
    for (var k = 0; k < run.n; k++) pts.push(this.px(d[view.h][k], d[view.v][k]).join(','));
    el('polyline', { points: pts.join(' '), class: 'sa-desired' }, svg);
    this.trace = el('polyline', { points: '', class: 'sa-trace' }, svg);
    var sk = run.src.skeleton;
    this.bodies = sk.bodies.map(function () { return el('polygon', { class: 'sa-body' }, svg); });
    this.anchors = sk.anchors.map(function () { return el('path', { class: 'sa-ground' }, svg); });
    this.mounts = sk.mounts.map(function () { return el('line', { class: 'sa-mount' }, svg); });
    this.links = sk.links.map(function () { return el('line', { class: 'sa-link' }, svg); });
    this.joints = sk.joints.map(function () { return el('circle', { r: 5, class: 'sa-joint' }, svg); });
    this.target = el('circle', { r: 4, class: 'sa-target' }, svg);
    this.ee = el('circle', { r: 4.5, class: 'sa-ee' }, svg);
    this.tracePts = [];
    for (k = 0; k < run.n; k++) {
      var p = run.points[sk.ee];
      this.tracePts.push(self.px(p[view.h][k], p[view.v][k]).join(','));
    }
  }
  ArmView.prototype.px = function (x, y) {
    var m = this.map;
    return [m.ox + (x - m.hmin) * m.s, m.oy + (m.vmax - y) * m.s];
  };
  ArmView.prototype.scaleBar = function (svg) {
    var max = 0.3 * this.w / this.map.s, len = Math.pow(10, Math.floor(Math.log10(max)));
    if (5 * len <= max) len *= 5; else if (2 * len <= max) len *= 2;
    var x = 10, y = this.h - 10, L = len * this.map.s;
    el('line', { x1: x, y1: y, x2: x + L, y2: y, class: 'sa-scale' }, svg);
    var t = el('text', { x: x + L + 4, y: y + 4, class: 'sa-label' }, svg);
    t.textContent = len + ' m';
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

  function niceStep(span, n) {
    var raw = span / n, p = Math.pow(10, Math.floor(Math.log10(raw))), f = raw / p;
    return p * (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10);
  }

  // A time plot with a cursor; pressing or dragging on it sets the group's time.
  function Plot(parent, plot, times, span, w, release, group) {
    var h = 104, ml = 48, mr = 8, mt = 16, mb = 18;
    this.span = span; this.ml = ml; this.pw = w - ml - mr; this.mt = mt; this.ph = h - mt - mb;
    var svg = this.svg = el('svg', { width: w, height: h, viewBox: '0 0 ' + w + ' ' + h, class: 'sa-plot' }, parent);
    svg.dataset.plot = plot.id;
    var lo = Infinity, hi = -Infinity;
    plot.lines.forEach(function (l) { for (var i = 0; i < l.v.length; i++) { lo = Math.min(lo, l.v[i]); hi = Math.max(hi, l.v[i]); } });
    if (!(hi > lo)) { lo -= 1; hi += 1; }
    var pad = 0.05 * (hi - lo); lo -= pad; hi += pad;
    var self = this;
    var X = function (t) { return ml + (t - span[0]) / (span[1] - span[0]) * self.pw; };
    var Y = function (v) { return mt + (hi - v) / (hi - lo) * self.ph; };
    this.X = X;
    el('rect', { x: ml, y: mt, width: this.pw, height: this.ph, class: 'sa-bg' }, svg);
    var step = niceStep(hi - lo, 3);
    for (var v = Math.ceil(lo / step) * step; v <= hi; v += step) {
      el('line', { x1: ml, x2: ml + this.pw, y1: Y(v), y2: Y(v), class: 'sa-grid' }, svg);
      var lab = el('text', { x: ml - 4, y: Y(v) + 4, class: 'sa-tick', 'text-anchor': 'end' }, svg);
      lab.textContent = Math.abs(v) < step / 1e6 ? '0' : v.toFixed(Math.max(0, -Math.floor(Math.log10(step) + 1e-9)));
    }
    var ts = niceStep(span[1] - span[0], 5);
    for (var t = Math.ceil(span[0] / ts) * ts; t <= span[1] + 1e-9; t += ts) {
      var tl = el('text', { x: X(t), y: h - 5, class: 'sa-tick', 'text-anchor': 'middle' }, svg);
      tl.textContent = +t.toPrecision(4);
    }
    if (release !== null) el('line', { x1: X(release), x2: X(release), y1: mt, y2: mt + this.ph, class: 'sa-release' }, svg);
    var title = el('text', { x: ml + 4, y: 12, class: 'sa-label' }, svg);
    title.textContent = plot.label + (plot.lines.length > 1 ? '   ' : '');
    plot.lines.forEach(function (l, i) {
      var pts = [];
      for (var k = 0; k < l.v.length; k++) pts.push(X(times[k]).toFixed(1) + ',' + Y(l.v[k]).toFixed(1));
      el('polyline', { points: pts.join(' '), class: 'sa-line', stroke: COLORS[i % COLORS.length] }, svg);
      if (plot.lines.length > 1) {
        var key = el('tspan', { fill: COLORS[i % COLORS.length] }, title);
        key.textContent = ' ■ ' + l.label;
      }
    });
    this.cursor = el('line', { y1: mt, y2: mt + this.ph, class: 'sa-cursor' }, svg);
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
    var vs = views(this.runs[0].src.dims);
    var worlds = vs.map(function (v) { return bounds(self.runs, v); });
    this.columns = this.runs.map(function (run) {
      var col = html('div', 'sa-col', self.cols);
      col.style.width = w + 'px';
      html('h4', '', col, run.src.title);
      html('div', 'sa-name', col, run.src.name);
      // A spatial arm: three orthographic views, two to a row.
      var box = html('div', 'sa-views', col), vw = vs.length > 1 ? Math.floor(w / 2) - 4 : w;
      var arms = vs.map(function (v, i) { return new ArmView(box, run, v, worlds[i], vw, vs.length > 1 ? vw : armH); });
      var plots = run.plots.map(function (p) {
        return new Plot(col, p, run.t, self.span, w, run.src.release, self);
      });
      return { run: run, arms: arms, plots: plots, k: 0 };
    });
    this.setTime(this.t);
  };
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

  // Test hook: #test&focus=0&t=1,2.5&click=0.25&play=1000 shows only group 0, probes the drawn end effector at those times
  // in every group, presses the first plot of the first group at that fraction of its width,
  // plays for that many ms; results as JSON in the text of a new element with id sa-test.
  function probe(groups) {
    return groups.map(function (g) {
      return g.columns.map(function (c) {
        var views = c.arms.map(function (a) {
          var r = a.svg.getBoundingClientRect(), e = a.ee.getBoundingClientRect();
          return { h: a.view.h, v: a.view.v, ee: [e.left + e.width / 2, e.top + e.height / 2],
            map: { left: r.left, top: r.top, ratio: r.width / a.w, s: a.map.s, hmin: a.map.hmin, vmax: a.map.vmax, ox: a.map.ox, oy: a.map.oy } };
        });
        return { run: c.run.src.name, k: c.k, row: c.k * c.run.src.stride, t: c.run.t[c.k], time: g.t,
          ee: views[0].ee, map: views[0].map, views: views };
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
