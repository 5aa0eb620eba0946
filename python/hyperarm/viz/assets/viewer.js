
'use strict';
(function () {
  var D = JSON.parse(document.getElementById('data').textContent);
  var P = D.npoints, M = D.nodes;
  var canvas = document.getElementById('view');
  var ctx = canvas.getContext('2d');
  var slider = document.getElementById('slider');
  var playBtn = document.getElementById('play');
  var readout = document.getElementById('readout');
  var persp = document.getElementById('persp');
  var trail = document.getElementById('trail');
  var speed = document.getElementById('speed');
  var SEG = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd',
             '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];
  document.getElementById('arm').textContent =
    D.arm + ', ' + M + ' nodes';

  // bounding box of everything drawn
  var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  function grow(a) {
    for (var i = 0; i + 2 < a.length; i += 3) {
      for (var k = 0; k < 3; k++) {
        var v = a[i + k];
        if (v === null) { continue; }
        if (v < lo[k]) { lo[k] = v; }
        if (v > hi[k]) { hi[k] = v; }
      }
    }
  }
  grow(D.points); grow(D.targets); grow(D.base);
  D.obstacles.forEach(grow);
  grow(D.cloud);
  function extent() {
    return Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-3);
  }
  // grid spacing: 1, 2 or 5 times a power of ten, about size / 8
  var raw = extent() / 8, p10 = Math.pow(10, Math.floor(Math.log10(raw)));
  var step = [1, 2, 5, 10].map(function (f) { return f * p10; })
    .filter(function (s) { return s >= raw; })[0];
  var b0 = D.base;  // the x/y/z axes drawn at the base, one grid step long, fit in the view
  grow([b0[0] + step, b0[1], b0[2], b0[0], b0[1] + step, b0[2], b0[0], b0[1], b0[2] + step]);
  var center = [0, 1, 2].map(function (k) { return (lo[k] + hi[k]) / 2; });
  var size = extent();

  var view = {};
  function resetView() {
    // the view of configurations.png (matplotlib azim = -58 deg, elev = 22 deg)
    view.yaw = -0.56; view.pitch = 0.38; view.zoom = 1; view.pan = [0, 0];
  }
  resetView();

  var W = 0, H = 0, dpr = 1;
  function resize() {
    dpr = window.devicePixelRatio || 1;
    W = canvas.clientWidth || 800; H = canvas.clientHeight || 500;
    canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr);
  }

  // world (x, y, z up) -> screen; returns [sx, sy, depth]
  function project(x, y, z) {
    x -= center[0]; y -= center[1]; z -= center[2];
    var cy = Math.cos(view.yaw), sy = Math.sin(view.yaw);
    var cp = Math.cos(view.pitch), sp = Math.sin(view.pitch);
    var right = cy * x - sy * y;
    var fwd = sy * x + cy * y;          // away from the viewer before the elevation
    var up = cp * z + sp * fwd;         // camera raised by view.pitch, looking down
    var depth = cp * fwd - sp * z;
    var s = 0.7 * Math.min(W, H) / size * view.zoom;
    if (persp.checked) {  // the camera 3 sizes from the centre
      var dist = 3 * size;
      s *= dist / Math.max(dist + depth, 0.05 * size);
    }
    return [W / 2 + view.pan[0] + s * right, H / 2 + view.pan[1] - s * up, depth];
  }
  function pt(a, i) { return project(a[3 * i], a[3 * i + 1], a[3 * i + 2]); }

  function polyline(a, off, n, color, width, dash) {
    ctx.beginPath();
    var started = false;
    for (var i = 0; i < n; i++) {
      var j = off + 3 * i;
      if (a[j] === null) { started = false; continue; }
      var q = project(a[j], a[j + 1], a[j + 2]);
      if (started) { ctx.lineTo(q[0], q[1]); } else { ctx.moveTo(q[0], q[1]); started = true; }
    }
    ctx.strokeStyle = color; ctx.lineWidth = width; ctx.setLineDash(dash || []);
    ctx.stroke(); ctx.setLineDash([]);
  }
  function dot(q, r, fill, stroke) {
    ctx.beginPath(); ctx.arc(q[0], q[1], r, 0, 2 * Math.PI);
    if (fill) { ctx.fillStyle = fill; ctx.fill(); }
    if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 1.5; ctx.stroke(); }
  }
  function square(q, r, fill, stroke) {
    ctx.beginPath(); ctx.rect(q[0] - r, q[1] - r, 2 * r, 2 * r);
    ctx.fillStyle = fill; ctx.fill(); ctx.strokeStyle = stroke; ctx.lineWidth = 2; ctx.stroke();
  }
  function text(q, s, color) {
    ctx.fillStyle = color; ctx.font = '12px system-ui, sans-serif'; ctx.fillText(s, q[0], q[1]);
  }

  function drawGrid() {
    var z = D.base[2];
    var x0 = Math.floor(lo[0] / step) * step, x1 = Math.ceil(hi[0] / step) * step;
    var y0 = Math.floor(lo[1] / step) * step, y1 = Math.ceil(hi[1] / step) * step;
    var k, n = 0;
    for (k = x0; k <= x1 + 1e-9 && n < 200; k += step, n++) {
      polyline([k, y0, z, k, y1, z], 0, 2, '#e6e6e6', 1);
    }
    for (k = y0, n = 0; k <= y1 + 1e-9 && n < 200; k += step, n++) {
      polyline([x0, k, z, x1, k, z], 0, 2, '#e6e6e6', 1);
    }
    var b = D.base, L = step;
    var axes = [[L, 0, 0, '#d62728', 'x'], [0, L, 0, '#2ca02c', 'y'], [0, 0, L, '#1f77b4', 'z']];
    axes.forEach(function (a) {
      polyline([b[0], b[1], b[2], b[0] + a[0], b[1] + a[1], b[2] + a[2]], 0, 2, a[3], 2);
      text(project(b[0] + 1.1 * a[0], b[1] + 1.1 * a[1], b[2] + 1.1 * a[2]), a[4], a[3]);
    });
  }

  function fmt(v, unit, scale, digits) {
    if (v === null || v === undefined) { return 'n/a'; }
    return (v * scale).toExponential(digits === undefined ? 2 : digits) + ' ' + unit;
  }
  function vec(a, i) {
    return '[' + [0, 1, 2].map(function (k) {
      var v = a[3 * i + k];
      return v === null ? 'n/a' : v.toFixed(4);
    }).join(', ') + '] m';
  }

  // viridis at 0, 0.25, 0.5, 0.75, 1
  var VIRIDIS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function viridis(v) {
    var x = Math.min(Math.max(v, 0), 1) * 4, i = Math.min(Math.floor(x), 3), f = x - i;
    var c = VIRIDIS[i], d = VIRIDIS[i + 1];
    return 'rgb(' + [0, 1, 2].map(function (k) {
      return Math.round(c[k] + f * (d[k] - c[k]));
    }).join(',') + ')';
  }
  var cloudColors = D.cloud_values.map(viridis);
  // the cloud: one dot per point, far ones first; returns the dots drawn
  function drawCloud() {
    var n = D.cloud_values.length, q = [], i;
    for (i = 0; i < n; i++) { q.push(pt(D.cloud, i).concat([i])); }
    q.sort(function (a, b) { return b[2] - a[2]; });
    ctx.globalAlpha = 0.6;
    for (i = 0; i < n; i++) {
      ctx.fillStyle = cloudColors[q[i][3]];
      ctx.fillRect(q[i][0] - 1.5, q[i][1] - 1.5, 3, 3);
    }
    ctx.globalAlpha = 1;
    return n;
  }
  function cloudLegend(y) {
    if (!D.cloud_values.length) { return; }
    for (var k = 0; k <= 20; k++) {
      ctx.fillStyle = viridis(k / 20); ctx.fillRect(12 + 6 * k, y, 6, 8);
    }
    text([12 + 6 * 21 + 6, y + 8], 'dots: ' + D.cloud_values.length + ' points, colour: ' +
      D.cloud_label + ' 0..1', '#666');
  }

  var frames = 0, node = 0;
  function draw() {
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, W, H);
    ctx.lineCap = 'round'; ctx.lineJoin = 'round';
    drawGrid();
    document.body.dataset.cloud = String(drawCloud());
    D.obstacles.forEach(function (ln) {
      polyline(ln, 0, ln.length / 3, 'rgba(214,39,40,0.55)', 1);
    });
    polyline(D.targets, 0, M, '#444', 1.3, [6, 5]);
    var off = 3 * P * node;
    if (trail.checked && node > 0) {
      var tr = [];
      for (var i = 0; i <= node; i++) {
        var j = 3 * P * i + 3 * (P - 1);
        tr.push(D.points[j], D.points[j + 1], D.points[j + 2]);
      }
      polyline(tr, 0, node + 1, 'rgba(148,103,189,0.8)', 1.5);
    }
    for (var s = 0; s < D.segments; s++) {
      var a = D.starts[s], b = D.starts[s + 1];
      polyline(D.points, off + 3 * a, b - a + 1, SEG[s % SEG.length], 3.5);
    }
    var cur = D.points.slice(off, off + 3 * P);
    for (var k = 0; k < P - 1; k++) {
      var q = pt(cur, k);
      var seg = 0;
      while (seg + 1 < D.segments && k >= D.starts[seg + 1]) { seg++; }
      if (D.starts.indexOf(k) >= 0 && k > 0) {
        square(q, 4.5, '#fff', SEG[seg % SEG.length]);
      } else {
        dot(q, 3, SEG[seg % SEG.length]);
      }
    }
    var ee = pt(cur, P - 1);
    dot(ee, 5, '#000');
    var tq = pt(D.targets, node);
    dot(tq, 7, null, '#d62728');
    ctx.beginPath(); ctx.moveTo(tq[0] - 9, tq[1]); ctx.lineTo(tq[0] + 9, tq[1]);
    ctx.moveTo(tq[0], tq[1] - 9); ctx.lineTo(tq[0], tq[1] + 9);
    ctx.strokeStyle = '#d62728'; ctx.lineWidth = 1.2; ctx.stroke();
    var bq = pt(D.base, 0);
    ctx.beginPath(); ctx.moveTo(bq[0], bq[1] - 2); ctx.lineTo(bq[0] - 8, bq[1] + 10);
    ctx.lineTo(bq[0] + 8, bq[1] + 10); ctx.closePath(); ctx.fillStyle = '#000'; ctx.fill();
    text([12, 20], 'grid ' + step.toPrecision(2) + ' m', '#888');
    // legend
    var y = 40;
    text([12, y], 'red cross: target   black dot: end effector   squares: segment ends', '#666');
    for (s = 0; s < D.segments; s++) {
      ctx.fillStyle = SEG[s % SEG.length]; ctx.fillRect(12 + 22 * s, y + 10, 16, 6);
    }
    text([14 + 22 * D.segments, y + 18], 'segments 1..' + D.segments, '#666');
    cloudLegend(y + 30);
    frames++;
    document.body.dataset.rendered = String(frames);
    document.body.dataset.node = String(node);
    updateReadout();
  }

  function updateReadout() {
    var i = node, lines = [];
    var head = 'node ' + D.node_ids[i] + '  (' + (i + 1) + ' of ' + M + ')';
    if (D.t) { head += '   t = ' + (D.t[i] === null ? 'n/a' : D.t[i].toFixed(3) + ' s'); }
    lines.push(head);
    lines.push('target       ' + vec(D.targets, i));
    lines.push('end effector ' + vec(D.points, P * i + P - 1));
    var errs = [];
    if (D.pos_err) { errs.push('position error ' + fmt(D.pos_err[i], 'mm', 1e3)); }
    if (D.dir_err) { errs.push('direction error ' + fmt(D.dir_err[i], 'deg', 180 / Math.PI)); }
    if (errs.length) { lines.push(errs.join('   ')); }
    readout.textContent = lines.join('\n');
  }

  function redraw() { draw(); }
  function setNode(i) {
    node = Math.max(0, Math.min(M - 1, i | 0));
    slider.value = String(node);
    draw();
  }

  var playing = false, timer = null;
  function setPlaying(on) {
    if (timer !== null) { window.clearInterval(timer); timer = null; }
    playing = on && M > 1;
    playBtn.innerHTML = playing ? '&#10074;&#10074; pause' : '&#9654; play';
    if (playing) {
      timer = window.setInterval(function () {
        setNode(node + 1 >= M ? 0 : node + 1);
      }, 1000 / Number(speed.value));
    }
  }
  speed.addEventListener('change', function () { if (playing) { setPlaying(true); } });

  slider.max = String(M - 1);
  slider.addEventListener('input', function () { setNode(Number(slider.value)); });
  playBtn.addEventListener('click', function () { setPlaying(!playing); });
  persp.addEventListener('change', redraw);
  trail.addEventListener('change', redraw);

  var drag = null;
  canvas.addEventListener('pointerdown', function (e) {
    drag = {x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 1 || e.button === 2};
    try { canvas.setPointerCapture(e.pointerId); } catch (err) { /* not an active pointer */ }
    canvas.style.cursor = 'grabbing';
  });
  canvas.addEventListener('pointermove', function (e) {
    if (!drag) { return; }
    var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      view.pan[0] += dx; view.pan[1] += dy;
    } else {
      view.yaw += 0.01 * dx;
      view.pitch = Math.max(-1.55, Math.min(1.55, view.pitch + 0.01 * dy));
    }
    redraw();
  });
  function endDrag() { drag = null; canvas.style.cursor = 'grab'; }
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', endDrag);
  canvas.addEventListener('contextmenu', function (e) { e.preventDefault(); });
  canvas.addEventListener('wheel', function (e) {
    e.preventDefault();
    view.zoom = Math.max(0.05, Math.min(50, view.zoom * Math.exp(-0.0015 * e.deltaY)));
    redraw();
  }, {passive: false});
  canvas.addEventListener('dblclick', function () { resetView(); redraw(); });
  document.addEventListener('keydown', function (e) {
    if (e.target && e.target.tagName === 'SELECT') { return; }
    if (e.key === 'ArrowRight') { setNode(node + 1); e.preventDefault(); }
    else if (e.key === 'ArrowLeft') { setNode(node - 1); e.preventDefault(); }
    else if (e.key === ' ') { setPlaying(!playing); e.preventDefault(); }
  });
  window.addEventListener('resize', function () { resize(); redraw(); });

  var m = /node=(\d+)/.exec(window.location.hash);
  node = m ? Math.max(0, Math.min(M - 1, Number(m[1]))) : 0;
  slider.value = String(node);
  resize();
  draw();
  if (/play/.test(window.location.hash)) { setPlaying(true); }
})();
