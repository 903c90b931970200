// mvt.widgets.TrainSegWidget: the manual's trainseg. Left, the colour image: each click adds
// that pixel to the training set. Right, the 256x256 rg map (rows g, columns r) as Python
// recomputes it after each click. Buttons: undo, finish (Enter also finishes, as Release 2's
// empty click did). Messages to Python: _click = [x, y, n]; _command = [name, n].

function render({ model, el }) {
  const root = mvtEl("div", "mvt-widget mvt-trainseg", el);
  const bar = mvtEl("div", "mvt-toolbar", root);
  const undo = mvtEl("button", "mvt-button mvt-undo", bar, "undo");
  const finish = mvtEl("button", "mvt-button mvt-finish", bar, "finish");
  const readout = mvtEl("span", "mvt-readout", bar, model.get("readout"));
  mvtEl("div", "mvt-title", root, model.get("title"));
  const panes = mvtEl("div", "mvt-panes", root);
  const left = mvtEl("div", "mvt-pane mvt-pane-image", panes);
  const right = mvtEl("div", "mvt-pane mvt-pane-map", panes);
  const view = new MvtImageView(model, left, {
    image: "_png",
    shape: "shape",
    width: () => model.get("width"),
  });
  const mapView = new MvtImageView(model, right, {
    image: "_map_png",
    shape: "_map_shape",
    width: () => 256,
  });
  mvtEl("div", "mvt-caption", right, "rg map: r across, g down");
  const marks = () => {
    view.marks = model.get("pixels") || [];
    view.draw();
  };
  const mapMarks = () => {
    mapView.marks = model.get("_map_marks") || [];
    mapView.draw();
  };
  let n = 0;
  const send = (name) => {
    n += 1;
    model.set("_command", [name, n]);
    model.save_changes();
  };
  view.canvas.addEventListener("pointerdown", (ev) => {
    if (model.get("done")) return;
    const [x, y] = view.pixel(ev);
    n += 1;
    model.set("_click", [x, y, n]);
    model.save_changes();
  });
  undo.addEventListener("click", () => send("undo"));
  finish.addEventListener("click", () => send("finish"));
  root.tabIndex = 0;
  root.addEventListener("keydown", (ev) => {
    if (ev.key === "Enter") send("finish");
  });
  const onDone = () => {
    root.classList.toggle("mvt-done", !!model.get("done"));
  };
  const onReadout = () => {
    readout.textContent = model.get("readout");
  };
  const onImage = () => view.loadImage();
  const onMap = () => mapView.loadImage();
  model.on("change:readout", onReadout);
  model.on("change:pixels", marks);
  model.on("change:done", onDone);
  model.on("change:_png", onImage);
  model.on("change:_map_png", onMap);
  model.on("change:_map_marks", mapMarks);
  onDone();
  marks();
  mapMarks();
  return () => {
    model.off("change:readout", onReadout);
    model.off("change:pixels", marks);
    model.off("change:done", onDone);
    model.off("change:_png", onImage);
    model.off("change:_map_png", onMap);
    model.off("change:_map_marks", mapMarks);
    view.destroy();
    mapView.destroy();
  };
}

export default { render };
