// The libmofb front explorer. It reads the job's data from the page (#mofb-data), draws the
// fronts, the table of every weight's choice and the chosen policy's path or returns, and
// re-selects for new preferences from the embedded candidate returns with the library's rule
// (src/core/extract/job.cpp, ExtractionJob::select; utility.cpp): the utility of every
// distinct return, near ties within 1e-9 of the best (relative, or absolute below 1), the
// first in candidate order, preferring a non-dominated one when several tie.
// window.mofbExplorer exposes select/selectAll/setWeights/drawnPoints for tests and scripts.
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("mofb-data").textContent);
  const results = data.results;
  const names = data.scored_names;
  const k = names.length;
  const groups = data.selection.groups;
  const SVG = "http://www.w3.org/2000/svg";
  const TIE_TOLERANCE = 1e-9;

  // --- Small helpers ---
  function el(tag, attrs, parent) {
    const node = tag.startsWith("svg:") ? document.createElementNS(SVG, tag.slice(4))
                                        : document.createElement(tag);
    for (const [key, value] of Object.entries(attrs || {})) {
      if (key === "text") node.textContent = value;
      else node.setAttribute(key, value);
    }
    if (parent) parent.appendChild(node);
    return node;
  }
  function fmt(v) {
    if (v === null || v === undefined || Number.isNaN(v)) return "–";
    const a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(3);
    return Number(v.toPrecision(6)).toString();
  }
  function project(row) { return data.objectives.map((o) => row[o]); }
  function sameVector(a, b) {
    if (a.length !== b.length) return false;
    for (let i = 0; i < a.length; ++i) if (a[i] !== b[i]) return false;
    return true;
  }
  // a dominates b: at least as good everywhere, better somewhere (core/pareto/dominance.h).
  function dominates(a, b) {
    let better = false;
    for (let i = 0; i < a.length; ++i) {
      if (a[i] < b[i]) return false;
      if (a[i] > b[i]) better = true;
    }
    return better;
  }
  // Which of the (distinct) points no other dominates: after a decreasing lexicographic sort a
  // point can only be dominated by one before it, so each is compared with the kept ones only.
  function nondominatedMask(points) {
    const order = points.map((_, i) => i).sort((a, b) => {
      for (let j = 0; j < k; ++j) if (points[a][j] !== points[b][j]) return points[b][j] - points[a][j];
      return a - b;
    });
    const mask = Array(points.length).fill(false), kept = [];
    for (const i of order) {
      if (!kept.some((q) => dominates(q, points[i]))) { mask[i] = true; kept.push(points[i]); }
    }
    return mask;
  }

  // --- Utilities, as src/core/extract/utility.cpp ---
  const groupReturns = groups.map((g) => g.returns);
  const groupNondominated = nondominatedMask(groupReturns);
  // The automatic Chebyshev reference over the embedded returns (Utility::resolved).
  function automaticChebyshev() {
    // Without every distinct return in the page, the job's own bounds are the ones to use.
    const job = data.selection.utility;
    if (!data.selection.complete && job.kind === "chebyshev" && job.automatic) {
      return { kind: "chebyshev", reference: job.reference, scale: job.scale };
    }
    const basis = data.selection.normalisation === "archive"
      ? groupReturns.filter((_, i) => groupNondominated[i]) : groupReturns;
    const reference = [], scale = [];
    for (let i = 0; i < k; ++i) {
      let best = -Infinity, worst = Infinity;
      for (const p of basis) { best = Math.max(best, p[i]); worst = Math.min(worst, p[i]); }
      const range = best - worst;
      scale.push(range > 0 ? range : 1.0);
      reference.push(best + 0.01 * scale[i]);
    }
    return { kind: "chebyshev", reference: reference, scale: scale };
  }
  function utilityValue(utility, returns, weight) {
    if (utility.kind === "linear") {
      let sum = 0.0;
      for (let i = 0; i < k; ++i) sum += weight[i] * returns[i];
      return sum;
    }
    let worst = 0.0;
    for (let i = 0; i < k; ++i) {
      const gap = Math.abs(utility.reference[i] - returns[i]);
      worst = Math.max(worst, weight[i] * (utility.scale ? gap / utility.scale[i] : gap));
    }
    return -worst;
  }
  // The embedded group (distinct return) a weight selects, or -1 when there is none.
  function selectGroup(weight, utility) {
    let best = -Infinity;
    const values = groups.map((g) => {
      const v = utilityValue(utility, g.returns, weight);
      if (v > best) best = v;
      return v;
    });
    const tie = best - TIE_TOLERANCE * Math.max(1.0, Math.abs(best));
    let chosen = -1, ties = 0;
    for (let g = 0; g < groups.length; ++g) {
      if (values[g] < tie) continue;
      if (chosen < 0) chosen = g;
      ++ties;
    }
    if (ties > 1) {
      for (let g = 0; g < groups.length; ++g) {
        if (values[g] >= tie && groupNondominated[g]) { chosen = g; break; }
      }
    }
    return chosen;
  }
  function utilityFromControls() {
    const kind = document.getElementById("utility-kind").value;
    if (kind === "linear") return { kind: "linear" };
    const typed = Array.from(document.querySelectorAll("#reference-controls input"))
      .map((input) => parseFloat(input.value));
    if (typed.length === k && typed.every((v) => Number.isFinite(v))) {
      return { kind: "chebyshev", reference: typed, scale: null };
    }
    return automaticChebyshev();
  }

  // --- State shared by the views ---
  const state = { weight: results.weights.length ? results.weights[0].slice() : Array(k).fill(1 / k),
                  choiceGroup: -1, highlighted: null };
  const views = [];  // objects with update(): redrawn on a change of choice or highlight

  function evaluatedOf(candidate) {
    for (const s of results.selections) {
      if (s.candidate === candidate) return project(s.evaluated);
    }
    const g = groups.find((x) => x.first === candidate);
    return g && g.evaluated ? g.evaluated : null;
  }
  function choicePoint() {
    if (state.choiceGroup < 0) return null;
    const g = groups[state.choiceGroup];
    return evaluatedOf(g.first) || g.returns;
  }

  // --- Header, provenance, metrics ---
  function header() {
    document.getElementById("env-name").textContent = data.environment;
    const a = data.agent;
    document.getElementById("provenance").textContent =
      "libmofb " + data.library_version + " · agent: " + a.kind + ", d = " + a.z_dim + ", " +
      a.env_steps + " env steps, " + a.updates + " updates, parameters " + a.fingerprint +
      " · extraction: " + results.candidates + " candidates, " + results.env_steps +
      " env steps, " + fmt(results.seconds) + " s · objectives: " + names.join(", ");
    document.getElementById("options").textContent = JSON.stringify(results.options, null, 2);
    const table = document.getElementById("metrics");
    const keys = ["points", "hypervolume", "recovered", "reference_size", "igd", "igd_plus",
                  "eum", "mul", "sparsity"];
    const head = el("tr", {}, table);
    el("th", { text: "front" }, head);
    for (const key of keys) el("th", { text: key }, head);
    for (const which of ["selected", "archive"]) {
      const m = results.metrics[which];
      const row = el("tr", {}, table);
      el("td", { text: which }, row);
      for (const key of keys) {
        const shown = key === "recovered" || key === "reference_size"
          ? (m.has_reference ? String(m[key]) : "–") : fmt(m[key]);
        el("td", { text: shown }, row);
      }
    }
    const notes = [];
    notes.push("Hypervolume w.r.t. (" + results.hypervolume_reference.map(fmt).join(", ") +
               ") of returns discounted by " + results.options.gamma + "; recovery on " +
               "undiscounted returns within " + results.options.match_tolerance + ".");
    notes.push("The page re-selects among " + groups.length + " distinct " +
               data.selection.returns + " candidate estimates" +
               (data.selection.complete ? "" : " (the non-dominated ones of " +
                data.selection.distinct_total + " distinct: others can never be selected)") + ".");
    if (data.selection.note) notes.push(data.selection.note);
    if (data.traces_note) notes.push(data.traces_note);
    document.getElementById("notes").textContent = notes.join(" ");
  }

  // --- Plots: a scatter for two objectives, a scatter matrix and parallel coordinates beyond ---
  const layers = [
    { name: "reference", points: results.fronts.reference.map((p) => p.slice()) },
    { name: "archive", points: results.fronts.archive },
    { name: "selected", points: results.fronts.selected },
  ];
  function candidateOfPoint(point) {
    for (const s of results.selections) {
      if (sameVector(project(s.evaluated), point)) return s.candidate;
    }
    return null;
  }
  function ranges() {
    const lo = Array(k).fill(Infinity), hi = Array(k).fill(-Infinity);
    const add = (p) => { for (let i = 0; i < k; ++i) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); } };
    // What is drawn: the fronts, and the candidates a linear or automatic Chebyshev utility can
    // choose (dominated estimates, such as a policy that never arrives, would squash the axes).
    for (const layer of layers) layer.points.forEach(add);
    groups.forEach((g, i) => { if (groupNondominated[i]) add(evaluatedOf(g.first) || g.returns); });
    for (let i = 0; i < k; ++i) {
      if (!Number.isFinite(lo[i])) { lo[i] = 0; hi[i] = 1; }
      const pad = (hi[i] - lo[i]) * 0.06 || Math.max(1, Math.abs(hi[i]) * 0.1);
      lo[i] -= pad; hi[i] += pad;
    }
    return { lo: lo, hi: hi };
  }
  const R = ranges();
  function ticks(lo, hi, n) {
    const step = Math.pow(10, Math.floor(Math.log10((hi - lo) / n)));
    const err = ((hi - lo) / n) / step;
    const s = step * (err >= 7.5 ? 10 : err >= 3.5 ? 5 : err >= 1.5 ? 2 : 1);
    const out = [];
    for (let t = Math.ceil(lo / s) * s; t <= hi; t += s) out.push(Math.abs(t) < s * 1e-9 ? 0 : t);
    return out;
  }
  function point(svg, cls, cx, cy, r, values, candidate) {
    const c = el("svg:circle", { class: "pt " + cls, cx: cx, cy: cy, r: r,
                                  "data-v": values.join(","), "data-layer": cls }, svg);
    if (candidate !== null && candidate !== undefined) {
      c.setAttribute("data-candidate", candidate);
      c.addEventListener("mouseenter", () => setHighlight(candidate));
      c.addEventListener("mouseleave", () => setHighlight(null));
      c.addEventListener("click", () => chooseCandidate(candidate));
    }
    el("svg:title", { text: values.map(fmt).join(", ") + (candidate !== null ? " · candidate " + candidate : "") }, c);
    return c;
  }
  function scatter(parent, xi, yi, size, axes) {
    const m = axes ? { l: 48, r: 10, t: 10, b: 36 } : { l: 6, r: 6, t: 6, b: 6 };
    const svg = el("svg:svg", { width: size, height: size, class: "scatter",
                                "data-x": xi, "data-y": yi }, parent);
    const w = size - m.l - m.r, h = size - m.t - m.b;
    const sx = (v) => m.l + (v - R.lo[xi]) / (R.hi[xi] - R.lo[xi]) * w;
    const sy = (v) => m.t + h - (v - R.lo[yi]) / (R.hi[yi] - R.lo[yi]) * h;
    el("svg:rect", { x: m.l, y: m.t, width: w, height: h, fill: "none", stroke: "#cbd5e0" }, svg);
    if (axes) {
      for (const t of ticks(R.lo[xi], R.hi[xi], 6)) {
        el("svg:line", { class: "grid-line", x1: sx(t), x2: sx(t), y1: m.t, y2: m.t + h }, svg);
        el("svg:text", { x: sx(t), y: m.t + h + 12, "text-anchor": "middle", text: fmt(t) }, svg);
      }
      for (const t of ticks(R.lo[yi], R.hi[yi], 6)) {
        el("svg:line", { class: "grid-line", x1: m.l, x2: m.l + w, y1: sy(t), y2: sy(t) }, svg);
        el("svg:text", { x: m.l - 4, y: sy(t) + 3, "text-anchor": "end", text: fmt(t) }, svg);
      }
      el("svg:text", { x: m.l + w / 2, y: size - 4, "text-anchor": "middle", text: names[xi] }, svg);
      el("svg:text", { x: 10, y: m.t + h / 2, "text-anchor": "middle",
                       transform: "rotate(-90 10 " + (m.t + h / 2) + ")", text: names[yi] }, svg);
    }
    const r = axes ? 4.5 : 2.5;
    for (const layer of layers) {
      for (const p of layer.points) {
        point(svg, layer.name, sx(p[xi]), sy(p[yi]), layer.name === "archive" ? r * 0.7 : r, p,
              layer.name === "reference" ? null : candidateOfPoint(p));
      }
    }
    const choice = el("svg:circle", { class: "pt choice", r: r + 4, cx: -99, cy: -99 }, svg);
    views.push({ update() {
      const p = choicePoint();
      if (p) { choice.setAttribute("cx", sx(p[xi])); choice.setAttribute("cy", sy(p[yi])); }
      else { choice.setAttribute("cx", -99); choice.setAttribute("cy", -99); }
    } });
  }
  function scatterMatrix(parent) {
    const size = Math.max(90, Math.min(150, Math.floor(900 / k)));
    const table = el("table", { class: "matrix" }, parent);
    for (let y = 0; y < k; ++y) {
      const row = el("tr", {}, table);
      for (let x = 0; x < k; ++x) {
        const cell = el("td", {}, row);
        if (x === y) el("div", { text: names[x], style: "width:" + size + "px;text-align:center" }, cell);
        else scatter(cell, x, y, size, false);
      }
    }
  }
  function parallelCoordinates(parent) {
    const width = Math.min(1100, 140 * k), height = 300, m = { l: 30, r: 30, t: 20, b: 30 };
    const svg = el("svg:svg", { width: width, height: height, class: "parallel" }, parent);
    const ax = (i) => m.l + i * (width - m.l - m.r) / (k - 1);
    const ay = (i, v) => m.t + (height - m.t - m.b) * (1 - (v - R.lo[i]) / (R.hi[i] - R.lo[i]));
    for (let i = 0; i < k; ++i) {
      el("svg:line", { class: "axis", x1: ax(i), x2: ax(i), y1: m.t, y2: height - m.b, stroke: "#a0aec0" }, svg);
      el("svg:text", { x: ax(i), y: height - 10, "text-anchor": "middle", text: names[i] }, svg);
      el("svg:text", { x: ax(i), y: m.t - 6, "text-anchor": "middle", text: fmt(R.hi[i]) }, svg);
    }
    const path = (p) => p.map((v, i) => (i ? "L" : "M") + ax(i) + " " + ay(i, v)).join(" ");
    for (const layer of [layers[0], layers[2]]) {
      for (const p of layer.points) {
        const candidate = layer.name === "reference" ? null : candidateOfPoint(p);
        const line = el("svg:path", { class: "line " + layer.name, d: path(p), "data-v": p.join(","),
                                      "data-layer": layer.name }, svg);
        if (candidate !== null) {
          line.setAttribute("data-candidate", candidate);
          line.addEventListener("mouseenter", () => setHighlight(candidate));
          line.addEventListener("mouseleave", () => setHighlight(null));
          line.addEventListener("click", () => chooseCandidate(candidate));
        }
      }
    }
    const choice = el("svg:path", { class: "line choice", d: "" }, svg);
    views.push({ update() { const p = choicePoint(); choice.setAttribute("d", p ? path(p) : ""); } });
  }
  function plots() {
    const parent = document.getElementById("plots");
    if (k === 1) {
      el("p", { text: "One objective: the table lists the returns." }, parent);
    } else if (k === 2) {
      scatter(parent, 0, 1, 460, true);
    } else {
      scatterMatrix(parent);
      parallelCoordinates(parent);
    }
    views.push({ update() {
      for (const node of document.querySelectorAll("#plots [data-candidate]")) {
        node.classList.toggle("highlight", state.highlighted !== null &&
                              Number(node.getAttribute("data-candidate")) === state.highlighted);
      }
    } });
  }

  // --- The table of every weight's choice, sortable ---
  function choicesTable() {
    const table = document.getElementById("choices");
    const columns = [{ title: "#", value: (s, i) => i }];
    names.forEach((n, i) => columns.push({ title: "w " + n, value: (s, w) => results.weights[w][i] }));
    columns.push({ title: "candidate", value: (s) => s.candidate });
    names.forEach((n, i) => columns.push({ title: "estimated " + n, value: (s) => project(s.estimated)[i] }));
    names.forEach((n, i) => columns.push({ title: "evaluated " + n, value: (s) => project(s.evaluated)[i] }));
    const head = el("tr", {}, el("thead", {}, table));
    const body = el("tbody", {}, table);
    const rows = results.selections.map((s, w) => {
      const tr = el("tr", { "data-candidate": s.candidate, "data-weight": w });
      for (const c of columns) el("td", { text: c === columns[0] ? String(w) : fmt(c.value(s, w)) }, tr);
      tr.addEventListener("mouseenter", () => setHighlight(s.candidate));
      tr.addEventListener("mouseleave", () => setHighlight(null));
      tr.addEventListener("click", () => setWeights(results.weights[w]));
      return { tr: tr, s: s, w: w };
    });
    let sortColumn = 0, ascending = true;
    function render() {
      const sorted = rows.slice().sort((a, b) => {
        const va = columns[sortColumn].value(a.s, a.w), vb = columns[sortColumn].value(b.s, b.w);
        return (va - vb) * (ascending ? 1 : -1) || a.w - b.w;
      });
      for (const r of sorted) body.appendChild(r.tr);
      head.querySelectorAll("th").forEach((th, i) => {
        th.classList.toggle("sorted-up", i === sortColumn && ascending);
        th.classList.toggle("sorted-down", i === sortColumn && !ascending);
      });
    }
    columns.forEach((c, i) => {
      const th = el("th", { text: c.title }, head);
      th.addEventListener("click", () => {
        ascending = sortColumn === i ? !ascending : true;
        sortColumn = i;
        render();
      });
    });
    render();
    views.push({ update() {
      const chosen = state.choiceGroup >= 0 ? groups[state.choiceGroup].first : null;
      for (const r of rows) {
        r.tr.classList.toggle("highlight", r.s.candidate === state.highlighted);
        r.tr.classList.toggle("current", r.s.candidate === chosen);
      }
    } });
  }

  // --- Preference controls ---
  function controls() {
    const box = document.getElementById("controls");
    names.forEach((n, i) => {
      el("label", { for: "w-range-" + i, text: n }, box);
      const range = el("input", { type: "range", id: "w-range-" + i, min: 0, max: 1, step: 0.001 }, box);
      const number = el("input", { type: "number", id: "w-number-" + i, min: 0, step: "any" }, box);
      range.addEventListener("input", () => {
        state.weight[i] = parseFloat(range.value);
        syncControls();
        reselect();
      });
      number.addEventListener("change", () => {
        const v = parseFloat(number.value);
        if (!(Number.isFinite(v) && v >= 0)) return;  // being typed, or refused: nothing changes
        state.weight[i] = v;
        syncControls();
        reselect();
      });
    });
    const kind = document.getElementById("utility-kind");
    kind.value = data.selection.utility.kind === "chebyshev" ? "chebyshev" : "linear";
    const refs = document.getElementById("reference-controls");
    kind.addEventListener("change", () => { refs.hidden = kind.value !== "chebyshev"; reselect(); });
    el("span", { text: " reference z (empty = automatic): " }, refs);
    names.forEach((n, i) => {
      const input = el("input", { type: "number", step: "any", title: n, placeholder: n }, refs);
      const given = data.selection.utility.automatic ? null : data.selection.utility.reference;
      if (given) input.value = given[i];
      input.addEventListener("change", reselect);
    });
    refs.hidden = kind.value !== "chebyshev";
    document.getElementById("reselect-all").addEventListener("click", reselectAll);
  }
  function syncControls() {
    names.forEach((n, i) => {
      document.getElementById("w-range-" + i).value = Math.min(1, state.weight[i]);
      document.getElementById("w-number-" + i).value = state.weight[i];
    });
  }
  function reselect() {
    const start = performance.now();
    state.choiceGroup = state.weight.some((v) => v > 0) ? selectGroup(state.weight, utilityFromControls()) : -1;
    const ms = performance.now() - start;
    const box = document.getElementById("choice");
    box.textContent = "";
    if (state.choiceGroup < 0) {
      el("span", { class: "warn", text: "Give at least one objective a positive weight." }, box);
    } else {
      const g = groups[state.choiceGroup];
      const evaluated = evaluatedOf(g.first);
      el("div", { text: "Weight (" + state.weight.map(fmt).join(", ") + ") selects candidate " + g.first +
                  (g.count > 1 ? " (and " + (g.count - 1) + " others with the same estimate)" : "") +
                  " in " + ms.toFixed(2) + " ms." }, box);
      el("div", { text: "Estimated " + data.selection.returns + " return: (" + g.returns.map(fmt).join(", ") + ")" }, box);
      el("div", { text: evaluated ? "Evaluated return: (" + evaluated.map(fmt).join(", ") + ")"
                                  : "Not evaluated by the job: run the library with this weight for a fresh evaluation." }, box);
    }
    update();
  }
  function reselectAll() {
    const utility = utilityFromControls();
    const start = performance.now();
    const chosen = selectAll(results.weights, utility);
    const ms = performance.now() - start;
    let same = 0;
    chosen.forEach((c, w) => { if (c === results.selections[w].candidate) ++same; });
    document.getElementById("reselect-report").textContent =
      results.weights.length + " weights re-selected in " + ms.toFixed(2) + " ms; " + same + " of " +
      results.weights.length + " equal the library's selections for the job's utility.";
    return { ms: ms, same: same };
  }

  // --- The chosen policy: its path on the map, or its returns over time ---
  function traceView() {
    const box = document.getElementById("trace");
    const layout = data.layout;
    views.push({ update() {
      box.textContent = "";
      const candidate = state.highlighted !== null ? state.highlighted
        : state.choiceGroup >= 0 ? groups[state.choiceGroup].first : null;
      if (candidate === null) return;
      const trace = data.traces[String(candidate)];
      if (!trace) {
        el("p", { text: "Candidate " + candidate + " was not traced." }, box);
        return;
      }
      el("p", { text: "Candidate " + candidate + ": first evaluation episode, " + trace.steps + " steps" +
                (data.deterministic ? "." : " (one sample episode of a stochastic environment).") }, box);
      if (layout && trace.positions.length) drawLayout(box, layout, trace);
      drawReturns(box, trace);
    } });
  }
  function drawLayout(box, layout, trace) {
    const cell = Math.max(8, Math.min(40, Math.floor(520 / Math.max(layout.rows, layout.cols))));
    if (layout.kind === "grid") {
      const svg = el("svg:svg", { width: layout.cols * cell, height: layout.rows * cell, class: "map" }, box);
      for (let r = 0; r < layout.rows; ++r) {
        for (let c = 0; c < layout.cols; ++c) {
          el("svg:rect", { x: c * cell, y: r * cell, width: cell, height: cell,
                           class: layout.walls[r * layout.cols + c] ? "cell-wall" : "cell-open" }, svg);
        }
      }
      for (const mark of layout.marks) {
        el("svg:rect", { x: mark.col * cell + 1, y: mark.row * cell + 1, width: cell - 2, height: cell - 2,
                         class: "cell-mark" }, svg);
        el("svg:text", { x: (mark.col + 0.5) * cell, y: (mark.row + 0.5) * cell, class: "cell-label",
                         text: mark.label }, svg);
      }
      const pts = [];
      for (let i = 0; i < trace.positions.length; i += 2) {
        pts.push(((trace.positions[i + 1] + 0.5) * cell) + "," + ((trace.positions[i] + 0.5) * cell));
      }
      el("svg:polyline", { class: "path", points: pts.join(" ") }, svg);
      const [sx, sy] = pts[0].split(",");
      el("svg:circle", { class: "path-start", cx: sx, cy: sy, r: cell / 4 }, svg);
    } else {  // a binary tree: row r holds 2^r nodes
      const width = Math.max(520, layout.cols * 9), rowHeight = 40;
      const svg = el("svg:svg", { width: width, height: layout.rows * rowHeight + 20, class: "map" }, box);
      const x = (r, p) => (p + 0.5) * width / Math.pow(2, r), y = (r) => 10 + r * rowHeight;
      for (let r = 0; r < layout.rows; ++r) {
        for (let p = 0; p < Math.pow(2, r); ++p) {
          el("svg:circle", { class: "tree-node", cx: x(r, p), cy: y(r), r: r === layout.rows - 1 ? 2.5 : 4 }, svg);
        }
      }
      const pts = [];
      for (let i = 0; i < trace.positions.length; i += 2) pts.push(x(trace.positions[i], trace.positions[i + 1]) + "," + y(trace.positions[i]));
      el("svg:polyline", { class: "path", points: pts.join(" ") }, svg);
      const last = trace.positions.length - 2;
      el("svg:text", { x: x(trace.positions[last], trace.positions[last + 1]), y: y(trace.positions[last]) + 14,
                       "text-anchor": "middle", text: "leaf " + trace.positions[last + 1] }, svg);
    }
  }
  function drawReturns(box, trace) {
    // trace.returns: the cumulative return of every objective at trace.at steps.
    if (!trace.returns.length) return;
    const width = 560, height = 220, m = { l: 50, r: 120, t: 10, b: 28 };
    const svg = el("svg:svg", { width: width, height: height, class: "returns" }, box);
    let lo = Infinity, hi = -Infinity;
    for (const row of trace.returns) for (const v of row) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (lo === hi) { lo -= 1; hi += 1; }
    const steps = trace.at[trace.at.length - 1] || 1;
    const sx = (t) => m.l + t / steps * (width - m.l - m.r);
    const sy = (v) => m.t + (height - m.t - m.b) * (1 - (v - lo) / (hi - lo));
    for (const t of ticks(lo, hi, 4)) {
      el("svg:line", { class: "grid-line", x1: m.l, x2: width - m.r, y1: sy(t), y2: sy(t) }, svg);
      el("svg:text", { x: m.l - 4, y: sy(t) + 3, "text-anchor": "end", text: fmt(t) }, svg);
    }
    el("svg:text", { x: (m.l + width - m.r) / 2, y: height - 6, "text-anchor": "middle",
                     text: "step (cumulative undiscounted return)" }, svg);
    const colours = ["#2b6cb0", "#dd6b20", "#2f855a", "#9b2c2c", "#6b46c1", "#b7791f"];
    names.forEach((n, i) => {
      const col = colours[i % colours.length];
      const pts = trace.returns.map((row, j) => sx(trace.at[j]) + "," + sy(row[data.objectives[i]]));
      el("svg:polyline", { points: pts.join(" "), fill: "none", stroke: col, "stroke-width": 2 }, svg);
      el("svg:text", { x: width - m.r + 6, y: m.t + 12 + 14 * i, text: n, style: "fill:" + col }, svg);
    });
  }

  // --- Choice and highlight ---
  function update() { for (const v of views) v.update(); }
  function setHighlight(candidate) { state.highlighted = candidate; update(); }
  function setWeights(weight) {
    if (!Array.isArray(weight) || weight.length !== k) throw new Error("setWeights needs " + k + " values");
    state.weight = weight.slice();
    syncControls();
    reselect();
  }
  function chooseCandidate(candidate) {
    const g = groups.findIndex((x) => x.first === candidate);
    if (g >= 0) { state.choiceGroup = g; update(); }
  }
  // The candidates the library would select for each weight (an array of k values each).
  function selectAll(weights, utility) {
    const u = utility || utilityFromControls();
    return weights.map((w) => { const g = selectGroup(w, u); return g < 0 ? null : groups[g].first; });
  }
  function drawnPoints(layer) {
    const seen = new Set(), out = [];
    for (const node of document.querySelectorAll('#plots [data-layer="' + layer + '"]')) {
      const v = node.getAttribute("data-v");
      if (!seen.has(v)) { seen.add(v); out.push(v.split(",").map(Number)); }
    }
    return out;
  }

  header();
  plots();
  choicesTable();
  controls();
  traceView();
  syncControls();
  reselect();
  window.mofbExplorer = {
    data: data, select: (w, u) => { const g = selectGroup(w, u || utilityFromControls()); return g < 0 ? null : groups[g].first; },
    selectAll: selectAll, setWeights: setWeights, drawnPoints: drawnPoints, reselectAll: reselectAll,
    automaticChebyshev: automaticChebyshev, ready: true,
    // Milliseconds from the start of navigation until the page was drawn.
    loadMs: performance.now(),
  };
})();
