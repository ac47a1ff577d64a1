// The panorama geometry of navlang/pano/sphere.py and navlang/pano/view.py, for drawing in the
// browser: directions in camera-0 coordinates (x right, y down, z forward), texture
// coordinates (u, v) by the paper's θ = vπ, φ = π(2u − 1). A browser test compares these
// numbers with the Python ones, so the two cannot drift apart.
"use strict";
window.Studio = window.Studio || {};
Studio.geometry = (function () {
  const rad = Math.PI / 180;

  function focal(fov, width) { return (width / 2) / Math.tan(fov * rad / 2); }

  // view.py view_directions for one pixel (pixel centres at integers).
  function viewDirection(x, y, view) {
    const f = focal(view.fov, view.width);
    let rx = (x - (view.width - 1) / 2) / f, ry = (y - (view.height - 1) / 2) / f, rz = 1;
    const n = Math.hypot(rx, ry, rz);
    rx /= n; ry /= n; rz /= n;
    const a = view.yaw * rad, b = view.pitch * rad;
    const tx = rx, ty = Math.cos(b) * ry - Math.sin(b) * rz, tz = Math.sin(b) * ry + Math.cos(b) * rz;
    return [Math.cos(a) * tx + Math.sin(a) * tz, ty, -Math.sin(a) * tx + Math.cos(a) * tz];
  }

  // The view pixel a direction lands on, or null behind the viewer.
  function viewPixel(d, view) {
    const a = view.yaw * rad, b = view.pitch * rad;
    // Undo the yaw turn, then the pitch tilt (both rotations: the inverse is the transpose).
    const tx = Math.cos(a) * d[0] - Math.sin(a) * d[2], ty = d[1], tz = Math.sin(a) * d[0] + Math.cos(a) * d[2];
    const rx = tx, ry = Math.cos(b) * ty + Math.sin(b) * tz, rz = -Math.sin(b) * ty + Math.cos(b) * tz;
    if (rz <= 1e-6) return null;
    const f = focal(view.fov, view.width);
    return [rx / rz * f + (view.width - 1) / 2, ry / rz * f + (view.height - 1) / 2];
  }

  // sphere.py texture_coords.
  function textureCoords(d) {
    const n = Math.hypot(d[0], d[1], d[2]);
    const v = Math.acos(Math.max(-1, Math.min(1, -d[1] / n))) / Math.PI;
    const phi = Math.atan2(-d[2], d[0]);
    let u = ((phi / Math.PI + 1) / 2) % 1;
    if (u < 0) u += 1;
    return [u, v];
  }

  // sphere.py directions.
  function direction(u, v) {
    const theta = v * Math.PI, phi = Math.PI * (2 * u - 1), s = Math.sin(theta);
    return [s * Math.cos(phi), -Math.cos(theta), -Math.sin(phi) * s];
  }

  // The smallest panorama box [u0, v0, u1, v1] holding texture points: u read circularly, so
  // points across the seam give u0 > u1 (as `landmark add --pano-box` takes it).
  function boxOf(points) {
    const us = points.map(p => p[0]).sort((a, b) => a - b);
    const vs = points.map(p => p[1]);
    let gap = -1, after = 0;
    for (let i = 0; i < us.length; i++) {
      const next = i + 1 < us.length ? us[i + 1] : us[0] + 1;
      if (next - us[i] > gap) { gap = next - us[i]; after = i; }
    }
    const u0 = us[(after + 1) % us.length], u1 = us[after];
    return [u0, Math.min(...vs), u1, Math.max(...vs)];
  }

  // Points along the edges of a panorama box, for outlining it in a view.
  function boxOutline(box, n) {
    const [u0, v0, u1, v1] = box;
    const end = u0 > u1 ? u1 + 1 : u1, out = [];
    for (let i = 0; i <= n; i++) out.push([u0 + (end - u0) * i / n, v0]);
    for (let i = 0; i <= n; i++) out.push([end, v0 + (v1 - v0) * i / n]);
    for (let i = 0; i <= n; i++) out.push([end - (end - u0) * i / n, v1]);
    for (let i = 0; i <= n; i++) out.push([u0, v1 - (v1 - v0) * i / n]);
    return out.map(([u, v]) => [u % 1, v]);
  }

  return { viewDirection, viewPixel, textureCoords, direction, boxOf, boxOutline };
})();
