// Wiring the panels together: the session, the program's analysis on every change (the
// workspace engine's, as the language server's), saving, and landmarks.
"use strict";
(function () {
  const { api, map, look, editor, graph } = Studio;
  const $ = id => document.getElementById(id);
  const status = $("status");
  const timings = window.studioTimings = [];
  window.studioVersion = () => version;
  // `worldStamp`: the version of the world's files the map shows (null while the first map
  // is on its way, BROKEN when it did not load); `lastStamp`: that of the last analysis shown.
  let program = null, hash = null, version = 0, session = null, worldStamp = null, lastStamp = null;
  // The text as last read or saved (the editor's newlines), the file's line ending and its
  // byte order mark: a file written with CRLF is saved with CRLF (a textarea turns every
  // newline into LF), one that starts with a byte order mark keeps it.
  let saved = "", newline = "\n", bom = "";
  const dirty = () => program !== null && editor.text() !== saved;
  const keep = () => !dirty() || confirm("Discard the unsaved edits of " + program + "?");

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

  async function analyse(text, mark, tries = 3) {
    const v = ++version;
    if (mark) performance.mark("edit-" + v);
    const result = await api.post("/api/analyse", { path: program, text, version: v });
    if (v !== version) return null;
    // The newest edit was superseded on the server: an older one's request overtook it there
    // (requests race on their connections), or other programs closed it. Ask again.
    if (result.superseded) return tries > 1 ? analyse(text, mark, tries - 1) : null;
    lastStamp = result.world_stamp;
    if (worldStamp !== null && result.world_stamp !== worldStamp) worldChanged(result.world_stamp);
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

  function showProgram(relative) {
    program = relative;
    $("program-name").textContent = relative;
    $("program-select").value = relative;
  }

  async function openProgram(relative) {
    const previous = program;
    showProgram(relative);
    let file;
    try {
      file = await api.get("/api/file?path=" + encodeURIComponent(relative));
    } catch (e) {
      if (previous !== null) showProgram(previous); // the editor still holds that one
      throw e;
    }
    hash = file.hash;
    newline = file.text.includes("\r\n") ? "\r\n" : "\n";
    bom = file.bom ? "\ufeff" : "";
    editor.set(file.text);
    saved = editor.text();
    await analyse(editor.text(), false);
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

  // The world stamp of a world that did not load: any analysis's stamp differs from it.
  const BROKEN = {};

  // The world's files changed on disk (a landmark added elsewhere, or a broken world
  // mended): draw them anew.
  function worldChanged(stamp) {
    const failed = worldStamp === BROKEN;
    worldStamp = stamp;
    loadWorld().then(() => { if (failed) say(""); }).catch(e => {
      worldStamp = stamp; // tried at this version: again when it changes
      say(e.message, "error");
    });
  }

  // The first map did not load: the world's diagnostics are what there is to show (an
  // analysis shows them too), until an analysis finds its files changed. Analyses that came
  // in while the map was on its way may have seen the files mended already: one more try.
  function worldFailed(e) {
    worldStamp = BROKEN;
    say(e.message, "error");
    const found = (e.data && e.data.diagnostics) || [];
    if (lastStamp === null && found.length) showDiagnostics(found.map(d => ({ ...d, here: false, fixes: [] })));
    if (lastStamp !== null) worldChanged(lastStamp);
    return false;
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
      const from = m.keyframe !== null && m.keyframe !== undefined ? m.keyframe : m.node;
      const look = Object.assign(document.createElement("button"), {
        type: "button", textContent: "Look", className: "look", title: "look around keypose " + from,
      });
      look.addEventListener("click", () => { lookAt(from).catch(e => say(e.message, "error")); });
      li.appendChild(look);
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
    if (!info) return; // another keypose was asked for meanwhile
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
    programs.addEventListener("change", () => {
      if (!keep()) { programs.value = program; return; }
      openProgram(programs.value).catch(e => say(e.message, "error"));
    });
    for (const s of session.statements) option($("palette-command"), s.template, s.title);
    const [loaded] = await Promise.all([loadWorld(world).then(() => true, worldFailed), openProgram(chosen)]);
    if (!loaded) return;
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
    // The keypose the box was drawn on, whatever is shown when the form is sent.
    $("crop-form").dataset.keyframe = look.current().node;
    $("crop-name").focus();
  });
  function setCropping(on) {
    $("crop-mode").setAttribute("aria-pressed", String(on));
    $("crop-mode").classList.toggle("selected", on);
    look.setCropping(on);
    $("look-hint").textContent = on ? "drag a box around the landmark (Escape: stop)" : "drag or arrow keys to look around, wheel or +/- to zoom";
  }
  // Leaving drawing (Escape, or moving to another keypose) drops the box and its form.
  function stopCropping() { $("crop-form").hidden = true; look.clearBox(); setCropping(false); }
  look.onLeave(stopCropping);
  look.onEscape(stopCropping);
  $("crop-form").addEventListener("keydown", e => { if (e.key === "Escape") { e.preventDefault(); stopCropping(); } });
  $("crop-mode").addEventListener("click", () => setCropping($("crop-mode").getAttribute("aria-pressed") !== "true"));
  $("crop-cancel").addEventListener("click", () => { $("crop-form").hidden = true; look.clearBox(); });
  $("crop-form").addEventListener("submit", async e => {
    e.preventDefault();
    const keyframe = Number($("crop-form").dataset.keyframe);
    const body = { name: $("crop-name").value, label: $("crop-label").value || null,
      keyframe, box: JSON.parse($("crop-form").dataset.box) };
    if (await landmarkCall("/api/landmarks", body, "saved landmark " + body.name)) {
      $("crop-name").value = ""; $("crop-label").value = "";
      stopCropping();
      await lookAt(keyframe);
    }
  });
  $("palette-insert").addEventListener("click", () => {
    const template = $("palette-command").value;
    const landmark = $("palette-landmark").value || "LANDMARK";
    editor.insertStatement(template.split("{landmark}").join(landmark));
  });
  async function save() {
    const text = editor.text();
    try {
      const result = await api.post("/api/save", { path: program, text: bom + text.split("\n").join(newline), hash });
      hash = result.hash;
      saved = text;
      say("saved " + program, "ok");
    } catch (e) {
      say(e.status === 409 ? "not saved: " + e.message + " (Reload, or copy your text first)" : e.message, "error");
    }
  }
  $("save").addEventListener("click", save);
  $("reload").addEventListener("click", () => {
    if (keep()) openProgram(program).then(() => say("read " + program, "ok"), e => say(e.message, "error"));
  });
  // Ctrl-S (Cmd-S) saves, also with Caps Lock or Shift held (the key is then "S").
  window.addEventListener("keydown", e => {
    if ((e.ctrlKey || e.metaKey) && !e.altKey && e.key.toLowerCase() === "s") { e.preventDefault(); save(); }
  });
  // The browser asks before leaving a page with unsaved edits.
  window.addEventListener("beforeunload", e => { if (dirty()) { e.preventDefault(); e.returnValue = ""; } });

  start().catch(e => say(e.message, "error"));
})();
