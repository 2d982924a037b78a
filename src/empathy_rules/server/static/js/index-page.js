// The home page: remember this browser's token.
import { pageParams, rememberToken, savedToken, say } from "./store.js";

const token = document.getElementById("token");
token.value = savedToken(pageParams());
document.getElementById("token-form").addEventListener("submit", (e) => {
  e.preventDefault();
  rememberToken(token.value.trim());
  say(document.getElementById("status"), "Token remembered for this browser.", "ok");
});
