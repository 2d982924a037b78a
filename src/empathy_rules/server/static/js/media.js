// Camera and microphone: getUserMedia with clear messages, grey frames, PCM16 chunks.
//
// What the server's device layer reads (docs/platform.md explains the choice):
// * frames: the camera picture scaled to `width` x `height`, converted to 8-bit grey with the
//   device layer's own BT.601 integer weights, (77 R + 150 G + 29 B + 128) >> 8;
// * audio: mono PCM16 at the capture rate divided by a whole factor (48 kHz -> 16 kHz),
//   each output sample the mean of `factor` input samples, in chunks of about 100 ms.

/** Ask for camera and/or microphone; resolves {stream, problem}: problem is a sentence or "". */
export async function openMedia({ video = true, audio = true } = {}) {
  if (!window.isSecureContext) {
    return { stream: null, problem: "The camera and microphone need a secure page: open it as https:// or on localhost." };
  }
  if (!navigator.mediaDevices || !navigator.mediaDevices.getUserMedia) {
    return { stream: null, problem: "This browser cannot use a camera or microphone." };
  }
  const constraints = {
    video: video ? { width: { ideal: 640 }, height: { ideal: 480 }, frameRate: { ideal: 10 } } : false,
    audio: audio ? { channelCount: 1, echoCancellation: false, noiseSuppression: false, autoGainControl: false } : false,
  };
  try {
    return { stream: await navigator.mediaDevices.getUserMedia(constraints), problem: "" };
  } catch (err) {
    return { stream: null, problem: describeMediaError(err, video, audio) };
  }
}

/** A sentence for a refused or missing device. */
export function describeMediaError(err, video, audio) {
  const what = video && audio ? "camera and microphone" : video ? "camera" : "microphone";
  switch (err && err.name) {
    case "NotAllowedError":
    case "SecurityError":
      return `Permission for the ${what} was refused. Allow it in the browser's address bar and reload the page.`;
    case "NotFoundError":
    case "OverconstrainedError":
      return `No ${what} was found. Plug one in and reload the page.`;
    case "NotReadableError":
    case "AbortError":
      return `The ${what} is in use by another program or could not start.`;
    default:
      return `The ${what} could not be opened (${(err && err.message) || err}).`;
  }
}

/** Base64 of bytes, in slices (String.fromCharCode takes a bounded argument list). */
export function toBase64(bytes) {
  let text = "";
  for (let i = 0; i < bytes.length; i += 0x8000) {
    text += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  }
  return btoa(text);
}

/** Grey levels of RGBA pixels with the device layer's integer BT.601 weights. */
export function grayFromRGBA(rgba) {
  const n = rgba.length >> 2;
  const out = new Uint8Array(n);
  for (let i = 0, j = 0; i < n; i += 1, j += 4) {
    out[i] = (77 * rgba[j] + 150 * rgba[j + 1] + 29 * rgba[j + 2] + 128) >> 8;
  }
  return out;
}

/** Samples the <video> at `fps` into grey frames of width x height; calls onFrame(frame). */
export class FrameSampler {
  constructor(video, { width = 320, height = 240, fps = 10, onFrame }) {
    this.video = video;
    this.canvas = document.createElement("canvas");
    this.canvas.width = width;
    this.canvas.height = height;
    this.context = this.canvas.getContext("2d", { willReadFrequently: true });
    this.fps = fps;
    this.onFrame = onFrame;
    this.timer = null;
  }

  start() {
    this.stop();
    this.timer = setInterval(() => this.grab(), 1000 / this.fps);
  }

  grab() {
    const { video, canvas, context } = this;
    if (video.readyState < 2 || !video.videoWidth) return;
    context.drawImage(video, 0, 0, canvas.width, canvas.height);
    const pixels = context.getImageData(0, 0, canvas.width, canvas.height).data;
    this.onFrame({ width: canvas.width, height: canvas.height, format: "gray8", data: toBase64(grayFromRGBA(pixels)) });
  }

  stop() {
    clearInterval(this.timer);
    this.timer = null;
  }
}

/** Float samples -> PCM16 little-endian bytes, averaging `factor` samples into one. */
export function decimateToPcm16(samples, factor) {
  const n = Math.floor(samples.length / factor);
  const view = new DataView(new ArrayBuffer(n * 2));
  for (let i = 0; i < n; i += 1) {
    let sum = 0;
    for (let k = 0; k < factor; k += 1) sum += samples[i * factor + k];
    const v = Math.max(-1, Math.min(1, sum / factor));
    view.setInt16(i * 2, v < 0 ? Math.round(v * 32768) : Math.round(v * 32767), true);
  }
  return new Uint8Array(view.buffer);
}

/** Streams the microphone as PCM16 chunks: onChunk({rate, format, data}). */
export class PcmStreamer {
  constructor(stream, { target = 16000, chunkSeconds = 0.1, onChunk }) {
    this.stream = stream;
    this.target = target;
    this.chunkSeconds = chunkSeconds;
    this.onChunk = onChunk;
    this.context = null;
    this.buffer = [];
    this.length = 0;
    this.enabled = true;
  }

  async start() {
    const context = new AudioContext();
    this.context = context;
    this.factor = Math.max(1, Math.floor(context.sampleRate / this.target));
    this.rate = context.sampleRate / this.factor;
    this.chunk = Math.round(context.sampleRate * this.chunkSeconds / this.factor) * this.factor;
    this.chunkSeconds = this.chunk / context.sampleRate; // what one chunk really holds
    const source = context.createMediaStreamSource(this.stream);
    const take = (block) => this.take(block);
    if (context.audioWorklet) {
      await context.audioWorklet.addModule(new URL("./pcm-worklet.js", import.meta.url));
      const node = new AudioWorkletNode(context, "pcm-tap");
      node.port.onmessage = (e) => take(e.data);
      source.connect(node);
      node.connect(context.destination); // the worklet outputs silence; the graph must be pulled
    } else {
      const node = context.createScriptProcessor(2048, 1, 1);
      node.onaudioprocess = (e) => take(new Float32Array(e.inputBuffer.getChannelData(0)));
      source.connect(node);
      node.connect(context.destination);
    }
    if (context.state === "suspended") await context.resume().catch(() => {});
  }

  take(block) {
    if (!this.enabled) return;
    this.buffer.push(block);
    this.length += block.length;
    while (this.length >= this.chunk) {
      const all = new Float32Array(this.length);
      let at = 0;
      for (const b of this.buffer) { all.set(b, at); at += b.length; }
      const head = all.subarray(0, this.chunk);
      const rest = all.slice(this.chunk);
      this.buffer = rest.length ? [rest] : [];
      this.length = rest.length;
      this.onChunk({ rate: this.rate, format: "pcm16", data: toBase64(decimateToPcm16(head, this.factor)) });
    }
  }

  stop() {
    if (this.context) this.context.close().catch(() => {});
    this.context = null;
  }
}
