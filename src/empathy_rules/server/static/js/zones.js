// The stuffed robot (paper 000, Figure 2) with one touch zone per sensor of the device profile.
//
// Positions the paper's robot has (head, hands, feet, abdomen) sit where they are on the toy;
// the robot faces the person, so its left hand is on the viewer's right. Any other sensor a
// profile names gets a labelled pad of its own around the body, so another profile draws
// other zones without changes here.

import { el } from "./faces.js";

const PLACES = {
  HEAD: { shape: "circle", cx: 300, cy: 165, r: 112 },
  ABDOMEN: { shape: "ellipse", cx: 300, cy: 440, rx: 100, ry: 110 },
  "RIGHT-HAND": { shape: "ellipse", cx: 100, cy: 395, rx: 72, ry: 56 },
  "LEFT-HAND": { shape: "ellipse", cx: 500, cy: 395, rx: 72, ry: 56 },
  "RIGHT-FOOT": { shape: "ellipse", cx: 205, cy: 640, rx: 72, ry: 50 },
  "LEFT-FOOT": { shape: "ellipse", cx: 395, cy: 640, rx: 72, ry: 50 },
};
const SPARE = [[70, 90], [530, 90], [70, 640], [530, 640], [70, 250], [530, 250], [300, 740]];

/** [{id, position, label}] from the profile, whatever its exact shape. */
export function sensorsOf(profile) {
  const p = profile && typeof profile.profile === "object" && profile.profile ? profile.profile : profile;
  const list = (p && ((p.touch && p.touch.sensors) || p.sensors || p.touch_sensors || p.positions || p.touch_positions)) || [];
  const items = Array.isArray(list) ? list : Object.entries(list).map(([id, position]) => ({ id, position }));
  return items.map((s) => {
    if (typeof s === "string") return { id: s.toLowerCase(), position: s.toUpperCase() };
    const id = s.id || s.sensor || String(s.position).toLowerCase();
    const position = String(s.position || s.concept || id).toUpperCase();
    return { id, position, label: s.label || id.replace(/-/g, " ") };
  }).map((s) => ({ ...s, label: s.label || s.id.replace(/-/g, " ") }));
}

function drawToy(svg) {
  const body = el("g", { class: "toy", "aria-hidden": "true", "pointer-events": "none" }, svg);
  for (const x of [215, 385]) el("circle", { cx: x, cy: 70, r: 42, fill: "#b07a47" }, body);
  el("ellipse", { cx: 300, cy: 450, rx: 170, ry: 190, fill: "#b07a47" }, body);
  el("ellipse", { cx: 300, cy: 165, rx: 150, ry: 135, fill: "#b07a47" }, body);
  return body;
}

function drawFaceOnHead(svg) {
  const g = el("g", { "pointer-events": "none", "aria-hidden": "true" }, svg);
  for (const x of [255, 345]) el("circle", { cx: x, cy: 150, r: 13, fill: "#222" }, g);
  el("ellipse", { cx: 300, cy: 190, rx: 20, ry: 14, fill: "#5a3a22" }, g);
  el("path", { d: "M 270 215 Q 300 240 330 215", fill: "none", stroke: "#5a3a22", "stroke-width": 6, "stroke-linecap": "round" }, g);
}

/** Draw the toy and its zones into `svg`; onTouch({position, duration, pressure}) on each press. */
export function drawTouchRobot(svg, sensors, onTouch) {
  svg.replaceChildren();
  svg.setAttribute("viewBox", "0 0 600 790");
  drawToy(svg);
  let spare = 0;
  const zones = [];
  for (const sensor of sensors) {
    const place = PLACES[sensor.position] || (() => {
      const [cx, cy] = SPARE[spare % SPARE.length];
      spare += 1;
      return { shape: "circle", cx, cy, r: 46 };
    })();
    const zone = el("g", {
      class: "zone", tabindex: 0, role: "button", "data-position": sensor.id, "data-concept": sensor.position,
    }, svg);
    zone.setAttribute("aria-label", `touch the robot's ${sensor.label} (hold longer to press harder)`);
    const pad = place.shape === "circle"
      ? el("circle", { class: "pad", cx: place.cx, cy: place.cy, r: place.r }, zone)
      : el("ellipse", { class: "pad", cx: place.cx, cy: place.cy, rx: place.rx, ry: place.ry }, zone);
    pad.setAttribute("fill-opacity", sensor.position === "HEAD" ? "0.35" : "0.85");
    const text = el("text", { x: place.cx, y: place.cy + (sensor.position === "HEAD" ? -70 : 8), "text-anchor": "middle" }, zone);
    text.textContent = sensor.label;
    wirePress(zone, sensor, onTouch);
    zones.push(zone);
  }
  drawFaceOnHead(svg);
  return zones;
}

/** Press duration as pressure: a pen or touchscreen's own pressure wins, else 0.3 + duration. */
export function pressureOf(duration, reported) {
  if (typeof reported === "number" && reported > 0 && reported !== 0.5) return Math.min(1, reported);
  return Math.min(1, Math.round((0.3 + duration) * 100) / 100);
}

function wirePress(zone, sensor, onTouch) {
  let started = null;
  let reported = null;
  const down = (pressure) => {
    if (started !== null) return;
    started = performance.now();
    reported = pressure;
    zone.dataset.pressed = "true";
  };
  const up = () => {
    if (started === null) return;
    const duration = Math.round(performance.now() - started) / 1000;
    started = null;
    zone.dataset.pressed = "false";
    onTouch({ position: sensor.id, duration, pressure: pressureOf(duration, reported) });
  };
  zone.addEventListener("pointerdown", (e) => {
    e.preventDefault();
    try { zone.setPointerCapture(e.pointerId); } catch { /* a pointer the browser no longer tracks */ }
    down(e.pointerType === "mouse" ? null : e.pressure);
  });
  zone.addEventListener("pointerup", up);
  zone.addEventListener("pointercancel", up);
  zone.addEventListener("keydown", (e) => {
    if ((e.key === "Enter" || e.key === " ") && !e.repeat) { e.preventDefault(); down(null); }
  });
  zone.addEventListener("keyup", (e) => {
    if (e.key === "Enter" || e.key === " ") { e.preventDefault(); up(); }
  });
  zone.addEventListener("blur", up);
}
