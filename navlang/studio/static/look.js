// Look around a keypose: a rectilinear view of its panorama (drag to turn, wheel to zoom the
// field of view), Street View's arrows towards the next keyposes with images, the landmarks
// seen there outlined, and a box drawn on the view saved as a landmark.
"use strict";
window.Studio = window.Studio || {};
Studio.look = (function () {
  const G = Studio.geometry;
  const canvas = document.getElementById("look-view");
  const over = document.getElementById("look-over");
  const stack = document.getElementById("look-stack");
  const arrows = document.getElementById("look-arrows");
  const message = document.getElementById("look-message");
  const title = document.getElementById("look-title");
  const view = { yaw: 0, pitch: 0, fov: 90, width: canvas.width, height: canvas.height };
  let pano = null, info = null, cropping = false, box = null, rect = null, opening = 0;
  const handlers = { move: () => {}, box: () => {}, leave: () => {}, escape: () => {} };

  function renderView() {
    const ctx = canvas.getContext("2d");
    if (!pano) { ctx.fillStyle = "#222"; ctx.fillRect(0, 0, view.width, view.height); return; }
    const out = ctx.createImageData(view.width, view.height), px = out.data;
    const src = pano.pixels, W = pano.width, H = pano.height;
    for (let y = 0; y < view.height; y++) {
      for (let x = 0; x < view.width; x++) {
        const [u, v] = G.textureCoords(G.viewDirection(x, y, view));
        // Nearest texel (pixel centres at integers: column c has u = (c + 0.5) / W).
        const c = Math.min(W - 1, Math.floor(u * W)), r = Math.min(H - 1, Math.floor(v * H));
        const s = 4 * (r * W + c), t = 4 * (y * view.width + x);
        px[t] = src[s]; px[t + 1] = src[s + 1]; px[t + 2] = src[s + 2]; px[t + 3] = 255;
      }
    }
    ctx.putImageData(out, 0, 0);
  }

  function outline(ctx, points, colour, label) {
    ctx.beginPath();
    let last = null, top = null;
    for (const [u, v] of points) {
      const p = G.viewPixel(G.direction(u, v), view);
      if (p && last && Math.hypot(p[0] - last[0], p[1] - last[1]) < view.width / 2) ctx.lineTo(p[0], p[1]);
      else if (p) ctx.moveTo(p[0], p[1]);
      if (p && (!top || p[1] < top[1])) top = p;
      last = p;
    }
    ctx.strokeStyle = colour; ctx.lineWidth = 2.5; ctx.stroke();
    if (label && top) {
      ctx.font = "bold 14px system-ui, sans-serif";
      ctx.lineWidth = 3; ctx.strokeStyle = "#000"; ctx.strokeText(label, top[0] + 4, top[1] - 6);
      ctx.fillStyle = colour; ctx.fillText(label, top[0] + 4, top[1] - 6);
    }
  }

  function renderOverlay() {
    const ctx = over.getContext("2d");
    ctx.clearRect(0, 0, view.width, view.height);
    if (info && pano) {
      for (const mark of info.landmarks) for (const b of mark.boxes) outline(ctx, G.boxOutline(b, 48), "#ffb000", mark.name);
    }
    if (box) outline(ctx, G.boxOutline(box, 48), "#56b4e9", "new");
    if (rect) {
      ctx.setLineDash([6, 4]); ctx.strokeStyle = "#fff"; ctx.lineWidth = 1.5;
      ctx.strokeRect(rect[0], rect[1], rect[2] - rect[0], rect[3] - rect[1]); ctx.setLineDash([]);
    }
    placeArrows();
  }

  function placeArrows() {
    arrows.replaceChildren();
    if (!info) return;
    for (const n of info.neighbours) {
      // On the floor ahead of the viewer, in the neighbour's direction.
      const probe = { ...view };
      const d = G.viewDirection((view.width - 1) / 2, (view.height - 1) / 2, { ...probe, yaw: n.yaw, pitch: -15 });
      let p = G.viewPixel(d, view);
      const button = document.createElement("button");
      button.type = "button";
      button.className = "arrow";
      button.dataset.node = n.node;
      button.title = "go to keypose " + n.node + " (" + n.distance.toFixed(1) + " m)";
      button.textContent = "▲ " + n.node;
      if (!p || p[0] < 0 || p[0] > view.width) {
        // Out of sight: pin it to the side it is on, so every road stays reachable.
        const right = ((n.yaw - view.yaw) % 360 + 540) % 360 - 180 > 0;
        p = [right ? view.width - 40 : 40, view.height * 0.8];
        button.textContent = (right ? "▶ " : "◀ ") + n.node;
      }
      button.style.left = (100 * p[0] / view.width) + "%";
      button.style.top = (100 * Math.min(p[1], view.height - 20) / view.height) + "%";
      button.addEventListener("click", e => { e.stopPropagation(); handlers.move(n.node); });
      arrows.appendChild(button);
    }
  }

  function render() { renderView(); renderOverlay(); }

  function eventPixel(e) {
    const r = canvas.getBoundingClientRect();
    return [(e.clientX - r.left) * view.width / r.width, (e.clientY - r.top) * view.height / r.height];
  }

  let drag = null, frame = 0;
  function later() { if (!frame) frame = requestAnimationFrame(() => { frame = 0; render(); }); }
  stack.addEventListener("mousedown", e => {
    if (e.target.closest("button")) return;
    drag = { at: eventPixel(e), yaw: view.yaw, pitch: view.pitch };
  });
  window.addEventListener("mousemove", e => {
    if (!drag) return;
    const [x, y] = eventPixel(e);
    if (cropping) {
      rect = [Math.min(drag.at[0], x), Math.min(drag.at[1], y), Math.max(drag.at[0], x), Math.max(drag.at[1], y)];
      renderOverlay();
      return;
    }
    const perPixel = view.fov / view.width;
    view.yaw = drag.yaw - (x - drag.at[0]) * perPixel;
    view.pitch = Math.max(-89, Math.min(89, drag.pitch + (y - drag.at[1]) * perPixel));
    later();
  });
  window.addEventListener("mouseup", () => {
    if (drag && cropping && rect && rect[2] - rect[0] > 3 && rect[3] - rect[1] > 3) {
      box = boxOfRect(rect);
      rect = null;
      renderOverlay();
      handlers.box(box);
    }
    drag = null;
  });
  // The keyboard: arrows turn (10° at a 90° field of view), + and - zoom, Escape leaves
  // drawing a box.
  stack.addEventListener("keydown", e => {
    if (e.target.closest("button")) return;
    const step = 10 * view.fov / 90;
    const keys = {
      ArrowLeft: () => { view.yaw -= step; },
      ArrowRight: () => { view.yaw += step; },
      ArrowUp: () => { view.pitch = Math.min(89, view.pitch + step); },
      ArrowDown: () => { view.pitch = Math.max(-89, view.pitch - step); },
      "+": () => { view.fov = Math.max(20, view.fov / 1.25); },
      "=": () => { view.fov = Math.max(20, view.fov / 1.25); },
      "-": () => { view.fov = Math.min(120, view.fov * 1.25); },
      Escape: () => handlers.escape(),
    };
    if (!(e.key in keys) || e.ctrlKey || e.altKey || e.metaKey) return;
    e.preventDefault();
    keys[e.key]();
    later();
  });
  stack.addEventListener("wheel", e => {
    e.preventDefault();
    view.fov = Math.max(20, Math.min(120, view.fov * Math.exp(e.deltaY * 0.001)));
    later();
  }, { passive: false });

  // A rectangle on the view as a panorama box: the extent of points along its edges.
  function boxOfRect([x0, y0, x1, y1]) {
    const points = [], n = 32;
    for (let i = 0; i <= n; i++) {
      const x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * i / n;
      for (const [px, py] of [[x, y0], [x, y1], [x0, y], [x1, y]]) points.push(G.textureCoords(G.viewDirection(px, py, view)));
    }
    return G.boxOf(points).map(t => Math.round(t * 1e6) / 1e6);
  }

  // The panorama's pixels, or the reason there are none (the server's diagnostic).
  async function panorama(node) {
    try {
      const bitmap = await createImageBitmap(await Studio.api.blob("/api/panorama/" + node + ".jpg"));
      const c = document.createElement("canvas");
      c.width = bitmap.width; c.height = bitmap.height;
      const ctx = c.getContext("2d");
      ctx.drawImage(bitmap, 0, 0);
      return { width: c.width, height: c.height, pixels: ctx.getImageData(0, 0, c.width, c.height).data };
    } catch (e) {
      const d = ((e.data && e.data.diagnostics) || [])[0];
      return { problem: d ? d.severity + "[" + d.code + "] " + d.message : e.message };
    }
  }

  // Opens a keypose; null when another was asked for meanwhile (the last one asked wins, so
  // fast clicks never leave one keypose's panorama under another's name and arrows).
  async function open(node) {
    const mine = ++opening;
    if (!info || info.node !== node) handlers.leave();
    title.textContent = "keypose " + node;
    box = null;
    const found = await Studio.api.get("/api/keyframe/" + node);
    if (mine !== opening) return null;
    const image = found.images ? await panorama(node) : null;
    if (mine !== opening) return null;
    info = found;
    pano = image && !image.problem ? image : null;
    if (!found.images) {
      message.textContent = "keypose " + node + " has no camera images; the arrows lead to the next ones that do";
    } else if (image.problem) {
      message.textContent = "keypose " + node + ": " + image.problem;
    }
    message.hidden = pano !== null;
    render();
    stack.dataset.node = node;
    stack.dataset.ready = "1";
    return info;
  }

  return {
    open,
    view,
    render,
    onMove(f) { handlers.move = f; },
    onBox(f) { handlers.box = f; },
    onLeave(f) { handlers.leave = f; },
    onEscape(f) { handlers.escape = f; },
    setCropping(on) { cropping = on; stack.classList.toggle("cropping", on); if (!on) { box = null; renderOverlay(); } },
    current() { return info; },
    clearBox() { box = null; renderOverlay(); },
  };
})();
