// Wiring the panels together: the session, the program's analysis on every change (the
// workspace engine's, as the language server's), saving, and landmarks.
"use strict";
(function () {
  const { api, map, look, editor, graph } = Studio;
  const $ = id => document.getElementById(id);
  const status = $("status");
  const timings = window.studioTimings = [];
  window.studioVersion = () => version;
  let program = null, hash = null, version = 0, session = null, worldStamp = null;

  function say(text, kind) { status.textContent = text; status.className = kind || ""; }

  function option(select, value, text) {
    const o = document.createElement("option"); o.value = value; o.textContent = text; select.appendChild(o);
  }

  function showDiagnostics(items) {
    const list = $("diagnostics");
    list.replaceChildren();
    const marks = [];
    for (const d of items) {
      const li = document.createElement("li");
      const where = d.primary ? (d.here ? "" : d.primary.file + ":") + d.primary.line + ":" + d.primary.column : (d.file || "");
      li.innerHTML = "";
      const head = document.createElement("span");
      head.className = d.severity;
      head.textContent = d.severity + "[" + d.code + "]";
      li.append(head, " " + d.message + " ", Object.assign(document.createElement("span"), { className: "muted", textContent: where }));
      if (d.help) li.append(Object.assign(document.createElement("div"), { className: "help", textContent: "help: " + d.help }));
      for (const fix of d.fixes) {
        const b = document.createElement("button");
        b.type = "button"; b.className = "fix"; b.textContent = fix.title;
        b.addEventListener("click", () => editor.replaceRange(fix.range, fix.text));
        li.appendChild(b);
      }
      list.appendChild(li);
      if (d.here && d.primary) marks.push({ ...d.primary, severity: d.severity });
    }
    editor.setMarks(marks);
  }

  function showPath(path) {
    const legend = $("legend"), body = $("statements").querySelector("tbody");
    legend.replaceChildren(); body.replaceChildren();
    $("path-summary").textContent = path ? path.summary : "";
    if (!path) return;
    for (const item of path.legend) {
      const li = document.createElement("li");
      li.innerHTML = '<span class="swatch"></span>';
      li.firstChild.style.background = item.moves ? item.colour : "transparent";
      li.append(item.text);
      legend.appendChild(li);
    }
    for (const s of path.segments) {
      const tr = document.createElement("tr");
      const cells = ["", s.line + ":" + s.column, s.command + (s.iterations.length ? " (iteration " + s.iterations.join(".") + ")" : ""),
        s.from + " → " + s.to, s.length.toFixed(2) + " m"];
      cells.forEach((text, i) => {
        const td = document.createElement("td"); td.textContent = text;
        if (i === 4) td.className = "num";
        if (i === 0) td.innerHTML = '<span class="swatch"></span>', td.firstChild.style.background = s.colour || "transparent";
        tr.appendChild(td);
      });
      body.appendChild(tr);
    }
  }

  async function analyse(text, mark) {
    const v = ++version;
    if (mark) performance.mark("edit-" + v);
    const result = await api.post("/api/analyse", { path: program, text, version: v });
    if (v !== version || result.superseded) return null;
    if (worldStamp !== null && result.world_stamp !== worldStamp) {
      // The world's files changed on disk (a landmark added elsewhere): draw them anew.
      worldStamp = result.world_stamp;
      loadWorld().catch(e => say(e.message, "error"));
    }
    showDiagnostics(result.diagnostics);
    // A program with errors keeps the last good path on the map until it compiles again.
    if (result.path || result.errors === 0) {
      map.setPath(result.path);
      showPath(result.path);
      const colours = new Map((result.path ? result.path.segments : []).map(s => [s.line + ":" + s.column, s.colour]));
      graph.draw(result.graph, colours);
    }
    if (mark) {
      performance.mark("drawn-" + v);
      const m = performance.measure("edit-to-path-" + v, "edit-" + v, "drawn-" + v);
      timings.push({ version: v, ms: m.duration, path: !!result.path });
    }
    document.body.dataset.version = v;
    document.body.dataset.errors = result.errors;
    document.body.dataset.path = result.path ? "1" : "0";
    return result;
  }

  async function openProgram(relative) {
    program = relative;
    $("program-name").textContent = relative;
    const file = await api.get("/api/file?path=" + encodeURIComponent(relative));
    hash = file.hash;
    editor.set(file.text);
    await analyse(file.text, false);
  }

  async function loadWorld(pending) {
    const payload = await (pending || api.get("/api/map"));
    worldStamp = payload.stamp;
    await map.load(payload, api.imageUrl("/api/map.png"));
    const select = $("palette-landmark");
    select.replaceChildren();
    for (const m of payload.landmarks) option(select, m.written, m.name);
    showLandmarks(payload.landmarks);
  }

  function showLandmarks(marks) {
    const list = $("landmark-list");
    list.replaceChildren();
    const seen = new Set(((look.current() || {}).landmarks || []).map(m => m.name));
    for (const m of marks) {
      const li = document.createElement("li");
      li.dataset.name = m.name;
      if (seen.has(m.name)) li.className = "seen";
      if (m.thumbnail) {
        const img = document.createElement("img");
        img.alt = ""; img.src = api.imageUrl("/api/thumbnail/" + encodeURIComponent(m.name));
        li.appendChild(img);
      }
      li.append(m.name + (m.label ? " — " + m.label : "") + " (node " + m.node + ")");
      const rename = Object.assign(document.createElement("button"), { type: "button", textContent: "Rename", className: "rename" });
      rename.addEventListener("click", async () => {
        const name = prompt("New name for " + m.name, m.name);
        if (name && name !== m.name) await landmarkCall("/api/landmarks/rename", { name: m.name, new_name: name }, "renamed " + m.name);
      });
      const remove = Object.assign(document.createElement("button"), { type: "button", textContent: "Delete", className: "delete" });
      remove.addEventListener("click", async () => {
        if (confirm("Delete landmark " + m.name + "?")) await landmarkCall("/api/landmarks/delete", { name: m.name }, "deleted " + m.name);
      });
      li.append(rename, remove);
      list.appendChild(li);
    }
  }

  async function landmarkCall(path, body, done) {
    try {
      await api.post(path, body);
      say(done, "ok");
    } catch (e) {
      say(e.message, "error");
      return false;
    }
    await loadWorld();
    await analyse(editor.text(), false);
    return true;
  }

  async function lookAt(node) {
    const info = await look.open(node);
    map.setCurrent(node, info.landmarks.map(m => m.name));
    showLandmarks(map.landmarks());
  }

  async function start() {
    // The three first requests go together: the page is ready when the slowest is in.
    const world = api.get("/api/map");
    session = await api.get("/api/session");
    $("world-name").textContent = session.folder + "/" + session.world;
    const programs = $("program-select");
    const chosen = session.program || session.programs[0] || "untitled.nav";
    for (const p of new Set([...session.programs, chosen])) option(programs, p, p);
    programs.value = chosen;
    programs.addEventListener("change", () => openProgram(programs.value));
    for (const s of session.statements) option($("palette-command"), s.template, s.title);
    try {
      await Promise.all([loadWorld(world), openProgram(chosen)]);
    } catch (e) {
      // A world that does not load: its diagnostics are what there is to show.
      const found = (e.data && e.data.diagnostics) || [];
      showDiagnostics(found.map(d => ({ ...d, here: false, fixes: [] })));
      throw e;
    }
    performance.mark("ready");
    document.body.dataset.ready = "1";
  }

  editor.onChange(text => { analyse(text, true).catch(e => say(e.message, "error")); });
  map.onPick(node => { lookAt(node).catch(e => say(e.message, "error")); });
  look.onMove(node => { lookAt(node).catch(e => say(e.message, "error")); });
  look.onBox(box => {
    $("crop-form").hidden = false;
    $("crop-box").textContent = "box " + box.map(x => x.toFixed(3)).join(", ");
    $("crop-form").dataset.box = JSON.stringify(box);
    $("crop-name").focus();
  });
  $("crop-mode").addEventListener("click", () => {
    const on = $("crop-mode").getAttribute("aria-pressed") !== "true";
    $("crop-mode").setAttribute("aria-pressed", String(on));
    $("crop-mode").classList.toggle("selected", on);
    look.setCropping(on);
    $("look-hint").textContent = on ? "drag a box around the landmark" : "drag to look around, wheel to zoom";
  });
  $("crop-cancel").addEventListener("click", () => { $("crop-form").hidden = true; look.clearBox(); });
  $("crop-form").addEventListener("submit", async e => {
    e.preventDefault();
    const info = look.current();
    const body = { name: $("crop-name").value, label: $("crop-label").value || null,
      keyframe: info.node, box: JSON.parse($("crop-form").dataset.box) };
    if (await landmarkCall("/api/landmarks", body, "saved landmark " + body.name)) {
      $("crop-form").hidden = true;
      $("crop-name").value = ""; $("crop-label").value = "";
      $("crop-mode").click();
      await lookAt(info.node);
    }
  });
  $("palette-insert").addEventListener("click", () => {
    const template = $("palette-command").value;
    const landmark = $("palette-landmark").value || "LANDMARK";
    editor.insertStatement(template.split("{landmark}").join(landmark));
  });
  async function save() {
    try {
      const result = await api.post("/api/save", { path: program, text: editor.text(), hash });
      hash = result.hash;
      say("saved " + program, "ok");
    } catch (e) {
      say(e.status === 409 ? "not saved: " + e.message + " (Reload, or copy your text first)" : e.message, "error");
    }
  }
  $("save").addEventListener("click", save);
  $("reload").addEventListener("click", () => openProgram(program).then(() => say("read " + program, "ok")));
  window.addEventListener("keydown", e => { if ((e.ctrlKey || e.metaKey) && e.key === "s") { e.preventDefault(); save(); } });

  start().catch(e => say(e.message, "error"));
})();
