// mvt.widgets.CameraWidget: the browser's camera (getUserMedia), a live preview, a grab
// button and a stream toggle. A frame goes to Python as one binary buffer, _frame (raw RGBA
// bytes, or a JPEG file when encoding is "jpeg"), with _frame_info = [height, width, n,
// encoding]. While streaming, at most one frame is in flight: the next is sent only after
// Python has acknowledged the last (_received = n), and no faster than rate frames/s.

function render({ model, el }) {
  const root = mvtEl("div", "mvt-widget mvt-camera", el);
  const bar = mvtEl("div", "mvt-toolbar", root);
  const grab = mvtEl("button", "mvt-button mvt-grab", bar, "grab");
  const stream = mvtEl("button", "mvt-button mvt-stream", bar, "stream");
  const status = mvtEl("span", "mvt-readout", bar, "starting camera...");
  const video = mvtEl("video", "mvt-video", root);
  video.muted = true;
  video.playsInline = true;
  video.autoplay = true;
  const canvas = document.createElement("canvas");
  let mediaStream = null;
  let n = model.get("_received") || 0; // frame numbers keep rising across views
  let inflight = false;
  let timer = null;
  let closed = false;

  const setError = (msg) => {
    status.textContent = msg;
    model.set("error", msg);
    model.save_changes();
  };

  const start = async () => {
    if (!navigator.mediaDevices || !navigator.mediaDevices.getUserMedia) {
      setError("no camera access: the page is not a secure context (use https or localhost)");
      return;
    }
    const w = model.get("width");
    const h = model.get("height");
    const video_c = w > 0 && h > 0 ? { width: { ideal: w }, height: { ideal: h } } : true;
    try {
      mediaStream = await navigator.mediaDevices.getUserMedia({ video: video_c, audio: false });
    } catch (e) {
      setError(`camera error: ${e.name}: ${e.message}`);
      return;
    }
    if (closed) {
      mediaStream.getTracks().forEach((t) => t.stop());
      return;
    }
    video.srcObject = mediaStream;
    await video.play().catch(() => {});
    status.textContent = "ready";
    model.set("ready", true);
    model.save_changes();
  };

  const send = async () => {
    if (!mediaStream || video.readyState < 2) return false;
    let w = model.get("width");
    let h = model.get("height");
    if (!(w > 0 && h > 0)) {
      w = video.videoWidth;
      h = video.videoHeight;
    }
    canvas.width = w;
    canvas.height = h;
    const ctx = canvas.getContext("2d", { willReadFrequently: true });
    ctx.drawImage(video, 0, 0, w, h);
    const encoding = model.get("encoding");
    let buf;
    if (encoding === "jpeg") {
      const blob = await new Promise((res) => canvas.toBlob(res, "image/jpeg", 0.92));
      buf = await blob.arrayBuffer();
    } else {
      buf = ctx.getImageData(0, 0, w, h).data.buffer;
    }
    n += 1;
    inflight = true;
    model.set("_frame", new DataView(buf));
    model.set("_frame_info", [h, w, n, encoding]);
    model.save_changes();
    status.textContent = `frame ${n}: ${w}x${h}`;
    return true;
  };

  const tick = () => {
    if (!inflight) send();
  };
  const setStreaming = () => {
    const on = !!model.get("streaming");
    stream.classList.toggle("mvt-active", on);
    if (timer) clearInterval(timer);
    timer = null;
    if (on) {
      const rate = Math.min(Math.max(model.get("rate") || 1, 0.1), 15);
      timer = setInterval(tick, 1000 / rate);
    }
  };
  grab.addEventListener("click", () => send());
  stream.addEventListener("click", () => {
    model.set("streaming", !model.get("streaming"));
    model.save_changes();
    setStreaming();
  });
  const onReceived = () => {
    if (model.get("_received") >= n) inflight = false;
  };
  const onCustom = (msg) => {
    if (msg && msg.cmd === "grab") send();
  };
  model.on("change:_received", onReceived);
  model.on("change:streaming", setStreaming);
  model.on("change:rate", setStreaming);
  model.on("msg:custom", onCustom);
  start();
  return () => {
    closed = true;
    if (timer) clearInterval(timer);
    if (mediaStream) mediaStream.getTracks().forEach((t) => t.stop());
    model.off("change:_received", onReceived);
    model.off("change:streaming", setStreaming);
    model.off("change:rate", setStreaming);
    model.off("msg:custom", onCustom);
  };
}

export default { render };
