// mvt.widgets.IRoi: the manual's iroi rubber band. Press on one corner, drag, release on
// the opposite corner (or click the two corners). Message to Python:
// corners = [[top, left], [bottom, right]] (inclusive pixels); Python answers with readout.

function render({ model, el }) {
  const root = mvtEl("div", "mvt-widget mvt-iroi", el);
  const bar = mvtEl("div", "mvt-toolbar", root);
  const readout = mvtEl("span", "mvt-readout", bar, model.get("readout"));
  mvtEl("div", "mvt-title", root, model.get("title"));
  const view = new MvtImageView(model, root, {
    image: "_png",
    shape: "shape",
    width: () => model.get("width"),
  });
  const showCorners = () => {
    const c = model.get("corners");
    if (c && c.length === 2) {
      view.band = { kind: "rect", p0: [c[0][1], c[0][0]], p1: [c[1][1], c[1][0]] };
    } else {
      view.band = null;
    }
    view.draw();
  };
  mvtTwoPoints(
    view,
    () => true,
    (p0, p) => {
      view.band = { kind: "rect", p0, p1: p };
      view.draw();
    },
    (p0, p1) => {
      const corners = [
        [Math.min(p0[1], p1[1]), Math.min(p0[0], p1[0])],
        [Math.max(p0[1], p1[1]), Math.max(p0[0], p1[0])],
      ];
      model.set("corners", corners);
      model.save_changes();
      showCorners();
    },
  );
  const onReadout = () => {
    readout.textContent = model.get("readout");
  };
  const onImage = () => view.loadImage();
  model.on("change:readout", onReadout);
  model.on("change:corners", showCorners);
  model.on("change:_png", onImage);
  showCorners();
  return () => {
    model.off("change:readout", onReadout);
    model.off("change:corners", showCorners);
    model.off("change:_png", onImage);
    view.destroy();
  };
}

export default { render };
