// The motion-command graph M (the paper's sequencing panel) as SVG: commands top to bottom in
// program order; the edge to the next command straight down, every other edge (loop backs,
// loop exits) as an arc on the right with its visit-count condition and resets.
"use strict";
window.Studio = window.Studio || {};
Studio.graph = (function () {
  const holder = document.getElementById("graph");
  const NS = "http://www.w3.org/2000/svg";
  const ROW = 34, BOX_H = 22, LEFT = 10, BOX_W = 190;

  function el(name, attrs, text) {
    const node = document.createElementNS(NS, name);
    for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
    if (text !== undefined) node.textContent = text;
    return node;
  }

  function label(edge) {
    const parts = [];
    if (edge.condition) parts.push("visits(n" + edge.condition[0] + ") " + edge.condition[1] + " " + edge.condition[2]);
    if (edge.resets.length) parts.push("reset " + edge.resets.map(r => "n" + r).join(", "));
    return parts.join("; ");
  }

  function draw(graph, colours) {
    holder.replaceChildren();
    if (!graph || !graph.nodes.length) return;
    const row = new Map(graph.nodes.map((n, i) => [n.id, i]));
    const arcs = graph.edges.filter(e => row.get(e.target) !== row.get(e.source) + 1);
    const width = LEFT + BOX_W + 40 + 26 * arcs.length + 220;
    const svg = el("svg", { width, height: graph.nodes.length * ROW + 10, role: "img", "aria-label": "motion-command graph" });
    const defs = el("defs", {});
    const marker = el("marker", { id: "arrow", viewBox: "0 0 10 10", refX: 9, refY: 5, markerWidth: 7, markerHeight: 7, orient: "auto" });
    marker.appendChild(el("path", { d: "M0,0 L10,5 L0,10 z", fill: "#555" }));
    defs.appendChild(marker); svg.appendChild(defs);
    const y = id => 6 + row.get(id) * ROW;
    for (const e of graph.edges) {
      if (row.get(e.target) !== row.get(e.source) + 1) continue;
      const x = LEFT + BOX_W / 2;
      svg.appendChild(el("line", { x1: x, y1: y(e.source) + BOX_H, x2: x, y2: y(e.target), stroke: "#555", "marker-end": "url(#arrow)" }));
      const text = label(e);
      if (text) svg.appendChild(el("text", { x: x + 6, y: y(e.source) + BOX_H + 10, fill: "#555" }, text));
    }
    arcs.forEach((e, k) => {
      const x0 = LEFT + BOX_W, reach = 26 * (k + 1), y0 = y(e.source) + BOX_H / 2, y1 = y(e.target) + BOX_H / 2;
      const end = row.has(e.target);
      const target = end ? y1 : y0;
      svg.appendChild(el("path", {
        d: "M" + x0 + "," + y0 + " C" + (x0 + reach) + "," + y0 + " " + (x0 + reach) + "," + target + " " + (x0 + 2) + "," + target,
        fill: "none", stroke: "#777", "marker-end": "url(#arrow)",
      }));
      svg.appendChild(el("text", { x: x0 + reach + 4, y: (y0 + target) / 2 + 4, fill: "#555" }, label(e)));
    });
    for (const n of graph.nodes) {
      const colour = colours.get(n.line + ":" + n.column) || "#888";
      const shape = n.kind === "loop" ? { rx: 11 } : { rx: 3 };
      svg.appendChild(el("rect", { x: LEFT, y: y(n.id), width: BOX_W, height: BOX_H, fill: "#fff", stroke: colour, "stroke-width": 2.5, ...shape }));
      svg.appendChild(el("text", { x: LEFT + 8, y: y(n.id) + 15 }, "n" + n.id + "  " + n.text + "  " + n.line + ":" + n.column));
    }
    holder.appendChild(svg);
  }

  return { draw };
})();
