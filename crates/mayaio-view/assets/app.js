// The shell: the item tabs, switching views, the status line.
"use strict";

const App = (() => {
  const $ = (id) => document.getElementById(id);
  let items = [];
  const views = { image: "image-view", sequence: "image-view", scene: "scene-view", curves: "curve-view" };

  function status(msg, bad) {
    const s = $("status");
    s.textContent = msg || "";
    s.classList.toggle("error", !!bad);
  }

  function show(viewId) {
    for (const v of document.querySelectorAll(".view")) v.hidden = v.id !== viewId;
  }

  function mark(id) {
    for (const b of $("items").querySelectorAll("button")) b.classList.toggle("on", +b.dataset.id === id);
  }

  async function select(id) {
    const it = items.find((i) => i.id === id);
    if (!it) return;
    mark(id);
    show(views[it.kind]);
    document.body.dataset.kind = it.kind;
    try {
      if (it.kind === "image" || it.kind === "sequence") {
        const detail = await Api.json("item/" + id);
        await ImageView.open({ ...it, ...detail });
      } else if (it.kind === "scene") {
        await SceneView.open(it);
      } else {
        await CurveView.open(it);
      }
    } catch (e) { status(e.message, true); }
  }

  async function showCurves(it, pick) {
    show("curve-view");
    try { await CurveView.open(it, pick); } catch (e) { status(e.message, true); }
  }

  async function start() {
    try {
      const v = await Api.json("items");
      items = v.items;
      const nav = $("items");
      for (const it of items) {
        const b = document.createElement("button");
        b.dataset.id = it.id;
        b.dataset.kind = it.kind;
        b.textContent = it.name + (it.frames > 1 ? " [" + it.frames + "]" : "");
        b.title = it.kind;
        b.addEventListener("click", () => select(it.id));
        nav.append(b);
      }
      const want = +(new URLSearchParams(location.search).get("item") || 0);
      await select(items.some((i) => i.id === want) ? want : items[0].id);
      document.body.dataset.ready = "1";
    } catch (e) {
      status(e.message, true);
    }
  }

  window.addEventListener("DOMContentLoaded", start);
  return { status, items: () => items, select, showCurves };
})();
