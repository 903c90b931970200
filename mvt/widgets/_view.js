// mvt widgets: the shared image view. Python prepends this file to each widget's module
// (anywidget loads one ES module per widget, so the pieces are concatenated, not imported).
//
// An image view is a canvas showing a PNG (a Bytes trait) scaled with nearest-neighbour
// sampling, a region of it (view = [left, top, right, bottom], inclusive pixels), and
// overlays (points, line segments, text, a rubber band) in image coordinates, where the
// centre of pixel (x, y) is the point (x, y). A pointer position maps to the pixel under it
// by flooring: x = left + floor((clientX - rect.left) * width_in_pixels / rect.width).

function mvtEl(tag, cls, parent, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}

function mvtBlobUrl(bytes, type) {
  // bytes: a DataView / ArrayBuffer / typed array from a Bytes trait
  if (!bytes) return null;
  const buf = bytes.buffer
    ? bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength)
    : bytes;
  return URL.createObjectURL(new Blob([buf], { type: type || "image/png" }));
}

function mvtPixel(canvas, view, clientX, clientY) {
  const r = canvas.getBoundingClientRect();
  const w = view[2] - view[0] + 1;
  const h = view[3] - view[1] + 1;
  let x = view[0] + Math.floor(((clientX - r.left) * w) / r.width);
  let y = view[1] + Math.floor(((clientY - r.top) * h) / r.height);
  x = Math.min(Math.max(x, view[0]), view[2]);
  y = Math.min(Math.max(y, view[1]), view[3]);
  return [x, y];
}

class MvtImageView {
  // model: the widget model; opts.image: the Bytes trait name; opts.shape: trait [H, W];
  // opts.getView(): current view; opts.size: [box width, box height] in CSS pixels or null
  constructor(model, parent, opts) {
    this.model = model;
    this.opts = opts;
    this.wrap = mvtEl("div", "mvt-canvas-wrap", parent);
    this.canvas = mvtEl("canvas", "mvt-canvas", this.wrap);
    this.canvas.style.touchAction = "none";
    this.img = null;
    this.url = null;
    this.band = null; // {kind: 'rect'|'line', p0: [x, y], p1: [x, y]}
    this.marks = []; // extra points drawn by the widget itself: [[x, y], ...]
    this.loadImage();
  }

  shape() {
    const s = this.model.get(this.opts.shape || "shape");
    return [s[0], s[1]];
  }

  view() {
    if (this.opts.getView) return this.opts.getView();
    const [h, w] = this.shape();
    return [0, 0, w - 1, h - 1];
  }

  loadImage() {
    const bytes = this.model.get(this.opts.image || "_png");
    const url = mvtBlobUrl(bytes, "image/png");
    if (!url) return;
    const img = new Image();
    img.onload = () => {
      if (this.url) URL.revokeObjectURL(this.url);
      this.url = url;
      this.img = img;
      this.draw();
    };
    img.src = url;
  }

  box() {
    const [h, w] = this.shape();
    const width = this.opts.width ? this.opts.width() : 0;
    const bw = width > 0 ? width : (512 * w) / Math.max(w, h);
    return [bw, (bw * h) / w];
  }

  draw() {
    const v = this.view();
    const vw = v[2] - v[0] + 1;
    const vh = v[3] - v[1] + 1;
    const [bw, bh] = this.box();
    const s = Math.min(bw / vw, bh / vh);
    const cssW = vw * s;
    const cssH = vh * s;
    const dpr = window.devicePixelRatio || 1;
    const c = this.canvas;
    c.style.width = cssW + "px";
    c.style.height = cssH + "px";
    c.width = Math.max(1, Math.round(cssW * dpr));
    c.height = Math.max(1, Math.round(cssH * dpr));
    const ctx = c.getContext("2d");
    ctx.imageSmoothingEnabled = false;
    ctx.clearRect(0, 0, c.width, c.height);
    if (this.img) ctx.drawImage(this.img, v[0], v[1], vw, vh, 0, 0, c.width, c.height);
    const sx = c.width / vw;
    const sy = c.height / vh;
    const tx = (x) => (x - v[0] + 0.5) * sx;
    const ty = (y) => (y - v[1] + 0.5) * sy;
    ctx.save();
    ctx.beginPath();
    ctx.rect(0, 0, c.width, c.height);
    ctx.clip();
    const overlays = this.opts.overlays ? this.model.get(this.opts.overlays) || [] : [];
    for (const o of overlays) this.drawOverlay(ctx, o, tx, ty, dpr);
    for (const p of this.marks) {
      this.drawMarker(ctx, "+", tx(p[0]), ty(p[1]), 6 * dpr, "#ff00ff", null, 1.5 * dpr);
    }
    if (this.band) {
      const b = this.band;
      ctx.strokeStyle = "#ffff00";
      ctx.lineWidth = 1.5 * dpr;
      ctx.setLineDash([4 * dpr, 3 * dpr]);
      if (b.kind === "rect") {
        const l = Math.min(b.p0[0], b.p1[0]);
        const r = Math.max(b.p0[0], b.p1[0]);
        const t = Math.min(b.p0[1], b.p1[1]);
        const bo = Math.max(b.p0[1], b.p1[1]);
        ctx.strokeRect(tx(l - 0.5), ty(t - 0.5), (r - l + 1) * sx, (bo - t + 1) * sy);
      } else {
        ctx.beginPath();
        ctx.moveTo(tx(b.p0[0]), ty(b.p0[1]));
        ctx.lineTo(tx(b.p1[0]), ty(b.p1[1]));
        ctx.stroke();
      }
      ctx.setLineDash([]);
    }
    ctx.restore();
  }

  drawMarker(ctx, marker, X, Y, size, stroke, fill, lw) {
    const r = size / 2;
    ctx.strokeStyle = stroke;
    ctx.lineWidth = lw;
    ctx.beginPath();
    if (marker === "s") {
      ctx.rect(X - r, Y - r, 2 * r, 2 * r);
    } else if (marker === "+") {
      ctx.moveTo(X - r, Y);
      ctx.lineTo(X + r, Y);
      ctx.moveTo(X, Y - r);
      ctx.lineTo(X, Y + r);
    } else if (marker === "x") {
      ctx.moveTo(X - r, Y - r);
      ctx.lineTo(X + r, Y + r);
      ctx.moveTo(X - r, Y + r);
      ctx.lineTo(X + r, Y - r);
    } else if (marker === "^") {
      ctx.moveTo(X, Y - r);
      ctx.lineTo(X + r, Y + r);
      ctx.lineTo(X - r, Y + r);
      ctx.closePath();
    } else if (marker === "d" || marker === "D") {
      ctx.moveTo(X, Y - r);
      ctx.lineTo(X + r, Y);
      ctx.lineTo(X, Y + r);
      ctx.lineTo(X - r, Y);
      ctx.closePath();
    } else {
      ctx.arc(X, Y, marker === "." ? r / 2 : r, 0, 2 * Math.PI);
    }
    if (fill) {
      ctx.fillStyle = fill;
      ctx.fill();
    }
    ctx.stroke();
  }

  drawOverlay(ctx, o, tx, ty, dpr) {
    const color = o.color || "#0000ff";
    const lw = (o.linewidth || 1.5) * dpr;
    const xs = o.x || [];
    const ys = o.y || [];
    if (o.kind === "text") {
      ctx.fillStyle = color;
      ctx.font = `${(o.size || 10) * dpr}px sans-serif`;
      ctx.fillText(o.text || "", tx(o.x), ty(o.y));
      return;
    }
    if (o.linestyle && o.linestyle !== "None" && o.linestyle !== "none" && xs.length > 1) {
      ctx.strokeStyle = color;
      ctx.lineWidth = lw;
      ctx.setLineDash(o.linestyle === "--" ? [6 * dpr, 4 * dpr]
        : o.linestyle === ":" ? [2 * dpr, 3 * dpr] : []);
      ctx.beginPath();
      let pen = false;
      for (let i = 0; i < xs.length; i++) {
        if (xs[i] === null || ys[i] === null) {
          pen = false;
          continue;
        }
        if (pen) ctx.lineTo(tx(xs[i]), ty(ys[i]));
        else ctx.moveTo(tx(xs[i]), ty(ys[i]));
        pen = true;
      }
      ctx.stroke();
      ctx.setLineDash([]);
    }
    if (o.marker && o.marker !== "None" && o.marker !== "none" && o.marker !== "") {
      const size = (o.markersize || 6) * dpr * 1.33;
      for (let i = 0; i < xs.length; i++) {
        if (xs[i] === null || ys[i] === null) continue;
        this.drawMarker(ctx, o.marker, tx(xs[i]), ty(ys[i]), size, color, o.fill || null, lw);
      }
    }
  }

  pixel(ev) {
    return mvtPixel(this.canvas, this.view(), ev.clientX, ev.clientY);
  }

  destroy() {
    if (this.url) URL.revokeObjectURL(this.url);
  }
}

// Two clicks or a drag give two pixels: calls done(p0, p1). While dragging, update(p0, p) is
// called so that the caller can draw a rubber band. Returns a function that cancels a half
// finished pick (after the first of two clicks).
function mvtTwoPoints(view, isActive, update, done) {
  let down = null;
  let pending = null;
  const c = view.canvas;
  c.addEventListener("pointerdown", (ev) => {
    if (!isActive()) return;
    down = view.pixel(ev);
    try {
      c.setPointerCapture(ev.pointerId);
    } catch (e) {
      // synthetic events have no capturable pointer
    }
    update(pending || down, down);
  });
  c.addEventListener("pointermove", (ev) => {
    if (!isActive()) return;
    if (down) update(pending || down, view.pixel(ev));
    else if (pending) update(pending, view.pixel(ev));
  });
  c.addEventListener("pointerup", (ev) => {
    if (!isActive() || !down) return;
    const p = view.pixel(ev);
    const start = down;
    down = null;
    if (p[0] !== start[0] || p[1] !== start[1]) {
      pending = null;
      done(start, p);
    } else if (pending) {
      const first = pending;
      pending = null;
      done(first, p);
    } else {
      pending = p;
    }
  });
  return () => {
    down = null;
    pending = null;
  };
}
