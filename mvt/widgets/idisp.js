// mvt.widgets.IDisp: the manual's idisp browser. Buttons line, zoom, unzoom along the top;
// the readout "(x, y) = value" (computed by Python from the clicked pixel) beside them.
// Messages to Python: _click = [x, y, n] (n counts clicks, so the same pixel twice is two
// changes), view = [left, top, right, bottom] (zoom, unzoom), _line = [x0, y0, x1, y1].

function mvtProfileSvg(parent, profile) {
  parent.textContent = "";
  if (!profile || !profile.values || profile.values.length === 0) return;
  const ns = "http://www.w3.org/2000/svg";
  const W = 480;
  const H = 160;
  const m = { l: 48, r: 8, t: 8, b: 28 };
  const svg = document.createElementNS(ns, "svg");
  svg.setAttribute("width", W);
  svg.setAttribute("height", H);
  svg.setAttribute("class", "mvt-profile");
  let lo = Infinity;
  let hi = -Infinity;
  for (const ch of profile.values) {
    for (const v of ch) {
      if (v === null) continue;
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
  }
  if (!(hi > lo)) {
    hi = lo + 1;
    lo = lo - 1;
  }
  const count = profile.values[0].length;
  const X = (i) => m.l + (count > 1 ? (i * (W - m.l - m.r)) / (count - 1) : (W - m.l - m.r) / 2);
  const Y = (v) => H - m.b - ((v - lo) * (H - m.t - m.b)) / (hi - lo);
  const axis = document.createElementNS(ns, "path");
  axis.setAttribute("d", `M${m.l},${m.t} V${H - m.b} H${W - m.r}`);
  axis.setAttribute("stroke", "#444");
  axis.setAttribute("fill", "none");
  svg.appendChild(axis);
  profile.values.forEach((ch, k) => {
    const pl = document.createElementNS(ns, "polyline");
    pl.setAttribute("points", ch.map((v, i) => `${X(i).toFixed(2)},${Y(v).toFixed(2)}`).join(" "));
    pl.setAttribute("stroke", (profile.colors || [])[k] || "#000");
    pl.setAttribute("fill", "none");
    pl.setAttribute("stroke-width", "1.5");
    pl.setAttribute("class", "mvt-profile-line");
    svg.appendChild(pl);
  });
  const label = (x, y, text, anchor) => {
    const t = document.createElementNS(ns, "text");
    t.setAttribute("x", x);
    t.setAttribute("y", y);
    t.setAttribute("font-size", "11");
    t.setAttribute("text-anchor", anchor);
    t.textContent = text;
    svg.appendChild(t);
  };
  label(m.l - 4, m.t + 10, profile.hi_label || String(hi), "end");
  label(m.l - 4, H - m.b, profile.lo_label || String(lo), "end");
  label(m.l, H - 8, "0", "start");
  label(W - m.r, H - 8, String(count - 1), "end");
  label((m.l + W) / 2, H - 8, profile.caption || "sample", "middle");
  parent.appendChild(svg);
}

function render({ model, el }) {
  const root = mvtEl("div", "mvt-widget mvt-idisp", el);
  const bar = mvtEl("div", "mvt-toolbar", root);
  const buttons = {};
  for (const name of ["line", "zoom", "unzoom"]) {
    buttons[name] = mvtEl("button", "mvt-button mvt-" + name, bar, name);
  }
  const readout = mvtEl("span", "mvt-readout", bar, model.get("readout"));
  const title = mvtEl("div", "mvt-title", root, model.get("title"));
  let mode = "point";
  const view = new MvtImageView(model, root, {
    image: "_png",
    shape: "shape",
    overlays: "overlays",
    getView: () => model.get("view"),
    width: () => model.get("width"),
  });
  const profileBox = mvtEl("div", "mvt-profile-box", root);
  const setMode = (m) => {
    mode = m;
    root.dataset.mode = m;
    for (const name of ["line", "zoom"]) buttons[name].classList.toggle("mvt-active", name === m);
    if (m !== "point") readout.textContent = `${m}: two clicks or a drag`;
    view.band = null;
    cancel();
    view.draw();
  };
  const cancel = mvtTwoPoints(
    view,
    () => mode !== "point",
    (p0, p) => {
      view.band = { kind: mode === "zoom" ? "rect" : "line", p0, p1: p };
      view.draw();
    },
    (p0, p1) => {
      const m = mode;
      view.band = null;
      setMode("point");
      if (m === "zoom") {
        model.set("view", [
          Math.min(p0[0], p1[0]),
          Math.min(p0[1], p1[1]),
          Math.max(p0[0], p1[0]),
          Math.max(p0[1], p1[1]),
        ]);
      } else {
        model.set("_line", [p0[0], p0[1], p1[0], p1[1]]);
      }
      model.save_changes();
    },
  );
  let clicks = 0;
  view.canvas.addEventListener("pointerdown", (ev) => {
    if (mode !== "point") return;
    const [x, y] = view.pixel(ev);
    clicks += 1;
    model.set("_click", [x, y, clicks]);
    model.save_changes();
  });
  buttons.zoom.addEventListener("click", () => setMode(mode === "zoom" ? "point" : "zoom"));
  buttons.line.addEventListener("click", () => setMode(mode === "line" ? "point" : "line"));
  buttons.unzoom.addEventListener("click", () => {
    setMode("point");
    const [h, w] = model.get("shape");
    model.set("view", [0, 0, w - 1, h - 1]);
    model.save_changes();
  });
  const onReadout = () => {
    readout.textContent = model.get("readout");
  };
  const onProfile = () => mvtProfileSvg(profileBox, model.get("_profile"));
  const onImage = () => view.loadImage();
  const onDraw = () => view.draw();
  const onTitle = () => {
    title.textContent = model.get("title");
  };
  model.on("change:readout", onReadout);
  model.on("change:_profile", onProfile);
  model.on("change:_png", onImage);
  model.on("change:view", onDraw);
  model.on("change:overlays", onDraw);
  model.on("change:width", onDraw);
  model.on("change:title", onTitle);
  onProfile();
  root.dataset.mode = mode;
  return () => {
    model.off("change:readout", onReadout);
    model.off("change:_profile", onProfile);
    model.off("change:_png", onImage);
    model.off("change:view", onDraw);
    model.off("change:overlays", onDraw);
    model.off("change:width", onDraw);
    model.off("change:title", onTitle);
    view.destroy();
  };
}

export default { render };
