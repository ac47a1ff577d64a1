// The map panel: occupancy map, roadmap, keyposes and landmarks on one canvas, the compiled
// path on another above it (so a new path redraws only its own layer), in navlang render's
// palette. Plane metres (u right, v up the page) map to canvas pixels by `scale` and `offset`.
"use strict";
window.Studio = window.Studio || {};
Studio.map = (function () {
  const base = document.getElementById("map-base");
  const over = document.getElementById("map-path");
  const stack = document.getElementById("map-stack");
  const tip = document.getElementById("map-tip");
  let data = null, image = null, path = null, current = null, seen = new Set();
  let scale = 20, ox = 0, oy = 0;
  const handlers = { pick: () => {} };

  function toPx(u, v) { return [ox + u * scale, oy - v * scale]; }
  function toPlane(x, y) { return [(x - ox) / scale, (oy - y) / scale]; }

  function fit() {
    const xs = [], ys = [];
    for (let i = 0; i < data.nodes.length; i += 2) { xs.push(data.nodes[i]); ys.push(data.nodes[i + 1]); }
    if (!xs.length) { xs.push(0); ys.push(0); }
    let u0 = Math.min(...xs) - 1, u1 = Math.max(...xs) + 1, v0 = Math.min(...ys) - 1, v1 = Math.max(...ys) + 1;
    const w = stack.clientWidth, h = stack.clientHeight;
    scale = Math.min(w / (u1 - u0), h / (v1 - v0));
    ox = (w - (u1 - u0) * scale) / 2 - u0 * scale;
    oy = (h + (v1 - v0) * scale) / 2 + v0 * scale;
  }

  function sized(canvas) {
    const w = stack.clientWidth, h = stack.clientHeight;
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    const ctx = canvas.getContext("2d");
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, w, h);
    return ctx;
  }

  function drawBase() {
    if (!data) return;
    const ctx = sized(base), c = data.colours;
    ctx.fillStyle = c.background;
    ctx.fillRect(0, 0, base.width, base.height);
    if (image && data.map) {
      const [[a, b, e], [cc, d, f]] = data.map.affine;
      // Image pixel (x, y) has its centre at (x + 0.5, y + 0.5) in canvas image space.
      ctx.save();
      ctx.setTransform(scale * a, -scale * cc, scale * b, -scale * d,
        ox + scale * (e - 0.5 * a - 0.5 * b), oy - scale * (f - 0.5 * cc - 0.5 * d));
      ctx.imageSmoothingEnabled = false;
      ctx.drawImage(image, 0, 0);
      ctx.restore();
    }
    const n = data.nodes, edges = data.edges;
    for (const kind of [0, 1]) {
      ctx.beginPath();
      for (let k = 0; k < data.pose_graph.length; k++) {
        if ((data.pose_graph[k] === 1) !== (kind === 1)) continue;
        const i = edges[2 * k], j = edges[2 * k + 1];
        ctx.moveTo(ox + n[2 * i] * scale, oy - n[2 * i + 1] * scale);
        ctx.lineTo(ox + n[2 * j] * scale, oy - n[2 * j + 1] * scale);
      }
      ctx.strokeStyle = kind === 1 ? c.pose_graph_edge : c.added_edge;
      ctx.lineWidth = kind === 1 ? 1.6 : 1.2;
      ctx.setLineDash(kind === 1 ? [] : [5, 3]);
      ctx.stroke();
    }
    ctx.setLineDash([]);
    ctx.fillStyle = c.node;
    const r = n.length > 20000 ? 0.8 : 2.2;
    for (let i = 0; i < n.length; i += 2) {
      ctx.fillRect(ox + n[i] * scale - r, oy - n[i + 1] * scale - r, 2 * r, 2 * r);
    }
    // Keyposes with camera images: rings, as places one can look around.
    ctx.strokeStyle = "#0072b2";
    ctx.lineWidth = 1.5;
    const index = indexOf();
    for (const id of data.keyframes) {
      const i = index.get(id);
      const [x, y] = toPx(n[2 * i], n[2 * i + 1]);
      ctx.beginPath(); ctx.arc(x, y, 9, 0, 2 * Math.PI); ctx.stroke();
    }
    for (const mark of data.landmarks) {
      const [x, y] = toPx(mark.at[0], mark.at[1]), s = 5 * Math.SQRT2;
      ctx.beginPath();
      ctx.moveTo(x, y - s); ctx.lineTo(x + s, y); ctx.lineTo(x, y + s); ctx.lineTo(x - s, y); ctx.closePath();
      ctx.fillStyle = seen.has(mark.name) ? "#d55e00" : c.landmark;
      ctx.fill();
      ctx.strokeStyle = c.background; ctx.lineWidth = 1; ctx.stroke();
      ctx.font = "12px system-ui, sans-serif";
      ctx.lineWidth = 3; ctx.strokeStyle = c.background;
      ctx.strokeText(mark.name, x + 8, y - 6);
      ctx.fillStyle = c.landmark;
      ctx.fillText(mark.name, x + 8, y - 6);
    }
  }

  let cachedIndex = null;
  function indexOf() {
    if (!cachedIndex) { cachedIndex = new Map(); data.ids.forEach((id, i) => cachedIndex.set(id, i)); }
    return cachedIndex;
  }

  function drawPath() {
    if (!data) return;
    const ctx = sized(over);
    if (current !== null) {
      const i = indexOf().get(current);
      if (i !== undefined) {
        const [x, y] = toPx(data.nodes[2 * i], data.nodes[2 * i + 1]);
        ctx.beginPath(); ctx.arc(x, y, 9, 0, 2 * Math.PI);
        ctx.fillStyle = "rgba(213, 94, 0, 0.35)"; ctx.fill();
      }
    }
    if (!path) return;
    // What the program avoids: render's dashed rings.
    ctx.setLineDash([6, 4]); ctx.lineWidth = 2; ctx.strokeStyle = data.colours.avoided;
    for (const ring of path.avoided) {
      const [x, y] = toPx(ring.at[0], ring.at[1]);
      ctx.beginPath(); ctx.arc(x, y, ring.radius * scale, 0, 2 * Math.PI); ctx.stroke();
    }
    ctx.setLineDash([]);
    ctx.lineCap = "round"; ctx.lineJoin = "round"; ctx.lineWidth = 4.5;
    // An edge driven again is drawn beside the earlier passes (render's lanes, 6 px apart, to
    // the left of the way it is driven), so a later command does not hide an earlier one.
    const lanes = new Map();
    for (const s of path.segments) {
      if (s.end === s.start || !s.colour) continue;
      ctx.beginPath();
      for (let k = s.start; k < s.end; k++) {
        const a = path.nodes[k], b = path.nodes[k + 1], key = a < b ? a + ":" + b : b + ":" + a;
        const lane = lanes.get(key) || 0;
        lanes.set(key, lane + 1);
        const [x0, y0] = toPx(path.points[k][0], path.points[k][1]);
        const [x1, y1] = toPx(path.points[k + 1][0], path.points[k + 1][1]);
        const length = Math.hypot(x1 - x0, y1 - y0) || 1, side = 6 * lane;
        const dx = (y1 - y0) / length * side, dy = -(x1 - x0) / length * side;
        ctx.moveTo(x0 + dx, y0 + dy); ctx.lineTo(x1 + dx, y1 + dy);
      }
      ctx.strokeStyle = s.colour;
      ctx.stroke();
    }
    if (path.points.length) {
      const [sx, sy] = toPx(...path.points[0]);
      ctx.beginPath(); ctx.arc(sx, sy, 8, 0, 2 * Math.PI);
      ctx.fillStyle = data.colours.background; ctx.fill();
      ctx.lineWidth = 2; ctx.strokeStyle = data.colours.text; ctx.stroke();
      const [ex, ey] = toPx(...path.points[path.points.length - 1]);
      ctx.fillStyle = data.colours.text; ctx.fillRect(ex - 6.5, ey - 6.5, 13, 13);
    }
  }

  function nearest(x, y, radius) {
    let best = -1, bestD = radius * radius;
    const n = data.nodes;
    for (let i = 0; i < n.length; i += 2) {
      const dx = ox + n[i] * scale - x, dy = oy - n[i + 1] * scale - y, d = dx * dx + dy * dy;
      if (d < bestD) { bestD = d; best = i / 2; }
    }
    return best;
  }

  let drag = null;
  stack.addEventListener("mousedown", e => { drag = { x: e.clientX, y: e.clientY, moved: false }; });
  window.addEventListener("mouseup", e => {
    if (drag && !drag.moved && data) {
      const r = stack.getBoundingClientRect(), i = nearest(e.clientX - r.left, e.clientY - r.top, 10);
      if (i >= 0 && e.target.closest("#map-stack")) handlers.pick(data.ids[i]);
    }
    drag = null;
  });
  stack.addEventListener("mousemove", e => {
    const r = stack.getBoundingClientRect(), x = e.clientX - r.left, y = e.clientY - r.top;
    if (drag) {
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 2) drag.moved = true;
      if (drag.moved) { ox += dx; oy += dy; drag.x = e.clientX; drag.y = e.clientY; redraw(); }
      return;
    }
    if (!data) return;
    const i = nearest(x, y, 8);
    if (i < 0) { tip.hidden = true; return; }
    const id = data.ids[i], marks = data.landmarks.filter(m => m.node === id).map(m => m.name);
    tip.textContent = "node " + id + (marks.length ? " · " + marks.join(", ") : "") +
      (data.keyframes.includes(id) ? " · images" : "");
    tip.style.left = (x + 12) + "px"; tip.style.top = (y + 12) + "px"; tip.hidden = false;
  });
  stack.addEventListener("mouseleave", () => { tip.hidden = true; });
  stack.addEventListener("wheel", e => {
    e.preventDefault();
    const r = stack.getBoundingClientRect(), x = e.clientX - r.left, y = e.clientY - r.top;
    const [u, v] = toPlane(x, y), k = Math.exp(-e.deltaY * 0.0015);
    scale = Math.max(0.05, Math.min(2000, scale * k));
    ox = x - u * scale; oy = y + v * scale;
    redraw();
  }, { passive: false });
  window.addEventListener("resize", () => redraw());

  function redraw() { drawBase(); drawPath(); }

  async function load(payload, imageUrl) {
    data = payload; cachedIndex = null;
    image = null;
    if (payload.map) {
      image = new Image();
      image.src = imageUrl;
      await image.decode().catch(() => { image = null; });
    }
    fit();
    redraw();
  }

  return {
    load,
    setPath(p) { path = p; drawPath(); },
    setCurrent(node, names) { current = node; seen = new Set(names || []); redraw(); },
    onPick(f) { handlers.pick = f; },
    landmarks() { return data ? data.landmarks : []; },
    keyframes() { return data ? data.keyframes : []; },
    nodePlane(id) { const i = indexOf().get(id); return i === undefined ? null : [data.nodes[2 * i], data.nodes[2 * i + 1]]; },
    canvasPixel(id) { const p = this.nodePlane(id); return p ? toPx(p[0], p[1]) : null; },
  };
})();
