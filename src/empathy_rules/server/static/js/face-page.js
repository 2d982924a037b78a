// The emotional robot page (paper 001): camera + microphone -> server; `expression` -> the robot.

import { LiveClient } from "./live.js";
import { FrameSampler, PcmStreamer, openMedia } from "./media.js";
import { RoomScene, RopeScene } from "./scene.js";
import { createStore, pageParams, rememberToken, savedToken, say } from "./store.js";
import { allows, oscillating, stepOf } from "./game.js";

const $ = (id) => document.getElementById(id);
const params = pageParams();
const store = createStore({
  level: 0, distance: 150, position: 0, score: 0, players: {}, running: false, history: [], positions: {},
});
let live = null;
let media = null;
let sampler = null;
let pcm = null;
let timer = null;
let scene = null;
let config = {};

function fill() {
  $("token").value = savedToken(params);
  for (const key of ["feedback", "behaviour", "game", "room", "participant", "trial"]) {
    if (params[key]) $(key).value = params[key];
  }
  if (params.camera === "off") $("camera-in-scene").checked = false;
}

function settings() {
  return {
    token: $("token").value.trim(),
    feedback: $("feedback").value,
    behaviour: $("behaviour").value,
    game: $("game").value,
    room: $("room").value.trim(),
    participant: $("participant").value.trim(),
    trial: Number($("trial").value) || 1,
    seconds: Number(params.seconds) || 60,
  };
}

function buildScene(s, me = "A") {
  const showFace = allows(s.feedback, "face");
  scene = s.game === "tug-of-war"
    ? new RopeScene($("stage"), { showFace, me, reach: config.reach || 150 })
    : new RoomScene($("stage"), { showFace, far: config.far || 300 });
  // What the condition does not allow is taken out of the page, not only hidden.
  const score = allows(s.feedback, "score");
  for (const [id, wanted] of [["score-panel", score && s.game !== "tug-of-war"], ["rope-scores", score && s.game === "tug-of-war"]]) {
    const node = $(id);
    if (node && !score) node.remove();
    else if (node) node.classList.toggle("hidden", !wanted);
  }
  $("projection").classList.toggle("hidden", !$("camera-in-scene").checked);
  $("scene").dataset.feedback = s.feedback;
  $("scene").dataset.game = s.game;
  render(store.get());
}

function render(state) {
  if (!scene) return;
  const osc = oscillating(state.history);
  if (scene instanceof RopeScene) {
    scene.update({ level: state.level, position: state.position, oscillating: osc });
    for (const p of ["A", "B"]) {
      const node = $(`score-${p.toLowerCase()}`);
      const value = state.players[p] ? state.players[p].score : 0;
      if (node) { node.dataset.score = String(value); node.firstChild.textContent = String(value); }
    }
  } else {
    scene.update({ level: state.level, distance: state.distance, oscillating: osc });
  }
  const node = $("score");
  if (node) { node.dataset.score = String(state.score); node.firstChild.textContent = String(state.score); }
}

function onExpression(msg) {
  const s = store.get();
  const next = stepOf(msg, s, config, settings().game === "tug-of-war" ? store.get().me : null);
  if (msg.players && !s.bothIn) {
    next.bothIn = true;
    say($("result"), "Both players are in: pull the robot your way!");
  }
  if (typeof msg.position === "number") {
    // Where the robot stood at each step (both players' pages must agree on it).
    const positions = { ...s.positions, [msg.step]: msg.position };
    const keys = Object.keys(positions);
    if (keys.length > 600) delete positions[keys[0]];
    next.positions = positions;
  }
  store.set(next);
}

function onMessage(msg) {
  if (msg.type === "welcome") {
    if (msg.room && typeof msg.room.reach === "number") config = { ...config, reach: msg.room.reach };
    if (msg.room && msg.room.name) $("room").value = msg.room.name;
    const me = msg.player || store.get().me || "A";
    if (msg.feedback) $("feedback").value = msg.feedback; // player B plays A's condition
    document.body.dataset.player = me;
    if (msg.room) say($("result"), msg.room.waiting ? `Room “${msg.room.name}”: waiting for the second player to join.` : `Room “${msg.room.name}”: both players are in.`);
    store.set({ me, session: msg.session });
    if (!store.get().running) begin(me, msg);
  } else if (msg.type === "expression") {
    onExpression(msg);
    if (msg.ending) {
      const me = store.get().me;
      const words = { reached: "The robot reached a player.", timeout: "Time is up.", left: "The other player left." }[msg.ending] || "The game is over.";
      finish(`${words} ${msg.winner === "draw" ? "It is a draw." : msg.winner === me ? "You won!" : msg.winner ? `Player ${msg.winner} won.` : ""}`);
    }
  } else if (msg.type === "error") {
    say($("status"), `Server: ${msg.message} (${msg.code})`, "error");
    if (["session-not-found", "session-closed", "room-full", "room-not-found"].includes(msg.code)) finish(msg.message);
  } else if (msg.type === "closed" || msg.type === "end" || msg.type === "game-over") {
    finish(msg.message || "The experimenter ended the trial.");
  }
}

function onStatus(state, detail = "") {
  const text = {
    connecting: "Connecting to the robot…",
    reconnecting: "Reconnecting…",
    live: detail === "resumed" ? "Connected again — the trial goes on." : "The robot is watching and listening.",
    offline: `Network problem: ${detail}. The trial is kept.`,
    refused: `The server refused the connection: ${detail}`,
    failed: `Cannot connect: ${detail}`,
    closed: "Disconnected.",
  }[state] || state;
  say($("status"), text, state === "live" ? "ok" : state === "offline" || state === "reconnecting" ? "warn" : state === "closed" ? "" : "error");
  document.body.dataset.live = state;
}

async function begin(me, welcome) {
  const s = settings();
  store.set({ running: true, level: 0, distance: config.start || 150, position: 0, score: 0, history: [], positions: {}, bothIn: false });
  document.body.dataset.trial = "running";
  buildScene(s, me);
  $("stop").disabled = false;
  $("start").disabled = true;
  $("join").disabled = true;
  const t0 = performance.now();
  const at = () => (performance.now() - t0) / 1000;
  if (media) {
    sampler = new FrameSampler($("camera"), {
      width: Number(params.width) || 640, height: Number(params.height) || 480, fps: 10,
      onFrame: (frame) => live && live.send("frame", { at: at(), ...frame }),
    });
    sampler.start();
    if (media.getAudioTracks().length) {
      pcm = new PcmStreamer(media, { onChunk: (chunk) => live && live.send("audio", chunk) });
      pcm.start().catch((err) => say($("status"), `Microphone stream failed: ${err.message}`, "error"));
    }
  }
  let left = s.seconds - (welcome && welcome.elapsed ? welcome.elapsed : 0);
  const tick = () => {
    $("timer").textContent = `${Math.floor(left / 60)}:${String(Math.floor(left % 60)).padStart(2, "0")}`;
    if (left <= 0) finish("Time is up.");
    left -= 1;
  };
  tick();
  timer = setInterval(tick, 1000);
}

function finish(reason) {
  const state = store.get();
  if (!state.running && !live) return;
  clearInterval(timer);
  if (sampler) sampler.stop();
  if (pcm) pcm.stop();
  if (live) live.stop(true, true);
  live = null;
  store.set({ running: false });
  const s = settings();
  const score = s.game === "tug-of-war" && state.players[state.me] ? state.players[state.me].score : state.score;
  $("result").textContent = allows(s.feedback, "score") ? `${reason} Final score: ${score}.` : `${reason} Thank you!`;
  document.body.dataset.trial = "over";
  $("stop").disabled = true;
  $("start").disabled = false;
  $("join").disabled = false;
}

async function connect(hello) {
  const s = settings();
  if (!s.token) { say($("status"), "Enter the robot's token first (the experimenter has it).", "error"); return; }
  rememberToken(s.token);
  const opened = await openMedia({ video: true, audio: true });
  media = opened.stream;
  if (opened.problem) {
    say($("media"), `${opened.problem} The robot cannot see or hear you, so it will stay neutral.`, "error");
    $("media").classList.remove("hidden");
  } else {
    $("camera").srcObject = media;
    await $("camera").play().catch(() => {});
  }
  config = {};
  live = new LiveClient({ token: s.token, hello, onMessage, onStatus, storageKey: null });
  live.start();
  window.__robot = { live, store };
}

$("setup").addEventListener("submit", (e) => {
  e.preventDefault();
  const s = settings();
  const create = {
    kind: "emotion-game", game: s.game, feedback: s.feedback, behaviour: s.behaviour,
    label: params.label || `participant=${s.participant};trial=${s.trial}`,
  };
  if (params.seed) create.seed = Number(params.seed);
  if (s.game === "tug-of-war") {
    if (!s.room) $("room").value = `room-${Math.floor(Math.random() * 90000) + 10000}`;
    create.room = $("room").value.trim();
  }
  connect({ create });
});
$("join").addEventListener("click", () => {
  const s = settings();
  if (!s.room) { say($("status"), "Type the room name the first player chose.", "error"); return; }
  $("game").value = "tug-of-war";
  connect({ room: s.room, create: { kind: "emotion-game", label: params.label || `participant=${s.participant};trial=${s.trial}` } });
});
$("stop").addEventListener("click", () => finish("Trial stopped."));
store.subscribe(render);
fill();
buildScene(settings());
if (params.autostart === "1") $("start").click();
if (params.autojoin === "1") $("join").click();
