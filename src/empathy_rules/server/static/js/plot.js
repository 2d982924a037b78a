// A small live line plot on a <canvas>: the state vector (0..1) and the level (-3..3).

const COLOURS = { friend: "#ffb347", foe: "#8fb3ff", absorbed: "#c9d3dd" };

export class StatePlot {
  constructor(canvas, limit = 600) {
    this.canvas = canvas;
    this.limit = limit;
    this.points = [];
  }

  clear() {
    this.points = [];
    this.draw();
  }

  add(expression) {
    this.points.push({ state: expression.state || {}, level: expression.level ?? 0 });
    if (this.points.length > this.limit) this.points.shift();
    this.draw();
  }

  draw() {
    const { canvas, points } = this;
    const ctx = canvas.getContext("2d");
    const w = canvas.width;
    const h = canvas.height;
    ctx.clearRect(0, 0, w, h);
    ctx.strokeStyle = "#2f3a46";
    ctx.lineWidth = 1;
    for (const y of [0.25, 0.5, 0.75]) { ctx.beginPath(); ctx.moveTo(0, h * y); ctx.lineTo(w, h * y); ctx.stroke(); }
    if (points.length < 2) return;
    const x = (i) => (i / (this.limit - 1)) * w;
    for (const [name, colour] of Object.entries(COLOURS)) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = 2.5;
      ctx.beginPath();
      points.forEach((p, i) => {
        const y = h - (Number(p.state[name]) || 0) * h;
        if (i === 0) ctx.moveTo(x(i), y); else ctx.lineTo(x(i), y);
      });
      ctx.stroke();
    }
    ctx.strokeStyle = "#ffffff";
    ctx.setLineDash([6, 4]);
    ctx.beginPath();
    points.forEach((p, i) => {
      const y = h / 2 - (p.level / 3) * (h / 2 - 4);
      if (i === 0) ctx.moveTo(x(i), y); else ctx.lineTo(x(i), y);
    });
    ctx.stroke();
    ctx.setLineDash([]);
  }
}
