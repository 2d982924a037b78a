// HTTP calls to the robot server (`/v1/...`), with the bearer token and the server's error sentences.

export class ApiError extends Error {
  constructor(code, message, status) {
    super(message);
    this.code = code;
    this.status = status;
  }
}

/** fetch() a JSON endpoint; throws ApiError with the server's code and sentence on 4xx/5xx. */
export async function api(path, { token, method = "GET", body, raw = false } = {}) {
  const headers = {};
  if (token) headers.Authorization = `Bearer ${token}`;
  if (body !== undefined && typeof body !== "string") headers["Content-Type"] = "application/json";
  let response;
  try {
    response = await fetch(path, {
      method,
      headers,
      body: body === undefined ? undefined : typeof body === "string" ? body : JSON.stringify(body),
    });
  } catch (err) {
    throw new ApiError("network", `the server cannot be reached (${err.message})`, 0);
  }
  if (!response.ok) {
    let code = `http-${response.status}`;
    let message = response.statusText || "request failed";
    try {
      const data = await response.json();
      if (data && data.error) ({ code, message } = data.error);
    } catch { /* not JSON */ }
    throw new ApiError(code, message, response.status);
  }
  if (raw) return response;
  const type = response.headers.get("content-type") || "";
  return type.includes("json") && !type.includes("ndjson") ? response.json() : response.text();
}
