// The program editor: a plain textarea over a backdrop that draws the diagnostics' squiggles,
// with a line-number gutter. Spans are the engine's: 1-based lines and columns counted in code
// points, end exclusive; they are turned into string offsets here.
"use strict";
window.Studio = window.Studio || {};
Studio.editor = (function () {
  const source = document.getElementById("source");
  const backdrop = document.getElementById("backdrop");
  const gutter = document.getElementById("gutter");
  let marks = [];
  const handlers = { change: () => {} };

  function escape(text) {
    return text.replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;");
  }

  // The string offset of a (line, column) position in code points.
  function offset(text, line, column) {
    let at = 0;
    for (let l = 1; l < line; l++) {
      const next = text.indexOf("\n", at);
      if (next < 0) return text.length;
      at = next + 1;
    }
    const end = text.indexOf("\n", at) < 0 ? text.length : text.indexOf("\n", at);
    let i = at;
    for (let c = 1; c < column && i < end; c++) i += text.codePointAt(i) > 0xffff ? 2 : 1;
    return i;
  }

  function paint() {
    const text = source.value;
    const lines = text.split("\n").length;
    let numbers = "";
    for (let i = 1; i <= lines; i++) numbers += i + "\n";
    gutter.textContent = numbers;
    const ranges = marks
      .map(m => [offset(text, m.line, m.column), offset(text, m.end_line, m.end_column), m.severity])
      .map(([a, b, s]) => [a, Math.max(b, Math.min(a + 1, text.length)), s])
      .sort((x, y) => x[0] - y[0]);
    let html = "", at = 0;
    for (const [a, b, severity] of ranges) {
      if (a < at) continue; // overlapping marks: the first one wins
      html += escape(text.slice(at, a)) + '<mark class="' + severity + '">' + escape(text.slice(a, b) || " ") + "</mark>";
      at = Math.max(b, a + 1);
    }
    backdrop.innerHTML = html + escape(text.slice(at)) + "\n";
    sync();
  }

  function sync() { backdrop.scrollTop = source.scrollTop; backdrop.scrollLeft = source.scrollLeft; gutter.scrollTop = source.scrollTop; }

  source.addEventListener("input", () => { paint(); handlers.change(source.value); });
  source.addEventListener("scroll", sync);
  // Tab indents; Escape, then Tab (or Shift-Tab), moves the focus on as everywhere else, so
  // the keyboard is never caught in the editor.
  let tabLeaves = false;
  source.addEventListener("keydown", e => {
    if (e.key === "Escape") { tabLeaves = true; return; }
    if (e.key === "Tab" && !tabLeaves && !e.shiftKey) { e.preventDefault(); insertAt(source.selectionStart, source.selectionEnd, "    "); }
    if (!["Shift", "Control", "Alt", "Meta"].includes(e.key)) tabLeaves = false;
  });
  source.addEventListener("blur", () => { tabLeaves = false; });

  function insertAt(start, end, text) {
    source.focus();
    source.setSelectionRange(start, end);
    // execCommand keeps the browser's undo history; fall back to setRangeText.
    if (!document.execCommand || !document.execCommand("insertText", false, text)) {
      source.setRangeText(text, start, end, "end");
      source.dispatchEvent(new Event("input"));
    }
  }

  return {
    set(text) { source.value = text; marks = []; paint(); },
    text() { return source.value; },
    onChange(f) { handlers.change = f; },
    setMarks(items) { marks = items; paint(); },
    replaceRange(range, text) {
      const value = source.value;
      insertAt(offset(value, range.line, range.column), offset(value, range.end_line, range.end_column), text);
    },
    // A statement on a line of its own after the cursor's line, indented like that line.
    insertStatement(statement) {
      const value = source.value, cursor = source.selectionEnd;
      const lineEnd = value.indexOf("\n", cursor) < 0 ? value.length : value.indexOf("\n", cursor);
      const lineStart = value.lastIndexOf("\n", cursor - 1) + 1;
      const indent = /^\s*/.exec(value.slice(lineStart, lineEnd))[0];
      const body = statement.split("\n").map((l, i) => (i ? indent : "") + l).join("\n");
      const blank = value.slice(lineStart, lineEnd).trim() === "";
      if (blank) insertAt(lineStart, lineEnd, indent + body);
      else insertAt(lineEnd, lineEnd, "\n" + indent + body);
    },
  };
})();
