// The robot's seven faces (paper 001, Figure 1): friendly 3..1, neutral, foe 1..3, as SVG.
//
// A face is drawn in a 200 x 200 box centred on (0, 0). Levels come from the server's
// `expression` messages; names are the bundled model's (beaming ... scowling).

export const FACES = {
  3: "beaming", 2: "smiling", 1: "content", 0: "neutral", "-1": "wary", "-2": "frowning", "-3": "scowling",
};

const NS = "http://www.w3.org/2000/svg";

export function el(name, attrs = {}, parent = null) {
  const node = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  if (parent) parent.appendChild(node);
  return node;
}

function skin(level) {
  if (level > 0) return ["#ffd27a", "#ffe7b0", "#ffb347"][level - 1];
  if (level < 0) return ["#c3d3ee", "#9fb5e0", "#7f97cf"][-level - 1];
  return "#e6e6e6";
}

/** The SVG group of a face at `level` (-3..3); `hidden` draws the blank screen of "motion only". */
export function drawFace(level, { hidden = false } = {}) {
  const g = el("g", { class: "face", "data-level": hidden ? "" : level, "data-face": hidden ? "hidden" : FACES[level] });
  if (hidden) {
    el("circle", { r: 92, fill: "#3c4652", stroke: "#1b2027", "stroke-width": 8 }, g);
    el("rect", { x: -50, y: -14, width: 100, height: 28, rx: 14, fill: "#56626f" }, g);
    return g;
  }
  const k = Math.max(-3, Math.min(3, Math.round(level)));
  el("circle", { r: 92, fill: skin(k), stroke: "#222", "stroke-width": 8 }, g);
  const title = el("title", {}, g);
  title.textContent = `${FACES[k]} face (level ${k})`;
  // Eyes: wider when pleased, narrowed when wary.
  const eyeRy = k >= 0 ? 14 + 2 * k : 14 + 3 * k;
  for (const x of [-34, 34]) el("ellipse", { cx: x, cy: -22, rx: 11, ry: Math.max(4, eyeRy), fill: "#222" }, g);
  // Brows: raised and relaxed when friendly, pulled down to the middle when foe.
  const tilt = k < 0 ? -k * 7 : -k * 2;
  const lift = k > 0 ? 4 * k : 0;
  for (const side of [-1, 1]) {
    const inner = side * 16;
    const outer = side * 52;
    el("line", {
      x1: outer, y1: -50 - lift, x2: inner, y2: -50 - lift + tilt,
      stroke: "#222", "stroke-width": 8, "stroke-linecap": "round",
    }, g);
  }
  // Mouth: a curve whose bend follows the level; beaming opens, scowling bares a grimace.
  const bend = 14 * k;
  if (k === 3) {
    el("path", { d: "M -46 28 Q 0 92 46 28 Z", fill: "#7a1f1f", stroke: "#222", "stroke-width": 7, "stroke-linejoin": "round" }, g);
    el("path", { d: "M -30 42 Q 0 56 30 42", fill: "none", stroke: "#fff", "stroke-width": 6 }, g);
  } else if (k === -3) {
    el("rect", { x: -40, y: 34, width: 80, height: 24, rx: 6, fill: "#fff", stroke: "#222", "stroke-width": 7 }, g);
    el("line", { x1: -40, y1: 46, x2: 40, y2: 46, stroke: "#222", "stroke-width": 4 }, g);
  } else {
    el("path", {
      d: `M -44 ${40 - bend / 3} Q 0 ${40 + bend} 44 ${40 - bend / 3}`,
      fill: "none", stroke: "#222", "stroke-width": 8, "stroke-linecap": "round",
    }, g);
  }
  if (k >= 2) for (const x of [-58, 58]) el("circle", { cx: x, cy: 18, r: 12, fill: "#ff8f8f", opacity: 0.6 }, g);
  return g;
}

/** A stand-alone <svg> of one face (the console and the gallery use it). */
export function faceSVG(level, size = 96, options = {}) {
  const svg = el("svg", { viewBox: "-100 -100 200 200", width: size, height: size, role: "img" });
  svg.setAttribute("aria-label", options.hidden ? "face hidden" : `${FACES[level]} face`);
  svg.appendChild(drawFace(level, options));
  return svg;
}
