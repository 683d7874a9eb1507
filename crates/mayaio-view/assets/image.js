// Pictures, depth maps and sequences: display transforms of the stored values the
// library decoded (channel, exposure, gamma, sRGB, unpremultiply, Z range), zoom and
// pan with nearest-neighbour pixels when enlarged, A/B wipe and difference, the pixel
// probe, and a flipbook whose frames the server decodes ahead and caches.
"use strict";

const ImageView = (() => {
  const $ = (id) => document.getElementById(id);
  const canvas = $("canvas");
  const ctx = canvas.getContext("2d");
  const S = {
    item: null, frame: 0, channel: "rgb", exposure: 0, gamma: 1, display: "raw",
    unpremult: false, zNear: null, zFar: null, zoom: 1, panX: 0, panY: 0, fitted: false,
    compare: null, compareMode: "wipe", wipe: 0.5, playing: false, fps: 24, loop: true,
    version: 0, probe: null,
  };
  const raw = new Map();       // "item:frame" -> parsed frame
  const rawOrder = [];         // least recent first
  const RAW_BUDGET = 768 << 20;
  const BITMAP_BUDGET = 1024 << 20;
  let rawBytes = 0, bitmapBytes = 0;
  const shown = new Map();     // frame index -> {version, bitmap}, least recent first
  const inflight = new Map();  // "item:frame" -> promise
  const stats = { shown: 0, fps: 0, frame: 0, firstImageMs: null, drawn: 0 };
  window.mayaioStats = stats;

  function key(item, f) { return item + ":" + f; }

  function remember(k, fr) {
    raw.set(k, fr);
    rawOrder.push(k);
    rawBytes += fr.bytes;
    while (rawBytes > RAW_BUDGET && rawOrder.length > 1) {
      const old = rawOrder.shift();
      const o = raw.get(old);
      if (o) rawBytes -= o.bytes;
      raw.delete(old);
    }
  }

  function loadFrame(itemId, f, ahead) {
    const k = key(itemId, f);
    if (raw.has(k)) return Promise.resolve(raw.get(k));
    if (inflight.has(k)) return inflight.get(k);
    const params = ahead === undefined ? {} : { ahead };
    const p = Api.binary("item/" + itemId + "/frame/" + f, params).then((buf) => {
      const fr = Api.parseFrame(buf);
      remember(k, fr);
      inflight.delete(k);
      return fr;
    }, (e) => { inflight.delete(k); throw e; });
    inflight.set(k, p);
    return p;
  }

  // ---- display transforms ------------------------------------------------------------
  function transferLut(size, maxIn) {
    const lut = new Uint8ClampedArray(size);
    const gain = Math.pow(2, S.exposure);
    const invGamma = 1 / Math.max(S.gamma, 1e-3);
    for (let i = 0; i < size; i++) {
      let v = (i / maxIn) * gain;
      if (v > 0 && invGamma !== 1) v = Math.pow(v, invGamma);
      if (S.display === "srgb") v = v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055;
      lut[i] = Math.round(Math.min(Math.max(v, 0), 1) * 255);
    }
    return lut;
  }

  function channelIndex(fr, name) { return fr.channels.indexOf(name); }

  function depthRange(fr) {
    const st = fr.depth_stats || {};
    const near = S.zNear != null ? S.zNear : st.nearest;
    const far = S.zFar != null ? S.zFar : st.farthest;
    return [near || 0, far || 1];
  }

  // Writes the display of `fr` (or |fr - other|) into an ImageData.
  function render(fr, other) {
    const w = fr.width, h = fr.height, n = w * h;
    const out = new ImageData(w, h);
    const o = out.data;
    if (S.channel === "z" || !fr.colour) {
      if (!fr.depth) { o.fill(0); return out; }
      const [near, far] = depthRange(fr);
      const span = far - near || 1;
      const z = fr.depth, oz = other && other.depth;
      for (let i = 0; i < n; i++) {
        let v;
        if (oz) {
          const a = z[i] < 0 ? -1 / z[i] : 0, b = i < oz.length && oz[i] < 0 ? -1 / oz[i] : 0;
          v = Math.abs(a - b) / span * Math.pow(2, S.exposure);
        } else {
          const d = z[i] < 0 ? -1 / z[i] : NaN;
          // Near is white, far dark grey, nothing hit black (as `mayaio image view`).
          v = d === d ? 1 - 0.8 * Math.min(Math.max((d - near) / span, 0), 1) : 0;
        }
        const g = Math.round(Math.min(Math.max(v, 0), 1) * 255);
        const j = i * 4;
        o[j] = o[j + 1] = o[j + 2] = g; o[j + 3] = 255;
      }
      return out;
    }
    const nc = fr.channels.length;
    const max = fr.bits === 16 ? 65535 : 255;
    const src = fr.colour, os = other && other.colour;
    const gray = channelIndex(fr, "Y");
    const ia = channelIndex(fr, "A");
    const ir = gray >= 0 ? gray : channelIndex(fr, "R");
    const ig = gray >= 0 ? gray : channelIndex(fr, "G");
    const ib = gray >= 0 ? gray : channelIndex(fr, "B");
    const pick = { r: ir, g: ig, b: ib, a: ia }[S.channel];
    const needFloat = S.unpremult && ia >= 0 || !!os || S.channel === "l";
    const lut = needFloat ? transferLut(4096, 4095) : transferLut(max + 1, max);
    if (!needFloat) {
      // The common case in one tight loop: table lookups, one 32-bit store per pixel
      // (ImageData is RGBA bytes; a little-endian word is A B G R from the top).
      const o32 = new Uint32Array(o.buffer);
      if (S.channel === "rgb") {
        for (let i = 0, p = 0; i < n; i++, p += nc) {
          const r = ir >= 0 ? lut[src[p + ir]] : 0, g = ig >= 0 ? lut[src[p + ig]] : 0, b = ib >= 0 ? lut[src[p + ib]] : 0;
          o32[i] = 0xff000000 | (b << 16) | (g << 8) | r;
        }
      } else {
        for (let i = 0, p = 0; i < n; i++, p += nc) {
          const g = pick >= 0 ? lut[src[p + pick]] : 0;
          o32[i] = 0xff000000 | (g << 16) | (g << 8) | g;
        }
      }
      return out;
    }
    const onc = other ? other.channels.length : 0;
    const ow = other ? other.width : 0;
    for (let y = 0, i = 0; y < h; y++) {
      for (let x = 0; x < w; x++, i++) {
        const p = i * nc, j = i * 4;
        let r, g, b;
        if (!needFloat) {
          if (S.channel === "rgb") {
            r = ir >= 0 ? lut[src[p + ir]] : 0; g = ig >= 0 ? lut[src[p + ig]] : 0; b = ib >= 0 ? lut[src[p + ib]] : 0;
          } else {
            r = g = b = pick >= 0 ? lut[src[p + pick]] : 0;
          }
        } else {
          const val = (s, q, c) => (c >= 0 ? s[q + c] / max : 0);
          let vr = val(src, p, ir), vg = val(src, p, ig), vb = val(src, p, ib), va = val(src, p, ia);
          if (S.unpremult && ia >= 0 && S.channel !== "a") {
            if (va > 0) { vr /= va; vg /= va; vb /= va; } else { vr = vg = vb = 0; }
          }
          if (os) {
            const q = (y * ow + x) * onc;
            const inside = x < ow && y < other.height;
            const oc = (name) => channelIndex(other, name);
            const og = oc("Y");
            const pr = og >= 0 ? og : oc("R"), pg = og >= 0 ? og : oc("G"), pb = og >= 0 ? og : oc("B");
            const omax = other.bits === 16 ? 65535 : 255;
            const ov = (c) => (inside && c >= 0 ? os[q + c] / omax : 0);
            vr = Math.abs(vr - ov(pr)); vg = Math.abs(vg - ov(pg)); vb = Math.abs(vb - ov(pb));
            va = Math.abs(va - ov(oc("A")));
          }
          let sel;
          switch (S.channel) {
            case "rgb": sel = null; break;
            case "r": sel = vr; break;
            case "g": sel = vg; break;
            case "b": sel = vb; break;
            case "a": sel = va; break;
            default: sel = 0.2126 * vr + 0.7152 * vg + 0.0722 * vb; // luminance (Rec. 709)
          }
          const t = (v) => lut[Math.min(4095, Math.max(0, Math.round(v * 4095)))];
          if (sel === null) { r = t(vr); g = t(vg); b = t(vb); } else { r = g = b = t(sel); }
        }
        o[j] = r; o[j + 1] = g; o[j + 2] = b; o[j + 3] = 255;
      }
    }
    return out;
  }

  // The display of frame f for the current settings: cached, being made, or made now
  // (one render per frame and settings, however many callers ask).
  const rendering = new Map();
  function bitmapFor(f) {
    const v = S.version;
    if (shown.has(f) && shown.get(f).version === v) return Promise.resolve(shown.get(f).bitmap);
    const k = f + ":" + v;
    if (rendering.has(k)) return rendering.get(k);
    const p = (async () => {
      const t0 = performance.now();
      const fr = await loadFrame(S.item.id, f, S.playing ? 12 : undefined);
      const t1 = performance.now();
      let other = null;
      if (S.compare !== null && S.compareMode === "diff") {
        other = await loadFrame(S.compare, Math.min(f, S.compareFrames - 1));
      }
      const img = render(fr, other);
      const t2 = performance.now();
      const bitmap = await createImageBitmap(img);
      stats.last = { load: t1 - t0, render: t2 - t1, bitmap: performance.now() - t2 };
      if (v === S.version) keepBitmap(f, bitmap);
      return bitmap;
    })();
    rendering.set(k, p);
    p.finally(() => rendering.delete(k)).catch(() => {});
    return p;
  }

  // Rendered frames within a budget; the frame on screen is never dropped.
  function keepBitmap(f, bitmap) {
    const old = shown.get(f);
    if (old) { shown.delete(f); bitmapBytes -= old.bitmap.width * old.bitmap.height * 4; if (old.bitmap !== bitmap) old.bitmap.close(); }
    shown.set(f, { version: S.version, bitmap });
    bitmapBytes += bitmap.width * bitmap.height * 4;
    for (const [k, v] of shown) {
      if (bitmapBytes <= BITMAP_BUDGET) break;
      if (k === S.frame || k === f) continue;
      shown.delete(k);
      bitmapBytes -= v.bitmap.width * v.bitmap.height * 4;
      if (v.bitmap !== current) v.bitmap.close();
    }
  }

  let wipeBitmap = null;
  async function wipeFor(f) {
    if (S.compare === null || S.compareMode !== "wipe") return null;
    const of = Math.min(f, S.compareFrames - 1);
    const fr = await loadFrame(S.compare, of);
    if (wipeBitmap && wipeBitmap.version === S.version && wipeBitmap.f === of) return wipeBitmap.bitmap;
    const bitmap = await createImageBitmap(render(fr, null));
    wipeBitmap = { version: S.version, f: of, bitmap };
    return bitmap;
  }

  function invalidate() {
    reset();
    draw();
  }

  // New settings: every rendered frame is stale.
  function reset() {
    S.version++;
    for (const v of shown.values()) if (v.bitmap !== current) v.bitmap.close();
    shown.clear();
    bitmapBytes = 0;
  }

  // ---- drawing ------------------------------------------------------------------------
  let current = null;   // bitmap on screen
  let currentB = null;
  function resize() {
    const r = canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.round(r.width * dpr));
    canvas.height = Math.max(1, Math.round(r.height * dpr));
  }

  function fit(fr) {
    const pad = 0.98;
    S.zoom = Math.min(canvas.width / fr.width, canvas.height / fr.height) * pad;
    S.panX = (canvas.width - fr.width * S.zoom) / 2;
    S.panY = (canvas.height - fr.height * S.zoom) / 2;
    $("zoom-out").value = Math.round(S.zoom * 100) + "%";
  }

  function paint() {
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = "#1e1e1e";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    if (!current) return;
    // Nearest-neighbour when enlarged (pixels stay square) and during playback (cheaper);
    // smoothed when a still picture is reduced.
    ctx.imageSmoothingEnabled = S.zoom < 1 && !S.playing;
    const w = current.width * S.zoom, h = current.height * S.zoom;
    ctx.drawImage(current, S.panX, S.panY, w, h);
    if (currentB) {
      const cut = S.panX + S.wipe * w;
      ctx.save();
      ctx.beginPath();
      ctx.rect(cut, 0, canvas.width - cut, canvas.height);
      ctx.clip();
      ctx.drawImage(currentB, S.panX, S.panY, currentB.width * S.zoom, currentB.height * S.zoom);
      ctx.restore();
      ctx.strokeStyle = "#ff0";
      ctx.beginPath(); ctx.moveTo(cut + 0.5, 0); ctx.lineTo(cut + 0.5, canvas.height); ctx.stroke();
    }
    stats.drawn++;
  }

  let drawSeq = 0;
  async function draw() {
    if (!S.item) return;
    const seq = ++drawSeq;
    const f = S.frame;
    try {
      const bm = await bitmapFor(f);
      const bmB = await wipeFor(f);
      if (seq !== drawSeq) return;
      const fr = raw.get(key(S.item.id, f));
      current = bm; currentB = bmB;
      if (!S.fitted && fr) { fit(fr); S.fitted = true; }
      paint();
      if (stats.firstImageMs === null) {
        stats.firstImageMs = performance.now();
        document.body.dataset.firstImage = "1";
      }
      stats.frame = f;
      showFrameLabel();
      if (S.probe) probe(S.probe[0], S.probe[1]);
      App.status("");
    } catch (e) {
      if (seq === drawSeq) App.status(e.message, true);
    }
  }

  // ---- probe --------------------------------------------------------------------------
  function fmt(v) { return Number.isInteger(v) ? String(v) : v.toPrecision(7); }
  function probe(x, y) {
    const fr = S.item && raw.get(key(S.item.id, S.frame));
    const t = $("probe");
    if (!fr || x < 0 || y < 0 || x >= fr.width || y >= fr.height) { t.innerHTML = ""; return; }
    S.probe = [x, y];
    const rows = [["x, y", x + ", " + y + " (from the top-left)"], ["file row", String(fr.height - 1 - y)]];
    const i = y * fr.width + x;
    const max = fr.bits === 16 ? 65535 : 255;
    if (fr.colour) {
      fr.channels.forEach((c, k) => {
        const v = fr.colour[i * fr.channels.length + k];
        rows.push([c, v + "  (" + (v / max).toFixed(5) + ")"]);
      });
    }
    if (fr.depth) {
      const z = fr.depth[i];
      rows.push(["Z", fmt(z)]);
      rows.push(["distance", z < 0 ? (-1 / z).toFixed(6) : "nothing hit"]);
    }
    t.innerHTML = "";
    for (const [k, v] of rows) {
      const tr = t.insertRow();
      tr.insertCell().textContent = k;
      const td = tr.insertCell(); td.textContent = v; td.className = "num";
      tr.dataset.channel = k;
    }
  }

  function toImage(ev) {
    const r = canvas.getBoundingClientRect();
    const dpr = canvas.width / r.width;
    const sx = (ev.clientX - r.left) * dpr, sy = (ev.clientY - r.top) * dpr;
    return [Math.floor((sx - S.panX) / S.zoom), Math.floor((sy - S.panY) / S.zoom), sx, sy];
  }

  // ---- header panel -------------------------------------------------------------------
  async function showInfo() {
    const t = $("info");
    t.innerHTML = "";
    try {
      const v = await Api.json("item/" + S.item.id + "/frame/" + S.frame + "/info");
      const rows = [];
      rows.push(["format", v.format]);
      rows.push(["size", v.width + " × " + v.height]);
      rows.push(["channels", (v.channels || []).join(" ") + (v.depth ? " + Z" : "")]);
      if (v.bits) rows.push(["bits", v.bits]);
      if (v.compression) rows.push(["compression", v.compression]);
      if (v.pixel_aspect) rows.push(["pixel aspect", v.pixel_aspect]);
      if (v.tiles) rows.push(["tiles", v.tiles.declared + " (" + v.tiles.rle + " RLE, " + v.tiles.raw + " raw), up to " + v.tiles.tile_width + "×" + v.tiles.tile_height]);
      if (v.header) rows.push(["TBHD", v.header.size + " bytes, flags 0x" + (v.header.flags >>> 0).toString(16)]);
      if (v.file_version) rows.push(["FVER", v.file_version]);
      const m = v.metadata || {};
      if (m.author) rows.push(["AUTH", m.author]);
      if (m.date) rows.push(["DATE", m.date + (v.date_iso ? " (" + v.date_iso + ")" : "")]);
      if (m.history) rows.push(["HIST", m.history]);
      if (m.maya_version) rows.push(["VERS", m.maya_version]);
      if (m.clip_planes) rows.push(["CLPZ", m.clip_planes.values.join(" / ") + " (" + m.clip_planes.byte_order + ")"]);
      if (m.eye_ratios) rows.push(["ESXY", m.eye_ratios.values.join(" / ") + " (" + m.eye_ratios.byte_order + ")"]);
      const fr = raw.get(key(S.item.id, S.frame));
      const st = fr && fr.depth_stats;
      if (st) rows.push(["Z range", st.hits ? st.min + " .. " + st.max + "; distance " + st.nearest.toFixed(4) + " .. " + st.farthest.toFixed(4) + ", " + st.empty + " empty" : "no hits"]);
      if (v.file_size) rows.push(["file", v.file_size + " bytes"]);
      for (const w of v.warnings || []) rows.push(["warning", w.message || String(w)]);
      rows.push(["rows", "top-down (the file stores them bottom-up)"]);
      for (const [k, val] of rows) {
        const tr = t.insertRow();
        tr.insertCell().textContent = k;
        tr.insertCell().textContent = val;
      }
    } catch (e) { App.status(e.message, true); }
  }

  // ---- sequences ----------------------------------------------------------------------
  function showFrameLabel() {
    const nums = S.item.frame_numbers || [0];
    $("frame-out").value = "frame " + nums[S.frame] + " (" + (S.frame + 1) + "/" + nums.length + ")";
    $("slider").value = S.frame;
  }

  function setFrame(f) {
    const n = S.item.frames;
    if (f < 0 || f >= n) {
      if (!S.loop) { pause(); return; }
      f = ((f % n) + n) % n;
    }
    S.frame = f;
    draw();
  }

  let lastTick = 0, times = [];
  function tick(now) {
    if (!S.playing) return;
    requestAnimationFrame(tick);
    const interval = 1000 / S.fps;
    if (now - lastTick < interval - 1) return;
    const next = S.frame + 1;
    const n = S.item.frames;
    if (next >= n && !S.loop) { pause(); return; }
    const f = next % n;
    // Show the next frame only once it is ready: playback never shows a stale frame as new.
    const ready = shown.has(f) && shown.get(f).version === S.version;
    if (!ready) { bitmapFor(f).catch(() => {}); prefetch(f); return; }
    // Keep the average rate at S.fps although frames land on display refreshes.
    lastTick = now - lastTick > 2 * interval ? now : lastTick + interval;
    S.frame = f;
    current = shown.get(f).bitmap;
    paint();
    stats.shown++;
    stats.frame = f;
    times.push(now);
    while (times.length && now - times[0] > 1000) times.shift();
    stats.fps = times.length > 1 ? (times.length - 1) * 1000 / (now - times[0]) : 0;
    $("fps-out").value = stats.fps.toFixed(1) + " fps";
    showFrameLabel();
    prefetch(f + 1);
  }

  function prefetch(from) {
    const n = S.item.frames;
    let started = 0;
    for (let k = 0; k < 6 && started < 3; k++) {
      const f = (from + k) % n;
      if (!(shown.has(f) && shown.get(f).version === S.version)) {
        bitmapFor(f).catch(() => {});
        started++;
      }
    }
  }

  function play() {
    if (S.playing || S.item.frames < 2) return;
    S.playing = true;
    $("play").textContent = "⏸";
    times = [];
    lastTick = 0;
    prefetch(S.frame + 1);
    requestAnimationFrame(tick);
  }
  function pause() { S.playing = false; $("play").textContent = "▶"; paint(); }

  // ---- wiring -------------------------------------------------------------------------
  function bind() {
    window.addEventListener("resize", () => { resize(); paint(); });
    $("channels").addEventListener("click", (e) => {
      const b = e.target.closest("button");
      if (!b) return;
      setChannel(b.dataset.ch);
    });
    $("exposure").addEventListener("input", (e) => { S.exposure = +e.target.value; $("exposure-out").value = S.exposure.toFixed(1); invalidate(); });
    $("gamma").addEventListener("change", (e) => { S.gamma = Math.max(0.1, +e.target.value || 1); invalidate(); });
    $("display").addEventListener("change", (e) => { S.display = e.target.value; invalidate(); });
    $("unpremult").addEventListener("change", (e) => { S.unpremult = e.target.checked; invalidate(); });
    $("z-near").addEventListener("change", (e) => { S.zNear = e.target.value === "" ? null : +e.target.value; invalidate(); });
    $("z-far").addEventListener("change", (e) => { S.zFar = e.target.value === "" ? null : +e.target.value; invalidate(); });
    $("z-auto").addEventListener("click", () => { S.zNear = S.zFar = null; $("z-near").value = $("z-far").value = ""; invalidate(); });
    $("zoom-fit").addEventListener("click", () => { const fr = raw.get(key(S.item.id, S.frame)); if (fr) { fit(fr); paint(); } });
    $("zoom-1").addEventListener("click", () => zoomAt(canvas.width / 2, canvas.height / 2, 1 / S.zoom));
    $("compare-item").addEventListener("change", (e) => setCompare(e.target.value));
    $("compare-mode").addEventListener("change", (e) => { S.compareMode = e.target.value; invalidate(); });
    $("wipe").addEventListener("input", (e) => { S.wipe = +e.target.value; paint(); });
    $("probe-form").addEventListener("submit", (e) => { e.preventDefault(); probe(+$("probe-x").value, +$("probe-y").value); });
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      const [, , sx, sy] = toImage(e);
      zoomAt(sx, sy, Math.pow(1.0015, -e.deltaY));
    }, { passive: false });
    let drag = null;
    canvas.addEventListener("mousedown", (e) => {
      if (e.shiftKey && currentB) { drag = { wipe: true }; return; }
      drag = { x: e.clientX, y: e.clientY, px: S.panX, py: S.panY, moved: false };
    });
    window.addEventListener("mouseup", (e) => {
      if (drag && !drag.moved && !drag.wipe && e.target === canvas) {
        const [x, y] = toImage(e);
        $("probe-x").value = x; $("probe-y").value = y;
        probe(x, y);
      }
      drag = null;
    });
    canvas.addEventListener("mousemove", (e) => {
      const [x, y, sx] = toImage(e);
      if (drag && drag.wipe && current) {
        S.wipe = Math.min(1, Math.max(0, (sx - S.panX) / (current.width * S.zoom)));
        $("wipe").value = S.wipe; paint(); return;
      }
      if (drag) {
        const dpr = canvas.width / canvas.getBoundingClientRect().width;
        const dx = (e.clientX - drag.x) * dpr, dy = (e.clientY - drag.y) * dpr;
        if (Math.abs(dx) + Math.abs(dy) > 2) drag.moved = true;
        S.panX = drag.px + dx; S.panY = drag.py + dy; paint();
        return;
      }
      probe(x, y);
    });
    $("play").addEventListener("click", () => (S.playing ? pause() : play()));
    $("back").addEventListener("click", () => { pause(); setFrame(S.frame - 1); });
    $("fwd").addEventListener("click", () => { pause(); setFrame(S.frame + 1); });
    $("first").addEventListener("click", () => { pause(); setFrame(0); });
    $("last").addEventListener("click", () => { pause(); setFrame(S.item.frames - 1); });
    $("loop").addEventListener("change", (e) => { S.loop = e.target.checked; });
    $("fps").addEventListener("change", (e) => { S.fps = Math.min(120, Math.max(1, +e.target.value || 24)); });
    $("slider").addEventListener("input", (e) => { pause(); setFrame(+e.target.value); });
    document.addEventListener("keydown", (e) => {
      if ($("image-view").hidden || e.target.tagName === "INPUT" || e.target.tagName === "SELECT") return;
      const keys = { " ": () => (S.playing ? pause() : play()), ArrowRight: () => setFrame(S.frame + 1), ArrowLeft: () => setFrame(S.frame - 1),
        Home: () => setFrame(0), End: () => setFrame(S.item.frames - 1), f: () => $("zoom-fit").click(), 1: () => $("zoom-1").click(),
        r: () => setChannel("r"), g: () => setChannel("g"), b: () => setChannel("b"), a: () => setChannel("a"), c: () => setChannel("rgb"), z: () => setChannel("z") };
      if (keys[e.key]) { e.preventDefault(); keys[e.key](); }
    });
  }

  function zoomAt(sx, sy, factor) {
    const z = Math.min(256, Math.max(1 / 64, S.zoom * factor));
    const f = z / S.zoom;
    S.panX = sx - (sx - S.panX) * f;
    S.panY = sy - (sy - S.panY) * f;
    S.zoom = z;
    $("zoom-out").value = (S.zoom * 100).toPrecision(4).replace(/\.?0+$/, "") + "%";
    paint();
  }

  function setChannel(ch) {
    S.channel = ch;
    for (const b of $("channels").querySelectorAll("button")) b.classList.toggle("on", b.dataset.ch === ch);
    invalidate();
  }

  function setCompare(id) {
    S.compare = id === "" ? null : +id;
    const it = App.items().find((i) => i.id === S.compare);
    S.compareFrames = it ? it.frames : 1;
    wipeBitmap = null;
    invalidate();
  }

  async function open(item) {
    pause();
    S.item = item; S.frame = 0; S.fitted = false; S.probe = null;
    current = null; currentB = null;
    S.compare = null; S.compareFrames = 1; wipeBitmap = null;
    reset();
    resize();
    const seq = item.frames > 1;
    $("transport").hidden = !seq;
    $("slider").max = item.frames - 1;
    const sel = $("compare-item");
    sel.innerHTML = '<option value="">—</option>';
    for (const it of App.items()) {
      if (it.id !== item.id && (it.kind === "image" || it.kind === "sequence")) {
        const o = document.createElement("option"); o.value = it.id; o.textContent = it.name; sel.appendChild(o);
      }
    }
    await draw();
    showInfo();
  }

  bind();
  return { open, state: S, setChannel, probe, play, pause, setFrame };
})();
