// The one store object of a page: state plus subscribers (no other global state).

/** A store holding `initial`; `set(patch)` merges and notifies every subscriber. */
export function createStore(initial) {
  let state = { ...initial };
  const subscribers = new Set();
  return {
    get: () => state,
    set(patch) {
      state = { ...state, ...patch };
      for (const fn of subscribers) fn(state);
    },
    subscribe(fn) {
      subscribers.add(fn);
      return () => subscribers.delete(fn);
    },
  };
}

/** Query parameters and the URL fragment (`#token=...`) as one plain object. */
export function pageParams(location = window.location) {
  const out = {};
  for (const [k, v] of new URLSearchParams(location.search)) out[k] = v;
  for (const [k, v] of new URLSearchParams(location.hash.replace(/^#/, ""))) out[k] = v;
  return out;
}

const TOKEN_KEY = "empathy-rules-token";

/** The bearer token: from the URL fragment (remembered), else the one remembered earlier. */
export function savedToken(params) {
  if (params.token) {
    try { localStorage.setItem(TOKEN_KEY, params.token); } catch { /* private mode */ }
    return params.token;
  }
  try { return localStorage.getItem(TOKEN_KEY) || ""; } catch { return ""; }
}

export function rememberToken(token) {
  try { localStorage.setItem(TOKEN_KEY, token); } catch { /* private mode */ }
}

/** Show a sentence in a status element; kind is "ok", "warn", "error" or "" (polite live region). */
export function say(element, text, kind = "") {
  if (!element) return;
  element.textContent = text;
  element.dataset.kind = kind;
}
