// The game's bookkeeping from `expression` messages: what each feedback condition shows,
// where the robot is and the score, and when the motion oscillates.

/** Does the feedback condition ("motion", "motion+face", ...) show `what` ("face", "score")? */
export function allows(feedback, what) {
  if (what === "motion") return true;
  return String(feedback || "").split("+").includes(what);
}

const MOTION = /^(approach|withdraw)-(\d+)$/;

/** Steps towards the person of one expression: `steps`, a numeric `motion`, or its name. */
export function stepsOf(msg) {
  if (typeof msg.steps === "number") return msg.steps;
  if (typeof msg.motion === "number") return msg.motion;
  const m = MOTION.exec(String(msg.motion || ""));
  if (!m) return 0;
  return (m[1] === "approach" ? 1 : -1) * Number(m[2]);
}

function total(expr) {
  for (const key of ["total", "score_total", "total_score"]) if (typeof expr[key] === "number") return expr[key];
  return null;
}

/** The next page state after `msg`: level, distance (one player) or position (Tug of War), scores. */
export function stepOf(msg, state, config = {}, me = null) {
  const history = [...state.history, stepsOf(msg)].slice(-8);
  if (msg.players && typeof msg.position === "number") {
    const players = {};
    for (const [name, expr] of Object.entries(msg.players)) {
      const previous = state.players[name] ? state.players[name].score : 0;
      players[name] = { level: expr.level ?? 0, score: total(expr) ?? (typeof expr.score === "number" ? expr.score : previous) };
    }
    const mine = players[me || "A"] || { level: msg.level ?? 0 };
    return { level: mine.level ?? msg.level ?? 0, position: msg.position, players, history };
  }
  const far = config.far || 300;
  const distance = typeof msg.distance === "number"
    ? msg.distance
    : Math.max(0, Math.min(far, state.distance - stepsOf(msg)));
  const score = total(msg) ?? (typeof msg.score === "number" ? msg.score : state.score);
  return { level: msg.level ?? 0, distance, score, history };
}

/** The robot rocks back and forth when its recent motion keeps changing direction. */
export function oscillating(history) {
  const moves = history.filter((s) => s !== 0);
  let flips = 0;
  for (let i = 1; i < moves.length; i += 1) if (Math.sign(moves[i]) !== Math.sign(moves[i - 1])) flips += 1;
  return flips >= 3;
}
