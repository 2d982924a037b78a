// The experimenter console: plan a study from YAML, watch sessions live, play the Wizard of
// Oz, stop trials, export everything `empathy-rules metrics` reads with one click.

import { api } from "./api.js";
import { LiveClient } from "./live.js";
import { StatePlot } from "./plot.js";
import { createStore, pageParams, rememberToken, savedToken, say } from "./store.js";
import { sensorsOf } from "./zones.js";

const $ = (id) => document.getElementById(id);
const params = pageParams();
const store = createStore({ token: "", sessions: {}, watching: null, pending: {} });
const plot = new StatePlot($("plot"));
let live = null;

const SAMPLES = {
  "paper-000": `study: touch-robots
design: paper-000          # robots A and B; every other subject meets them in reversed order
participants: 11           # or a list: [S01, S02, ...]
robots: {A: combined, B: tbc}
questions: [REQUEST/TOUCH/HEAD]
`,
  "paper-001": `study: emotional-robot
design: paper-001          # feedback between participants x desired behaviour within
participants: 16
feedback: [motion, motion+face, motion+score, motion+face+score]
behaviours: [low, medium, high, either]
trials_per_behaviour: 3    # one-minute trials, grouped by behaviour
seed: 1
`,
};

const token = () => store.get().token;

function cell(row, text) {
  const td = document.createElement("td");
  td.textContent = text ?? "";
  row.appendChild(td);
  return td;
}

function button(text, onClick, attrs = {}) {
  const b = document.createElement("button");
  b.type = "button";
  b.textContent = text;
  for (const [k, v] of Object.entries(attrs)) b.setAttribute(k, v);
  b.addEventListener("click", onClick);
  return b;
}

function condition(s) {
  if (s.kind === "conversation") return s.policy || "";
  const e = s.emotion || {};
  return [e.feedback, e.behaviour, e.game === "tug-of-war" ? `room ${e.room}` : null].filter(Boolean).join(" / ");
}

function renderSessions() {
  const body = $("sessions").querySelector("tbody");
  body.replaceChildren();
  const sessions = Object.values(store.get().sessions).sort((a, b) => (b.created || 0) - (a.created || 0));
  for (const s of sessions) {
    const row = document.createElement("tr");
    row.dataset.session = s.session;
    const id = cell(row, `…${s.session.slice(-6)}`);
    id.title = s.session;
    cell(row, s.kind);
    cell(row, s.label);
    cell(row, condition(s));
    cell(row, s.closed ? "stopped" : s.pending ? `waiting (turn ${s.pending.turn})` : "running");
    const actions = cell(row, "");
    actions.className = "nowrap";
    actions.appendChild(button("Watch", () => watch(s.session), { "aria-label": `watch ${s.session}` }));
    if (!s.closed) actions.appendChild(button("Stop", () => stop(s.session), { "aria-label": `stop ${s.session}` }));
    body.appendChild(row);
  }
}

async function refresh() {
  const data = await api("/v1/sessions", { token: token() });
  const sessions = {};
  for (const s of data.sessions || []) sessions[s.session] = s;
  store.set({ sessions });
  renderSessions();
}

async function stop(session) {
  try {
    await api(`/v1/sessions/${encodeURIComponent(session)}/close`, { token: token(), method: "POST", body: {} });
    say($("status"), `Stopped ${session}.`, "ok");
  } catch (err) {
    say($("status"), `Could not stop ${session}: ${err.message}`, "error");
  }
  refresh().catch(() => {});
}

function line(container, text, attrs = {}) {
  const p = document.createElement("p");
  p.textContent = text;
  for (const [k, v] of Object.entries(attrs)) p.dataset[k] = v;
  container.appendChild(p);
  container.scrollTop = container.scrollHeight;
}

async function watch(session) {
  store.set({ watching: session });
  $("watching").textContent = session;
  $("transcript").replaceChildren();
  $("touches").replaceChildren();
  plot.clear();
  const s = store.get().sessions[session];
  if (s && s.kind === "conversation") control(session);
  try {
    const log = await api(`/v1/sessions/${encodeURIComponent(session)}/log`, { token: token() });
    for (const text of String(log).split("\n").filter(Boolean)) showRecord(JSON.parse(text));
  } catch (err) {
    say($("status"), `Could not read the log of ${session}: ${err.message}`, "warn");
  }
  if (s && s.pending) setPending(session, s.pending);
  else setPending(session, null);
}

function showRecord(record) {
  if (record.schema && record.schema.startsWith("empathy-rules/emotion-steps")) return showExpression(record);
  if (record.element === "ROBOT APPROACH") line($("transcript"), `robot: ${record.speech}`);
  if (record.element === "HUMAN REACTION") {
    line($("transcript"), `person: ${record.utterance ?? "(silence)"}`);
    for (const t of record.touches || []) line($("touches"), `${t.position}${t.duration ? ` for ${t.duration} s` : ""}`);
  }
  if (record.element === "ROBOT RESPONSE") line($("transcript"), `robot: ${record.reply}  [${record.answer} × ${record.touch ?? "—"}]${record.wizard ? " (wizard)" : ""}`);
}

function showExpression(e) {
  plot.add(e);
  $("last-expression").textContent = `step ${e.step}: level ${e.level} (${e.face}), score ${e.score}`;
  $("plot").dataset.steps = String(e.step);
}

function setPending(session, pending) {
  const all = { ...store.get().pending, [session]: pending };
  store.set({ pending: all });
  if (store.get().watching !== session) return;
  $("wizard-send").disabled = !pending;
  $("wizard-turn").textContent = pending
    ? `Turn ${pending.turn}: “${pending.speech || pending.text || pending.question}” (${pending.question})`
    : "No question is waiting.";
  $("wizard-turn").dataset.turn = pending ? String(pending.turn) : "";
}

function onEvent(session, event) {
  const sessions = { ...store.get().sessions };
  const known = sessions[session];
  if (event.type === "created") sessions[session] = { ...event, session };
  else if (known) {
    if (event.type === "asked") known.pending = event;
    if (event.type === "replied") known.pending = null;
    if (event.type === "closed") known.closed = true;
  }
  store.set({ sessions });
  if (event.type === "created" || event.type === "closed" || event.type === "asked" || event.type === "replied") renderSessions();
  if (event.type === "asked") setPending(session, event);
  if (event.type === "replied") setPending(session, null);
  if (store.get().watching !== session) return;
  if (event.type === "asked") line($("transcript"), `robot: ${event.speech}`);
  if (event.type === "touch") line($("touches"), `${event.position}${event.duration ? ` for ${event.duration} s` : ""}`);
  if (event.type === "text" || event.type === "recognised") line($("transcript"), `person: ${event.utterance}`);
  if (event.type === "replied") {
    line($("transcript"), `robot: ${event.reply}  [${event.answer} × ${event.touch ?? "—"}]${event.wizard ? " (wizard)" : ""}`);
    const considered = (event.trace && event.trace.touch && event.trace.touch.considered) || [];
    for (const t of considered) line($("touches"), `${t.position}${t.duration ? ` for ${t.duration} s` : ""}`);
  }
  if (event.type === "expression") showExpression(event);
}

// The Wizard of Oz speaks through a socket bound to the watched session, so the robot's page
// gets the reply at once (its open answer window is closed by it).
const controls = new Map();

function control(session) {
  let client = controls.get(session);
  if (client) return client;
  client = new LiveClient({
    token: token(),
    hello: { session, client: "console-wizard" },
    onMessage: (msg) => {
      if (msg.type === "event" && msg.event && msg.event.type === "replied") {
        say($("wizard-status"), `The robot replied: “${msg.event.reply}”`, "ok");
        $("wizard-status").dataset.reply = msg.event.reply || "";
      } else if (msg.type === "error") {
        say($("wizard-status"), `Not sent: ${msg.message} (${msg.code})`, "error");
      }
    },
    onStatus: () => {},
  });
  client.start();
  controls.set(session, client);
  return client;
}

async function sendWizard() {
  const session = store.get().watching;
  const pending = store.get().pending[session];
  if (!pending) return;
  const answer = document.querySelector('input[name="answer"]:checked').value;
  const touch = document.querySelector('input[name="touch"]:checked').value || undefined;
  const body = { turn: pending.turn, answer };
  if (touch) body.touch = touch;
  if (touch === "MIS-TOUCHED") body.touched = $("touched").value;
  say($("wizard-status"), "Sending…");
  control(session).send("wizard", body);
  setPending(session, null);
}

async function plan() {
  try {
    const result = await api("/v1/studies/plan", { token: token(), method: "POST", body: $("study-yaml").value });
    const body = $("plan-table").querySelector("tbody");
    body.replaceChildren();
    for (const t of result.trials) {
      const row = document.createElement("tr");
      cell(row, t.participant);
      cell(row, t.order);
      cell(row, t.condition);
      const link = document.createElement("a");
      link.href = `/${t.page}?${new URLSearchParams(t.params)}`;
      link.target = "_blank";
      link.rel = "noopener";
      link.textContent = `open ${t.page}`;
      cell(row, "").appendChild(link);
      body.appendChild(row);
    }
    say($("status"), `${result.trials.length} trials planned for ${result.participants.length} participants.`, "ok");
  } catch (err) {
    say($("status"), `The study has a problem: ${err.message}`, "error");
  }
}

async function exportAll() {
  say($("export-status"), "Exporting…");
  try {
    const response = await api("/v1/export", { token: token(), raw: true });
    const blob = await response.blob();
    const link = document.createElement("a");
    link.href = URL.createObjectURL(blob);
    link.download = "empathy-rules-export.zip";
    document.body.appendChild(link);
    link.click();
    link.remove();
    say($("export-status"), `Exported ${Math.round(blob.size / 1024)} KiB: empathy-rules-export.zip (see README.txt inside).`, "ok");
    $("export-status").dataset.done = "true";
  } catch (err) {
    say($("export-status"), `Export failed: ${err.message}`, "error");
  }
}

async function connect(event) {
  if (event) event.preventDefault();
  const value = $("token").value.trim();
  if (!value) { say($("status"), "Enter the operator token.", "error"); return; }
  store.set({ token: value });
  rememberToken(value);
  try {
    await refresh();
  } catch (err) {
    say($("status"), `${err.message} (${err.code})`, "error");
    return;
  }
  try {
    const profile = await api("/v1/profile", { token: value });
    $("touched").replaceChildren(...sensorsOf(profile).map((s) => new Option(s.label, s.id)));
  } catch { /* the wizard still works with typed attributes */ }
  $("plan").disabled = false;
  $("export").disabled = false;
  if (live) live.stop(false);
  live = new LiveClient({
    token: value,
    hello: { client: "console" },
    onMessage: (msg) => {
      if (msg.type === "welcome") live.send("watch", { session: null });
      else if (msg.type === "event") onEvent(msg.session, msg.event);
      else if (msg.type === "error") say($("status"), `Server: ${msg.message}`, "error");
    },
    onStatus: (state, detail) => {
      say($("status"), state === "live" ? "Connected: watching every session." : `${state} ${detail || ""}`, state === "live" ? "ok" : "warn");
      document.body.dataset.live = state;
    },
  });
  window.__console = { live, store };
  live.start();
}

$("study-sample").addEventListener("change", (e) => { $("study-yaml").value = SAMPLES[e.target.value]; });
$("study-yaml").value = SAMPLES["paper-000"];
$("auth").addEventListener("submit", connect);
$("plan").addEventListener("click", plan);
$("export").addEventListener("click", exportAll);
$("wizard-send").addEventListener("click", sendWizard);
$("token").value = savedToken(params);
if (params.autoconnect === "1" && $("token").value) connect();
