// The live WebSocket (`/v1/live`): hello, sequence numbers, acks, and resume after a blip.
//
// Client messages are numbered by one counter that keeps rising across reconnects (the server
// ignores a seq at or below one it applied). The server numbers its stream messages (say,
// reply, expression, recognised) per session; the last one seen is acked (`ack {seq}`) and
// kept (also in sessionStorage when asked), so a reconnect sends `hello {session,
// resume_from}` and the server replays what was missed; a replay already seen is dropped.
// Messages sent while the socket is down are queued (live media is dropped instead: a
// frame or an audio chunk from the past is worth nothing) and sent after the welcome.

const MEDIA = new Set(["frame", "audio", "features", "touch-samples"]);
const STREAM = new Set(["say", "reply", "expression", "recognised"]);

export class LiveClient {
  /**
   * @param {object} options  token, hello (extra hello fields: create/session/room/audio_out),
   *   onMessage(msg), onStatus(state, detail), storageKey (sessionStorage key for resume)
   */
  constructor({ token, hello = {}, onMessage, onStatus = () => {}, storageKey = null, url = null }) {
    this.token = token;
    this.hello = hello;
    this.onMessage = onMessage;
    this.onStatus = onStatus;
    this.storageKey = storageKey;
    this.url = url || `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/v1/live`;
    this.session = null;
    this.lastSeq = 0;
    this.queue = [];
    this.ready = false;
    this.closed = false;
    this.attempt = 0;
    this.socket = null;
    this.clientSeq = 0;
    this.restore();
  }

  restore() {
    if (!this.storageKey) return;
    try {
      const saved = JSON.parse(sessionStorage.getItem(this.storageKey) || "null");
      if (saved && saved.session) {
        this.session = saved.session;
        this.lastSeq = saved.lastSeq || 0;
        this.clientSeq = saved.clientSeq || 0;
      }
    } catch { /* nothing saved */ }
  }

  persist() {
    if (!this.storageKey) return;
    try {
      sessionStorage.setItem(this.storageKey, JSON.stringify({ session: this.session, lastSeq: this.lastSeq, clientSeq: this.clientSeq }));
    } catch { /* private mode */ }
  }

  /** Forget the saved session (a new trial). */
  forget() {
    this.session = null;
    this.lastSeq = 0;
    if (this.storageKey) try { sessionStorage.removeItem(this.storageKey); } catch { /* */ }
  }

  start() {
    this.closed = false;
    this.open();
  }

  open() {
    this.ready = false;
    this.onStatus(this.attempt ? "reconnecting" : "connecting");
    let socket;
    try {
      socket = new WebSocket(this.url);
    } catch (err) {
      this.onStatus("failed", err.message);
      return;
    }
    this.socket = socket;
    socket.onopen = () => {
      const hello = { token: this.token, ...this.hello };
      if (this.session) {
        delete hello.create;
        delete hello.room;
        hello.session = this.session;
        hello.resume_from = this.lastSeq;
      }
      this.raw("hello", hello);
    };
    socket.onmessage = (event) => this.receive(event.data);
    socket.onclose = (event) => {
      this.ready = false;
      if (this.closed) return this.onStatus("closed");
      if (event.code === 4401 || event.code === 4403) return this.onStatus("refused", event.reason);
      this.attempt += 1;
      const delay = Math.min(8000, 250 * 2 ** Math.min(this.attempt, 5));
      this.onStatus("offline", `connection lost; trying again in ${(delay / 1000).toFixed(1)} s`);
      this.retry = setTimeout(() => this.open(), delay);
    };
    socket.onerror = () => { /* onclose follows */ };
  }

  receive(text) {
    let msg;
    try { msg = JSON.parse(text); } catch { return; }
    const stream = STREAM.has(msg.type) && typeof msg.seq === "number" && msg.seq > 0;
    if (stream) {
      if (msg.seq <= this.lastSeq) return; // a replay we already have
      this.lastSeq = msg.seq;
    }
    if (msg.type === "welcome") {
      if (msg.session) this.session = msg.session;
      this.ready = true;
      this.attempt = 0;
      this.onStatus("live", msg.resumed ? "resumed" : "");
      const pending = this.queue;
      this.queue = [];
      for (const [type, fields] of pending) this.raw(type, fields);
    }
    this.persist();
    if (stream) this.ackSoon();
    this.onMessage(msg);
  }

  ackSoon() {
    if (this.ackTimer) return;
    this.ackTimer = setTimeout(() => {
      this.ackTimer = null;
      if (this.socket && this.socket.readyState === WebSocket.OPEN) {
        this.socket.send(JSON.stringify({ type: "ack", seq: this.lastSeq }));
      }
    }, 200);
  }

  raw(type, fields) {
    this.clientSeq += 1;
    this.socket.send(JSON.stringify({ type, seq: this.clientSeq, ...fields }));
    this.persist();
  }

  /** Send a message now, or after the next welcome (media is dropped while offline). */
  send(type, fields = {}) {
    if (this.ready && this.socket && this.socket.readyState === WebSocket.OPEN) {
      if (MEDIA.has(type) && this.socket.bufferedAmount > 2 ** 21) return false; // slow link: skip
      this.raw(type, fields);
      return true;
    }
    if (!MEDIA.has(type)) this.queue.push([type, fields]);
    return false;
  }

  /** Close for good (no reconnect). */
  stop(bye = true, close = false) {
    this.closed = true;
    clearTimeout(this.retry);
    if (this.socket && this.socket.readyState === WebSocket.OPEN) {
      if (bye) this.raw("bye", close ? { close: true } : {});
      this.socket.close(1000);
    }
  }

  /** Drop the socket as a network blip would (tests and the "simulate a blip" button). */
  blip() {
    if (this.socket) this.socket.close(4000, "blip");
  }
}
