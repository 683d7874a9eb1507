// Scenes: the outliner (DAG with shapes, instances, namespaces, referenced nodes), other
// nodes by type, a node's typed attribute values and connections, script nodes with
// when Maya would run them. Read-only; nothing in the scene is run.
"use strict";

const SceneView = (() => {
  const $ = (id) => document.getElementById(id);
  let item = null, summary = null, selected = null;
  const scripts = new Map();   // node id -> script info

  function el(tag, attrs, ...kids) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "class") e.className = v; else if (k.startsWith("data-")) e.setAttribute(k, v); else e[k] = v;
    }
    for (const k of kids) if (k != null) e.append(k);
    return e;
  }

  function splitNs(name) {
    const i = name.lastIndexOf(":");
    return i < 0 ? ["", name] : [name.slice(0, i + 1), name.slice(i + 1)];
  }

  // One outliner row; `depth` indents it.
  function row(n, depth) {
    const [ns, leaf] = splitNs(n.name);
    const cls = ["row"];
    if (n.shape) cls.push("shape");
    if (n.instance) cls.push("instance");
    if (n.referenced != null) cls.push("referenced");
    if (scripts.has(n.id)) cls.push("script");
    const tw = el("span", { class: "tw" }, n.children > 0 && !n.instance ? "▸" : "");
    const r = el("div", {
      class: cls.join(" "), role: "treeitem",
      "data-id": n.id, "data-depth": depth, "data-name": n.name, "data-type": n.type || "?",
      "data-instance": n.instance ? "1" : "0", "data-children": n.children,
    }, tw, el("span", { class: "ns" }, ns), el("span", { class: "name" }, leaf), el("span", { class: "type" }, n.type || "?"));
    if (n.parents > 1) r.append(el("span", { class: "badge" }, n.instance ? "instance" : n.parents + " parents"));
    r.style.paddingLeft = (4 + depth * 14) + "px";
    const kids = el("div", { class: "kids", role: "group" });
    kids.hidden = true;
    const wrap = el("div", {}, r, kids);
    r.addEventListener("click", (e) => {
      if (e.target === tw) toggle(r, kids); else select(n.id);
    });
    r.addEventListener("dblclick", () => toggle(r, kids));
    return wrap;
  }

  async function toggle(r, kids, open) {
    const n = +r.dataset.children;
    if (!n || r.dataset.instance === "1") return;
    const want = open === undefined ? kids.hidden : open;
    if (want && !kids.dataset.loaded) {
      const v = await Api.json("item/" + item.id + "/node/" + r.dataset.id);
      for (const c of v.children) kids.append(row(c, +r.dataset.depth + 1));
      kids.dataset.loaded = "1";
    }
    kids.hidden = !want;
    r.querySelector(".tw").textContent = want ? "▾" : "▸";
  }

  // Expands every row, breadth first, up to `limit` rows (instances stay closed, as in
  // `mayaio tree`).
  async function expandAll(limit = 5000) {
    let count = 0;
    for (;;) {
      const closed = [...$("outliner").querySelectorAll(".row")].filter((r) => {
        const kids = r.nextElementSibling;
        return +r.dataset.children > 0 && r.dataset.instance !== "1" && kids.hidden;
      });
      if (!closed.length || count > limit) break;
      await Promise.all(closed.map((r) => toggle(r, r.nextElementSibling, true)));
      count += closed.length;
    }
    document.body.dataset.expanded = "1";
  }

  // A typed value ({"type": ..., "value": ...}) as text: numbers with their unit kind,
  // enum labels, strings, arrays (cut ones end with "… N more").
  function valueText(v) {
    if (v == null) return "";
    if (typeof v !== "object") return String(v);
    if (Array.isArray(v)) return v.map((x) => (x && x.more ? "… " + x.more + " more" : valueText(x))).join(" ");
    if (v.type !== undefined && "value" in v) return valueText(v.value);
    const unit = v.unit && v.unit !== "none" && v.unit !== "unitless" ? " (" + v.unit + ")" : "";
    if (Array.isArray(v.values)) return valueText(v.values) + unit;
    if ("index" in v && "name" in v) return (v.name || "") + " [" + v.index + "]";
    if ("text" in v) return v.text;
    if ("value" in v) return valueText(v.value) + unit;
    return JSON.stringify(v);
  }

  function table(headers, rows) {
    const t = el("table", {});
    const h = t.createTHead().insertRow();
    for (const x of headers) h.append(el("th", {}, x));
    const b = t.createTBody();
    for (const r of rows) {
      const tr = b.insertRow();
      for (const c of r) tr.insertCell().append(c == null ? "" : c);
    }
    return t;
  }

  function nodeLink(id, name) {
    const a = el("a", { class: "node-link" }, name);
    a.addEventListener("click", () => select(id));
    return a;
  }

  async function select(id) {
    selected = id;
    for (const r of $("outliner").querySelectorAll(".row")) r.classList.toggle("selected", +r.dataset.id === id);
    const box = $("node");
    try {
      const n = await Api.json("item/" + item.id + "/node/" + id);
      if (selected !== id) return;
      box.innerHTML = "";
      box.append(el("h2", {}, n.name, el("span", { class: "badge" }, n.type || "?")));
      const facts = [["path", n.path], ["uuid", n.uuid], ["origin", n.origin], ["line", n.line],
        ["namespace", n.namespace || "(root)"], ["reference", n.referenced != null ? "#" + n.referenced : null]];
      if (n.paths && n.paths.length > 1) facts.push(["instanced", n.paths.join("  ")]);
      if (n.parents.length) facts.push(["parents", n.parents.map((p) => p.name).join(", ")]);
      box.append(table(["", ""], facts.filter((f) => f[1] != null && f[1] !== "")));
      if (n.script) {
        const s = n.script;
        const alert = el("div", { class: "script-alert" },
          el("strong", {}, s.runs_on_open ? "Maya runs this " + s.language + " code when the file opens" : "script node (" + s.language + ")"),
          " — trigger: " + s.timing + ". It is shown here, never run.");
        box.append(alert);
        if (s.before) box.append(el("h3", {}, "before (.b)"), el("pre", {}, s.before));
        if (s.after) box.append(el("h3", {}, "after (.a)"), el("pre", {}, s.after));
      }
      if (n.anim_curve) {
        const b = el("button", {}, "plot this curve");
        b.addEventListener("click", () => App.showCurves(item, n.name));
        box.append(b);
      }
      box.append(el("h3", {}, "attributes (" + n.attributes.length + ")"));
      box.append(table(["attribute", "type", "value"], n.attributes.map((a) => a.error
        ? ["line " + a.line, "error", a.error]
        : [a.plug + (a.attribute && a.attribute !== a.plug ? "  (" + a.attribute + ")" : ""), a.type || (a.value && a.value.type) || "", valueText(a.value) + (a.size != null ? "  [size " + a.size + "]" : "")])));
      const conn = (list, up) => table(up ? ["from", "to", "node"] : ["from", "to", "node"],
        list.map((c) => [c.source, c.destination, nodeLink(c.node, c.node_name + " (" + (c.node_type || "?") + ")")]));
      box.append(el("h3", {}, "upstream (" + n.upstream.length + ")"), conn(n.upstream, true));
      box.append(el("h3", {}, "downstream (" + n.downstream.length + ")"), conn(n.downstream, false));
    } catch (e) { App.status(e.message, true); }
  }

  function showSummary() {
    const s = summary.scene;
    const box = $("scene-summary");
    box.innerHTML = "";
    box.append(el("h2", {}, item.name));
    const facts = [["Maya", s.version], ["codeset", s.codeset], ["units", s.units.linear + ", " + s.units.angular + ", " + s.units.time],
      ["nodes", s.nodes], ["connections", s.connections]];
    if (s.foreign_statements) facts.push(["foreign statements", s.foreign_statements + " (never run)"]);
    box.append(table(["", ""], facts));
    if (summary.audit) box.append(el("div", { class: "script-alert" }, "audit: " + JSON.stringify(summary.audit)));
    if (s.script_nodes.length) {
      box.append(el("h3", {}, "script nodes"));
      box.append(table(["node", "trigger", "language", ""], s.script_nodes.map((x) => [
        x.id != null ? nodeLink(x.id, x.name) : x.name, x.timing, x.language,
        x.runs_on_open ? el("span", { class: "badge bad" }, "runs on open") : el("span", { class: "badge" }, "on demand")])));
    }
    if (s.references.length) {
      box.append(el("h3", {}, "references"));
      box.append(table(["namespace", "path", "status", "found"], s.references.map((r) => [
        r.namespace || r.prefix || "", r.path, (r.deferred ? "deferred, " : "") + JSON.stringify(r.status), r.found || ""])));
    }
    if (s.problems.length) {
      box.append(el("h3", {}, "problems"));
      box.append(el("pre", {}, s.problems.join("\n")));
    }
  }

  async function open(it) {
    item = it;
    summary = await Api.json("item/" + it.id);
    scripts.clear();
    for (const x of summary.scene.script_nodes) if (x.id != null) scripts.set(x.id, x);
    showSummary();
    $("node").innerHTML = "";
    const o = $("outliner");
    o.innerHTML = "";
    for (const n of summary.scene.roots) o.append(row(n, 0));
    const other = $("other-types");
    other.innerHTML = "";
    summary.scene.other_types.forEach((t, k) => {
      const r = el("div", { class: "row", "data-type-index": k }, el("span", { class: "tw" }, "▸"), el("span", { class: "name" }, t.type), el("span", { class: "type" }, String(t.count)));
      const kids = el("div", { class: "kids" });
      kids.hidden = true;
      r.addEventListener("click", async () => {
        if (!kids.dataset.loaded) {
          const v = await Api.json("item/" + it.id + "/type/" + k);
          for (const n of v.nodes) kids.append(row(n, 1));
          kids.dataset.loaded = "1";
        }
        kids.hidden = !kids.hidden;
        r.querySelector(".tw").textContent = kids.hidden ? "▸" : "▾";
      });
      other.append(r, kids);
    });
    $("show-curves").hidden = !summary.scene.other_types.some((t) => t.type.startsWith("animCurve"));
    if (s0()) select(s0());
  }
  function s0() { const x = summary.scene.script_nodes.find((s) => s.runs_on_open && s.id != null); return x && x.id; }

  $("expand-all").addEventListener("click", () => expandAll());
  $("collapse-all").addEventListener("click", () => { if (item) open(item); });
  $("show-curves").addEventListener("click", () => App.showCurves(item));
  return { open, expandAll, select };
})();
