// The JSON API (docs/view-api.md), live or pre-rendered (`mayaio view --static`).
"use strict";

const Api = (() => {
  const mode = document.querySelector('meta[name="mayaio-mode"]').content;
  const isStatic = mode === "static";
  const token = new URLSearchParams(location.search).get("token") || "";
  const pending = new Map();

  // Static answers arrive as scripts calling mayaioStatic(path, value).
  window.mayaioStatic = (path, value) => {
    const p = pending.get(path);
    if (p) p.resolve(value);
  };

  function loadStatic(path) {
    if (!pending.has(path)) {
      let resolve, reject;
      const promise = new Promise((a, b) => { resolve = a; reject = b; });
      pending.set(path, { promise, resolve, reject });
      const s = document.createElement("script");
      s.src = "api/" + path + ".js";
      s.onerror = () => reject(new Error("not in this static page: " + path));
      s.onload = () => s.remove();
      document.head.appendChild(s);
    }
    return pending.get(path).promise;
  }

  function url(path, params) {
    const q = new URLSearchParams(params || {});
    const qs = q.toString();
    return "/api/" + path + (qs ? "?" + qs : "");
  }

  async function fetchOk(path, params) {
    const r = await fetch(url(path, params), { headers: { "X-Mayaio-Token": token } });
    if (!r.ok) {
      let msg = r.status + " " + r.statusText;
      try { msg = (await r.json()).error || msg; } catch (e) { /* not JSON */ }
      throw new Error(msg);
    }
    return r;
  }

  async function json(path, params) {
    if (isStatic) {
      const v = await loadStatic(path);
      if (v && v.error && v.status) throw new Error(v.error);
      return v;
    }
    return (await fetchOk(path, params)).json();
  }

  async function binary(path, params) {
    if (isStatic) {
      const b64 = await loadStatic(path);
      if (typeof b64 !== "string") throw new Error((b64 && b64.error) || "no data");
      return (await fetch("data:application/octet-stream;base64," + b64)).arrayBuffer();
    }
    return (await fetchOk(path, params)).arrayBuffer();
  }

  // A frame blob: MIOF, u32 header length, JSON header, samples, depth (see picture.rs).
  function parseFrame(buf) {
    const dv = new DataView(buf);
    const magic = String.fromCharCode(dv.getUint8(0), dv.getUint8(1), dv.getUint8(2), dv.getUint8(3));
    if (magic !== "MIOF") throw new Error("not a frame blob");
    const n = dv.getUint32(4, true);
    const h = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 8, n)));
    let colour = null;
    if (h.colour_bytes > 0) {
      colour = h.bits === 16
        ? new Uint16Array(buf, h.colour_offset, h.colour_bytes / 2)
        : new Uint8Array(buf, h.colour_offset, h.colour_bytes);
    }
    const depth = h.depth_bytes > 0 ? new Float32Array(buf, h.depth_offset, h.depth_bytes / 4) : null;
    return { ...h, colour, depth, bytes: buf.byteLength };
  }

  return { isStatic, token, json, binary, parseFrame };
})();
