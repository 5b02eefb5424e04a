// The studio's JSON API. Every failure becomes an Error whose message is the server's sentence.
export class ApiError extends Error {
  constructor(message, status, body) {
    super(message);
    this.status = status;
    this.body = body;
  }
}

export async function api(path, body, { method, text = false, contentType } = {}) {
  const init = { method: method ?? (body === undefined ? 'GET' : 'POST'), headers: {} };
  if (body !== undefined) {
    if (typeof body === 'string') {
      init.body = body;
      init.headers['Content-Type'] = contentType ?? 'text/yaml';
    } else {
      init.body = JSON.stringify(body);
      init.headers['Content-Type'] = 'application/json';
    }
  }
  let response;
  try {
    response = await fetch(path, init);
  } catch (e) {
    throw new ApiError(`the server does not answer (${path}): ${e.message}`, 0, null);
  }
  const raw = await response.text();
  if (!response.ok) {
    let parsed = null;
    try { parsed = JSON.parse(raw); } catch { /* not JSON */ }
    const message = parsed?.error ?? `${path}: HTTP ${response.status}`;
    throw new ApiError(message, response.status, parsed);
  }
  if (text) return raw;
  try {
    return JSON.parse(raw);
  } catch {
    throw new ApiError(`${path}: the answer is not JSON`, response.status, null);
  }
}
