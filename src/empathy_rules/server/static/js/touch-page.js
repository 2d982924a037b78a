// The touch robot page (paper 000): zones from the device profile, typed or spoken answers,
// the robot's question and reply in large text and aloud, and the decision trace.

import { api } from "./api.js";
import { LiveClient } from "./live.js";
import { PcmStreamer, openMedia } from "./media.js";
import { createStore, pageParams, rememberToken, savedToken, say } from "./store.js";
import { drawTouchRobot, sensorsOf } from "./zones.js";

const $ = (id) => document.getElementById(id);
const params = pageParams();
const store = createStore({ turn: null, session: null, touches: [] });
let live = null;
let mic = null;
let pcm = null;
let countdown = null;

const DEFAULT_SENSORS = ["head", "left-hand", "right-hand", "left-foot", "right-foot", "abdomen"]
  .map((id) => ({ id, position: id.toUpperCase(), label: id.replace("-", " ") }));

function speak(text, audio) {
  if (!$("voice-out").checked || !text) return;
  if (audio) {
    const player = new Audio(`data:audio/wav;base64,${audio}`);
    player.play().catch(() => speakLocally(text));
    return;
  }
  speakLocally(text);
}

function speakLocally(text) {
  if (!("speechSynthesis" in window)) return;
  window.speechSynthesis.cancel();
  const utterance = new SpeechSynthesisUtterance(text);
  utterance.rate = 0.9;
  window.speechSynthesis.speak(utterance);
}

async function loadProfile(token) {
  try {
    const profile = await api("/v1/profile", { token });
    const sensors = sensorsOf(profile);
    return sensors.length ? sensors : DEFAULT_SENSORS;
  } catch (err) {
    say($("status"), `Could not read the device profile (${err.message}); showing the paper's six sensors.`, "warn");
    return DEFAULT_SENSORS;
  }
}

function onTouch(touch) {
  if (!live) { say($("status"), "Start the session first.", "warn"); return; }
  live.send("touch", touch);
  store.set({ touches: [...store.get().touches, touch] });
  say($("heard"), `Touched: ${touch.position} (${touch.duration.toFixed(1)} s).`);
}

function showTrace(record) {
  const trace = record.trace || {};
  const meaning = record.meaning || {};
  const fmt = (pair) => (Array.isArray(pair) ? `[${pair.map((c) => (c === null ? "NULL" : `<${c}>`)).join(", ")}]` : "NULL");
  $("meaning-u").textContent = `${fmt(meaning.utterance || trace.concepts)}  → ${record.answer || trace.answer || "—"}`;
  $("meaning-a").textContent = `${fmt(meaning.action || (trace.touch && trace.touch.meaning))}  → ${record.touch || "—"}`;
  const cell = trace.cell;
  $("cell").textContent = cell
    ? `${cell.table}: answer <${cell.answer}> × touch <${cell.touch}> → use ${cell.use}${cell.case ? ` (case ${cell.case})` : ""}`
    : `none (${trace.step || "DBC"}: REPLY(C_u1))`;
}

function onMessage(msg) {
  switch (msg.type) {
    case "welcome":
      store.set({ session: msg.session });
      $("ask").disabled = false;
      $("send").disabled = false;
      $("talk").disabled = false;
      document.body.dataset.session = msg.session;
      if (!msg.resumed && params.ask !== "0") ask();
      break;
    case "say": {
      if (typeof msg.turn === "number") store.set({ turn: msg.turn, touches: [] });
      if (!msg.question) { speak(msg.text, msg.audio); break; } // the reply, spoken
      $("question").textContent = msg.text;
      $("question").dataset.question = msg.question || "";
      $("question").dataset.turn = String(msg.turn ?? "");
      $("reply").textContent = "";
      $("reply").dataset.answer = "";
      $("reply").dataset.touch = "";
      say($("heard"), ""); // what was touched or heard belongs to the last question
      speak(msg.text, msg.audio);
      startWindow(msg.answer_window);
      break;
    }
    case "reply": {
      clearInterval(countdown);
      $("window").textContent = "";
      $("reply").textContent = msg.reply || "";
      $("reply").dataset.answer = msg.answer || "";
      $("reply").dataset.touch = msg.touch || "";
      $("reply").dataset.turn = String(msg.turn ?? "");
      $("reply").dataset.wizard = String(Boolean(msg.wizard));
      if (msg.late) say($("heard"), "The answer came after the robot stopped listening; it counted as silence.", "warn");
      // With audio_out the server follows with a `say` carrying the reply's voice.
      showTrace(msg);
      break;
    }
    case "recognised":
      say($("heard"), msg.utterance ? `Heard: “${msg.utterance}”` : "The robot did not catch any words.");
      break;
    case "error":
      say($("status"), `Server: ${msg.message} (${msg.code})`, "error");
      break;
    default:
      break;
  }
}

function startWindow(seconds) {
  clearInterval(countdown);
  if (!seconds) return;
  let left = Math.round(seconds);
  $("window").textContent = `${left} s to answer`;
  countdown = setInterval(() => {
    left -= 1;
    $("window").textContent = left > 0 ? `${left} s to answer` : "";
    if (left <= 0) clearInterval(countdown);
  }, 1000);
}

function ask() {
  const question = $("question-id").value || params.question || undefined;
  live.send("ask", question ? { question } : {});
}

function onStatus(state, detail = "") {
  const text = {
    connecting: "Connecting to the robot…",
    reconnecting: "Reconnecting…",
    live: detail === "resumed" ? "Connected again — the conversation goes on." : "The robot is ready.",
    offline: `Network problem: ${detail}. The conversation is kept.`,
    refused: `The server refused the connection: ${detail}`,
    closed: "Disconnected.",
  }[state] || state;
  say($("status"), text, state === "live" ? "ok" : state === "offline" || state === "reconnecting" ? "warn" : "");
  document.body.dataset.live = state;
}

async function toggleTalk() {
  if (pcm) {
    pcm.stop();
    pcm = null;
    live.send("audio-end", {});
    $("talk").textContent = "Speak";
    $("talk").setAttribute("aria-pressed", "false");
    return;
  }
  if (!mic) {
    const opened = await openMedia({ video: false, audio: true });
    if (opened.problem) {
      say($("heard"), `${opened.problem} You can still type your answer.`, "error");
      return;
    }
    mic = opened.stream;
  }
  let sent = 0; // seconds of audio the server was sent, shown on the button (data-seconds)
  const streamer = new PcmStreamer(mic, { onChunk: (chunk) => {
    if (live.send("audio", chunk)) $("talk").dataset.seconds = (sent += streamer.chunkSeconds).toFixed(2);
  } });
  pcm = streamer;
  $("talk").dataset.seconds = "0";
  await pcm.start();
  $("talk").textContent = "Stop speaking";
  $("talk").setAttribute("aria-pressed", "true");
}

async function start(event) {
  event.preventDefault();
  const token = $("token").value.trim();
  if (!token) { say($("status"), "Enter the robot's token first (the experimenter has it).", "error"); return; }
  rememberToken(token);
  const sensors = await loadProfile(token);
  drawTouchRobot($("bear"), sensors, onTouch);
  const participant = $("participant").value.trim();
  const create = { kind: "conversation", policy: $("policy").value, label: params.label || `participant=${participant}` };
  if (params.seed) create.seed = Number(params.seed);
  if (params.script) create.script = params.script;
  if (params.answer_window) create.answer_window = Number(params.answer_window);
  if (live) live.stop(true);
  live = new LiveClient({ token, hello: { create, audio_out: $("voice-out").checked }, onMessage, onStatus });
  window.__robot = { live, store };
  live.start();
  $("start").disabled = true;
}

function init() {
  $("token").value = savedToken(params);
  if (params.policy) $("policy").value = params.policy;
  if (params.participant) $("participant").value = params.participant;
  if (params.voice === "off") $("voice-out").checked = false;
  for (const q of (params.questions || "REQUEST/TOUCH/HEAD,REQUEST/TOUCH/LEFT-HAND,QUESTION/TEMPERATURE/COLD").split(",")) {
    const option = document.createElement("option");
    option.value = q;
    option.textContent = q;
    $("question-id").appendChild(option);
  }
  if (params.question) $("question-id").value = params.question;
  drawTouchRobot($("bear"), DEFAULT_SENSORS, onTouch);
  $("setup").addEventListener("submit", start);
  $("ask").addEventListener("click", ask);
  const send = () => {
    const utterance = $("answer").value.trim();
    live.send("text", { utterance });
    $("answer").value = "";
    say($("heard"), utterance ? `You said: “${utterance}”` : "You sent no words.");
  };
  $("send").addEventListener("click", send);
  $("answer").addEventListener("keydown", (e) => { if (e.key === "Enter") { e.preventDefault(); send(); } });
  $("talk").addEventListener("click", toggleTalk);
  $("show-trace").addEventListener("change", (e) => $("trace").classList.toggle("hidden", !e.target.checked));
  if (params.trace === "1") { $("show-trace").checked = true; $("trace").classList.remove("hidden"); }
  if (params.autostart === "1") $("start").click();
}

init();
