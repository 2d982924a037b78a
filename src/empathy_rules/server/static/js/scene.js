// The simulated robot's world (paper 001 §4.1): the robot approaches and withdraws on a floor
// seen from the participant's place; in Tug of War it stands on the rope between two players.

import { FACES, drawFace, el } from "./faces.js";

const W = 1000;
const H = 600;
const HORIZON = 235;

function drawRobot(parent, level, showFace) {
  const robot = el("g", { class: "robot-body" }, parent);
  for (const x of [-62, 62]) el("circle", { cx: x, cy: -22, r: 22, fill: "#30363d", stroke: "#999", "stroke-width": 4 }, robot);
  el("rect", { x: -92, y: -232, width: 184, height: 200, rx: 30, fill: "#d8dde3", stroke: "#555", "stroke-width": 6 }, robot);
  el("rect", { x: -46, y: -188, width: 92, height: 56, rx: 10, fill: "#9aa5b1" }, robot);
  el("rect", { x: -14, y: -262, width: 28, height: 34, fill: "#9aa5b1" }, robot);
  const head = el("g", { transform: "translate(0 -360) scale(0.98)" }, robot);
  head.appendChild(drawFace(level, { hidden: !showFace }));
  return robot;
}

function describe(level, showFace) {
  const mood = level > 0 ? "comes closer" : level < 0 ? "backs away" : "stays where it is";
  return showFace ? `the robot looks ${FACES[level]} and ${mood}` : `the robot ${mood}`;
}

/** One-player scene: distance 0 is at the participant, `far` is the back of the room. */
export class RoomScene {
  constructor(svg, { far = 300, showFace = true } = {}) {
    this.svg = svg;
    this.far = far;
    this.showFace = showFace;
    svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
    // a tall (portrait) scene shows the middle of the room, bigger, instead of letterboxing it
    svg.setAttribute("preserveAspectRatio", "xMidYMid slice");
    svg.replaceChildren();
    el("rect", { x: 0, y: 0, width: W, height: HORIZON, fill: "#26313d" }, svg);
    el("polygon", { points: `0,${H} ${W},${H} ${W * 0.7},${HORIZON} ${W * 0.3},${HORIZON}`, fill: "#4a3b2c" }, svg);
    el("rect", { x: 0, y: HORIZON, width: W * 0.3, height: H - HORIZON, fill: "#3a2e22" }, svg);
    el("rect", { x: W * 0.7, y: HORIZON, width: W * 0.3, height: H - HORIZON, fill: "#3a2e22" }, svg);
    for (let i = 1; i < 6; i += 1) {
      const t = i / 6;
      const y = HORIZON + (H - HORIZON) * t * t;
      el("line", { x1: 0, y1: y, x2: W, y2: y, stroke: "#00000033", "stroke-width": 2 }, svg);
    }
    this.holder = el("g", { class: "robot", "data-distance": "" }, svg);
    this.level = null;
  }

  /** Place the robot at `distance` with the face of `level`; `oscillating` wobbles it. */
  update({ level, distance, oscillating = false }) {
    const t = Math.max(0, Math.min(1, distance / this.far));
    const scale = 1.05 - 0.8 * t;
    const y = H - 8 - (H - 8 - HORIZON - 30) * t;
    if (level !== this.level) {
      this.holder.replaceChildren();
      this.inner = el("g", {}, this.holder);
      drawRobot(this.inner, level, this.showFace);
      this.level = level;
      this.svg.setAttribute("aria-label", describe(level, this.showFace));
    }
    this.holder.setAttribute("transform", `translate(${W * 0.56} ${y}) scale(${scale.toFixed(3)})`);
    this.holder.dataset.distance = String(Math.round(distance * 10) / 10);
    this.inner.classList.toggle("oscillating", oscillating);
  }
}

/** Tug of War: players A (left) and B (right), the robot `position` units from the middle
 * towards A, in [-reach, reach]. */
export class RopeScene {
  constructor(svg, { reach = 150, showFace = true, me = "A" } = {}) {
    this.svg = svg;
    this.reach = reach;
    this.showFace = showFace;
    svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
    svg.setAttribute("preserveAspectRatio", "xMidYMid meet");
    svg.replaceChildren();
    el("rect", { x: 0, y: 0, width: W, height: 430, fill: "#26313d" }, svg);
    el("rect", { x: 0, y: 430, width: W, height: H - 430, fill: "#3d5a2e" }, svg);
    el("line", { x1: 100, y1: 470, x2: 900, y2: 470, stroke: "#d9b77a", "stroke-width": 10 }, svg);
    el("line", { x1: 500, y1: 440, x2: 500, y2: 500, stroke: "#ffffff", "stroke-width": 4, "stroke-dasharray": "8 6" }, svg);
    for (const [x, name] of [[70, "A"], [930, "B"]]) {
      const p = el("g", { transform: `translate(${x} 470)` }, svg);
      el("circle", { cx: 0, cy: -120, r: 34, fill: name === me ? "#ffd34d" : "#c9d3dd" }, p);
      el("rect", { x: -30, y: -84, width: 60, height: 84, rx: 14, fill: name === me ? "#ffd34d" : "#c9d3dd" }, p);
      const label = el("text", { x: 0, y: -170, "text-anchor": "middle", "font-size": 34, fill: "#fff", "font-weight": 700 }, p);
      label.textContent = name === me ? `${name} (you)` : name;
    }
    this.holder = el("g", { class: "robot", "data-position": "0" }, svg);
    this.level = null;
  }

  update({ level, position, oscillating = false }) {
    const p = Math.max(-this.reach, Math.min(this.reach, position));
    const x = 500 - (p / this.reach) * 360; // the server's position counts towards A (left)
    if (level !== this.level) {
      this.holder.replaceChildren();
      this.inner = el("g", {}, this.holder);
      drawRobot(this.inner, level, this.showFace);
      this.level = level;
      this.svg.setAttribute("aria-label", describe(level, this.showFace));
    }
    this.holder.setAttribute("transform", `translate(${x.toFixed(1)} 462) scale(0.55)`);
    this.holder.dataset.position = String(Math.round(p * 10) / 10);
    this.inner.classList.toggle("oscillating", oscillating);
  }
}
