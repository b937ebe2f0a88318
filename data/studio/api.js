// Calls to the studio's server. Same-origin fetches: the token (when the server asked for one)
// travels in the cookie the page's address set. Errors come back as {"error": ...}.
export class ApiError extends Error {
  constructor(status, message) { super(message); this.status = status; }
}

// One request at a time, the newest waiting and the ones between dropped (what a slider's drag
// needs): submit(value) queues it, run(value) does the work, idle() says nothing waits or runs.
export class Latest {
  constructor(run) { this.run = run; this.pending = null; this.inFlight = false; }
  submit(value) {
    this.pending = value;
    this.pump();
  }
  idle() { return !this.inFlight && this.pending === null; }
  async pump() {
    if (this.inFlight || this.pending === null) return;
    const value = this.pending;
    this.pending = null;
    this.inFlight = true;
    try {
      await this.run(value);
    } finally {
      this.inFlight = false;
    }
    this.pump();
  }
}

async function check(response) {
  if (response.ok) return response;
  let message = response.statusText;
  try { message = (await response.json()).error || message; } catch (e) { /* not JSON */ }
  throw new ApiError(response.status, message);
}

export async function getJson(path) {
  return (await check(await fetch(path))).json();
}
export async function getBinary(path) {
  return (await check(await fetch(path))).arrayBuffer();
}
export async function postJson(path, body) {
  const response = await check(await fetch(path, {
    method: 'POST', headers: {'Content-Type': 'application/json'}, body: JSON.stringify(body)}));
  return response.json();
}
// A pose: the JSON expression or the Float32 values of every parameter; returns the posed
// positions and the server's deform time (ms).
export async function deform(body) {
  const binary = body instanceof Float32Array;
  const response = await check(await fetch('/api/deform', {
    method: 'POST',
    headers: {'Content-Type': binary ? 'application/octet-stream' : 'application/json'},
    body: binary ? body : JSON.stringify(body)}));
  return {positions: new Float32Array(await response.arrayBuffer()),
          ms: parseFloat(response.headers.get('X-Facies-Deform-Ms'))};
}

let timer = null;
export function say(text, isError = false) {
  const box = document.getElementById('message');
  box.textContent = text;
  box.className = 'show' + (isError ? ' error' : '');
  clearTimeout(timer);
  timer = setTimeout(() => { box.className = ''; }, isError ? 8000 : 3500);
}
export function reportError(error) {
  say(error.status ? `${error.status}: ${error.message}` : String(error.message || error), true);
}
