// Curves like the graph editor: pan (drag) and zoom (wheel; shift: values only, alt:
// time only), keys, tangent handles, infinity shown past the keys, a value readout at the
// cursor. Every value drawn was evaluated by the library (the eval endpoint); the page
// only connects the samples it is given.
"use strict";

const CurveView = (() => {
  const $ = (id) => document.getElementById(id);
  const canvas = $("plot");
  const ctx = canvas.getContext("2d");
  const COLOURS = ["#e8665f", "#6fcf6f", "#5fa8e8", "#e0c050", "#c080e0", "#50d0d0"];
  let item = null, list = [], shown = [];   // shown: {index, detail, samples, colour}
  const view = { t0: 0, t1: 100, v0: -1, v1: 1 };
  let cursor = null;

  function px(t) { return (t - view.t0) / (view.t1 - view.t0) * canvas.width; }
  function py(v) { return canvas.height - (v - view.v0) / (view.v1 - view.v0) * canvas.height; }
  function tAt(x) { return view.t0 + x / canvas.width * (view.t1 - view.t0); }
  function vAt(y) { return view.v0 + (canvas.height - y) / canvas.height * (view.v1 - view.v0); }

  function ticks(lo, hi, n) {
    const span = hi - lo;
    if (!(span > 0)) return [];
    const raw = span / n, p = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw);
    const out = [];
    for (let x = Math.ceil(lo / step) * step; x <= hi && out.length < 200; x += step) out.push(+x.toPrecision(12));
    return out;
  }

  function resize() {
    const r = canvas.getBoundingClientRect();
    canvas.width = Math.max(1, Math.round(r.width));
    canvas.height = Math.max(1, Math.round(r.height));
  }

  function paint() {
    ctx.fillStyle = "#262626";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.font = "11px system-ui";
    ctx.lineWidth = 1;
    for (const t of ticks(view.t0, view.t1, 10)) {
      ctx.strokeStyle = "#333"; ctx.beginPath(); ctx.moveTo(px(t) + 0.5, 0); ctx.lineTo(px(t) + 0.5, canvas.height); ctx.stroke();
      ctx.fillStyle = "#888"; ctx.fillText(String(t), px(t) + 3, canvas.height - 4);
    }
    for (const v of ticks(view.v0, view.v1, 8)) {
      ctx.strokeStyle = v === 0 ? "#555" : "#333"; ctx.beginPath(); ctx.moveTo(0, py(v) + 0.5); ctx.lineTo(canvas.width, py(v) + 0.5); ctx.stroke();
      ctx.fillStyle = "#888"; ctx.fillText(String(v), 3, py(v) - 3);
    }
    const handles = $("show-handles").checked;
    for (const c of shown) {
      const d = c.detail, s = c.samples;
      if (!s) continue;
      const range = d.time_range || [-Infinity, Infinity];
      // Inside the keys solid, infinity dashed.
      for (const inside of [false, true]) {
        ctx.strokeStyle = c.colour; ctx.lineWidth = inside ? 1.6 : 1.2;
        ctx.setLineDash(inside ? [] : [5, 4]);
        ctx.beginPath();
        let pen = false;
        for (let i = 0; i < s.times.length; i++) {
          const t = s.times[i], v = s.values[i];
          const isIn = t >= range[0] && t <= range[1];
          if (isIn !== inside || !Number.isFinite(v)) { pen = false; continue; }
          if (pen) ctx.lineTo(px(t), py(v)); else { ctx.moveTo(px(t), py(v)); pen = true; }
        }
        ctx.stroke();
      }
      ctx.setLineDash([]);
      for (const k of d.keys) {
        const x = px(k.time), y = py(k.value);
        if (handles) {
          ctx.strokeStyle = "#aaa";
          for (const h of [k.in_handle, k.out_handle]) {
            ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(px(h[0]), py(h[1])); ctx.stroke();
            ctx.fillStyle = "#ccc"; ctx.fillRect(px(h[0]) - 2, py(h[1]) - 2, 4, 4);
          }
        }
        ctx.fillStyle = k.breakdown ? "#5ff" : "#fff";
        ctx.fillRect(x - 3, y - 3, 6, 6);
      }
      if (d.time_range) {
        ctx.fillStyle = c.colour;
        ctx.fillText("pre: " + d.pre_infinity, Math.max(4, px(d.time_range[0]) - 90), 14 + 12 * shown.indexOf(c));
        ctx.fillText("post: " + d.post_infinity, Math.min(canvas.width - 90, px(d.time_range[1]) + 6), 14 + 12 * shown.indexOf(c));
      }
    }
    if (cursor) {
      ctx.strokeStyle = "#777"; ctx.beginPath(); ctx.moveTo(cursor.x + 0.5, 0); ctx.lineTo(cursor.x + 0.5, canvas.height); ctx.stroke();
    }
  }

  let fetchSeq = 0, fetchTimer = null;
  function refetch() {
    clearTimeout(fetchTimer);
    fetchTimer = setTimeout(async () => {
      const seq = ++fetchSeq;
      const n = Math.min(4000, Math.max(64, Math.round(canvas.width / 2)));
      await Promise.all(shown.map(async (c) => {
        const s = await Api.json("item/" + item.id + "/curve/" + c.index + "/eval", { from: view.t0, to: view.t1, n });
        if (seq === fetchSeq) c.samples = s;
      }));
      if (seq === fetchSeq) { paint(); document.body.dataset.curvesDrawn = "1"; }
    }, 30);
  }

  function frameAll() {
    let t0 = Infinity, t1 = -Infinity, v0 = Infinity, v1 = -Infinity;
    for (const c of shown) {
      const d = c.detail;
      for (const k of d.keys) { t0 = Math.min(t0, k.time); t1 = Math.max(t1, k.time); v0 = Math.min(v0, k.value); v1 = Math.max(v1, k.value); }
    }
    if (!Number.isFinite(t0)) return;
    if (t1 - t0 < 1e-9) { t0 -= 1; t1 += 1; }
    if (v1 - v0 < 1e-9) { v0 -= 1; v1 += 1; }
    const mt = (t1 - t0) * 0.1, mv = (v1 - v0) * 0.15;
    Object.assign(view, { t0: t0 - mt, t1: t1 + mt, v0: v0 - mv, v1: v1 + mv });
    refetch();
  }

  async function toggleCurve(index, on) {
    const at = shown.findIndex((c) => c.index === index);
    if (!on && at >= 0) shown.splice(at, 1);
    if (on && at < 0) {
      const detail = await Api.json("item/" + item.id + "/curve/" + index);
      shown.push({ index, detail, samples: null, colour: COLOURS[index % COLOURS.length] });
    }
    for (const r of $("curve-list").querySelectorAll(".row")) r.classList.toggle("selected", shown.some((c) => c.index === +r.dataset.index));
    frameAll();
  }

  async function readout(x) {
    const t = tAt(x);
    const parts = ["t " + t.toFixed(3)];
    for (const c of shown) {
      let v;
      if (Api.isStatic && c.samples) {
        // Nearest pre-evaluated sample.
        const s = c.samples;
        let best = 0;
        for (let i = 1; i < s.times.length; i++) if (Math.abs(s.times[i] - t) < Math.abs(s.times[best] - t)) best = i;
        v = s.values[best];
      } else {
        const s = await Api.json("item/" + item.id + "/curve/" + c.index + "/eval", { from: t, to: t + 1e-9, n: 2 });
        v = s.values[0];
      }
      parts.push(c.detail.name + " " + (+v).toPrecision(7));
    }
    $("readout").value = parts.join("   ");
  }

  function bind() {
    window.addEventListener("resize", () => { if (!$("curve-view").hidden) { resize(); refetch(); } });
    $("frame-curves").addEventListener("click", frameAll);
    $("show-handles").addEventListener("change", paint);
    let drag = null;
    canvas.addEventListener("mousedown", (e) => { drag = { x: e.offsetX, y: e.offsetY, v: { ...view } }; });
    window.addEventListener("mouseup", () => { drag = null; });
    let readTimer = null;
    canvas.addEventListener("mousemove", (e) => {
      cursor = { x: e.offsetX, y: e.offsetY };
      if (drag) {
        const dt = (e.offsetX - drag.x) / canvas.width * (drag.v.t1 - drag.v.t0);
        const dv = (e.offsetY - drag.y) / canvas.height * (drag.v.v1 - drag.v.v0);
        Object.assign(view, { t0: drag.v.t0 - dt, t1: drag.v.t1 - dt, v0: drag.v.v0 + dv, v1: drag.v.v1 + dv });
        refetch();
      }
      paint();
      clearTimeout(readTimer);
      readTimer = setTimeout(() => readout(e.offsetX), 20);
    });
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      const f = Math.pow(1.0015, e.deltaY);
      const t = tAt(e.offsetX), v = vAt(e.offsetY);
      if (!e.shiftKey) { view.t0 = t - (t - view.t0) * f; view.t1 = t + (view.t1 - t) * f; }
      if (!e.altKey) { view.v0 = v - (v - view.v0) * f; view.v1 = v + (view.v1 - v) * f; }
      refetch();
    }, { passive: false });
    document.addEventListener("keydown", (e) => {
      if (!$("curve-view").hidden && e.key === "f" && e.target.tagName !== "INPUT") frameAll();
    });
  }

  async function open(it, pick) {
    item = it;
    shown = [];
    resize();
    list = await Api.json("item/" + it.id + "/curves");
    const box = $("curve-list");
    box.innerHTML = "";
    for (const c of list) {
      const r = document.createElement("div");
      r.className = "row";
      r.dataset.index = c.index;
      r.dataset.name = c.name;
      const sw = document.createElement("span");
      sw.className = "swatch"; sw.style.background = COLOURS[c.index % COLOURS.length];
      r.append(sw, c.name + "  ", Object.assign(document.createElement("span"), { className: "type", textContent: c.keys + " keys" }));
      r.addEventListener("click", () => toggleCurve(c.index, !shown.some((s) => s.index === c.index)));
      box.append(r);
    }
    const first = pick ? list.find((c) => c.node === pick || c.name === pick) : list[0];
    if (first) await toggleCurve(first.index, true);
    else paint();
  }

  bind();
  return { open, view, shown: () => shown };
})();
