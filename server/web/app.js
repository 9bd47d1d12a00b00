// The sphd dashboard: plain JavaScript, no library. One page application over the daemon's
// JSON API (/api/...) and its WebSocket (/ws, JSON-RPC 2.0 with one message per frame, the
// same methods and seq-numbered event stream as the TCP protocol, protocol/README.md).
// The token is kept in localStorage; it arrives typed into the login form or in the URL
// fragment (#token=...), which never leaves the browser, and is sent in the Authorization
// header (API) or as the WebSocket subprotocol "bearer.TOKEN".
"use strict";

const TOKEN_KEY = "sph.token";
const FINAL = new Set(["succeeded", "failed", "cancelled"]);
let token = localStorage.getItem(TOKEN_KEY);
let page = null;  // the current page's {stop()}

// ---------- small helpers ----------

function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === null || v === undefined || v === false) continue;
    if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children.flat()) {
    if (c !== null && c !== undefined) e.append(c instanceof Node ? c : document.createTextNode(c));
  }
  return e;
}

function num(x, digits = 4) {
  if (x === null || x === undefined || Number.isNaN(x)) return "–";
  if (typeof x !== "number") return String(x);
  if (Number.isInteger(x)) return String(x);
  const a = Math.abs(x);
  if (a !== 0 && (a < 1e-3 || a >= 1e6)) return x.toExponential(digits - 1);
  return x.toPrecision(digits).replace(/(\.\d*?)0+$/, "$1").replace(/\.$/, "");
}

function duration(s) {
  if (s === null || s === undefined || s < 0) return "–";
  if (s < 60) return `${s.toFixed(0)} s`;
  if (s < 3600) return `${Math.floor(s / 60)} min ${Math.round(s % 60)} s`;
  return `${Math.floor(s / 3600)} h ${Math.round((s % 3600) / 60)} min`;
}

class ApiError extends Error {
  constructor(status, error) {
    super(error && error.message ? error.message : `HTTP ${status}`);
    this.status = status;
    this.code = error ? error.code : null;
    this.data = error ? error.data : null;
  }
}

async function api(method, path, body) {
  const headers = { Authorization: "Bearer " + token };
  if (body !== undefined) headers["Content-Type"] = "application/json";
  const r = await fetch(path, {
    method, headers, body: body === undefined ? undefined : JSON.stringify(body), cache: "no-store",
  });
  if (r.status === 401) {
    showLogin("The daemon refused this token.");
    throw new ApiError(401, { code: 1001, message: "unauthorized" });
  }
  const type = r.headers.get("Content-Type") || "";
  if (!type.startsWith("application/json")) {
    if (!r.ok) throw new ApiError(r.status, null);
    return r;
  }
  const data = await r.json();
  if (!r.ok) throw new ApiError(r.status, data.error);
  return data;
}

function setConnection(text, ok) {
  const c = document.getElementById("conn");
  c.textContent = text;
  c.className = "conn " + (ok ? "ok" : "down");
}

// ---------- the WebSocket: JSON-RPC with reconnects ----------

// Calls onOpen() after every (re)connection; there the page subscribes again from its last seq.
class Live {
  constructor(onOpen, onEvent) {
    this.onOpen = onOpen;
    this.onEvent = onEvent;
    this.pending = new Map();
    this.nextId = 1;
    this.delay = 250;
    this.stopped = false;
    this.connect();
  }

  connect() {
    if (this.stopped) return;
    const url = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws";
    const ws = new WebSocket(url, ["sph.jsonrpc", "bearer." + token]);
    this.ws = ws;
    ws.onopen = () => {
      this.delay = 250;
      setConnection("live", true);
      this.onOpen();
    };
    ws.onmessage = (m) => {
      let msg;
      try { msg = JSON.parse(m.data); } catch (e) { return; }
      if (msg.method === "job.event") { this.onEvent(msg.params); return; }
      const p = this.pending.get(msg.id);
      if (!p) return;
      this.pending.delete(msg.id);
      if (msg.error) p.reject(new ApiError(0, msg.error)); else p.resolve(msg.result);
    };
    ws.onclose = () => {
      for (const p of this.pending.values()) p.reject(new ApiError(0, { message: "connection lost" }));
      this.pending.clear();
      if (this.stopped) return;
      setConnection("reconnecting…", false);
      // A refused upgrade looks like any lost connection: ask the API whether the token is good.
      api("GET", "/api/server").then(() => {}, () => {});
      setTimeout(() => this.connect(), this.delay);
      this.delay = Math.min(this.delay * 2, 4000);
    };
  }

  call(method, params) {
    return new Promise((resolve, reject) => {
      if (!this.ws || this.ws.readyState !== WebSocket.OPEN) {
        reject(new ApiError(0, { message: "not connected" }));
        return;
      }
      const id = this.nextId++;
      this.pending.set(id, { resolve, reject });
      this.ws.send(JSON.stringify({ jsonrpc: "2.0", id, method, params }));
    });
  }

  stop() {
    this.stopped = true;
    if (this.ws) this.ws.close();
  }
}

// ---------- login ----------

function showLogin(message) {
  if (page) { page.stop(); page = null; }
  document.getElementById("main").replaceChildren();
  document.getElementById("login").hidden = false;
  document.getElementById("logout").hidden = true;
  document.getElementById("login-error").textContent = message || "";
  document.getElementById("token").focus();
}

async function login(candidate) {
  token = candidate.trim();
  try {
    await api("GET", "/api/server");
  } catch (e) {
    if (e.status !== 401) showLogin("Cannot reach the daemon: " + e.message);
    return false;
  }
  localStorage.setItem(TOKEN_KEY, token);
  document.getElementById("login").hidden = true;
  document.getElementById("logout").hidden = false;
  route();
  return true;
}

// ---------- the job list ----------

function progressBar(job) {
  const p = job.progress;
  const frac = FINAL.has(job.state) && job.state === "succeeded" ? 1
    : p && p.end_time > 0 ? Math.min(1, p.t / p.end_time) : 0;
  const bar = el("progress", { max: "1", value: String(frac) });
  return el("span", { class: "progress" }, bar, ` ${(100 * frac).toFixed(0)} %`);
}

function jobsPage(main) {
  const body = el("tbody");
  const empty = el("p", { class: "hint", hidden: true }, "No jobs yet. ",
    el("a", { href: "/submit" }, "Submit one."));
  main.append(el("h1", {}, "Jobs"),
    el("div", { class: "scroll" },
      el("table", { class: "jobs", "data-testid": "jobs" },
        el("thead", {}, el("tr", {},
          ["Job", "Name", "State", "Progress", "t", "ETA", "Particles", "Priority", "Submitted"]
            .map((h, i) => el("th", { class: i >= 6 ? "wide" : null }, h)))),
        body)),
    empty);
  let timer = null, stopped = false;
  async function refresh() {
    try {
      const { jobs } = await api("GET", "/api/jobs");
      setConnection("live", true);
      empty.hidden = jobs.length > 0;
      body.replaceChildren(...jobs.slice().reverse().map((j) => el("tr",
        { "data-testid": "job-row", "data-job": j.job_id, class: "state-" + j.state },
        el("td", {}, el("a", { href: "/jobs/" + j.job_id }, j.job_id)),
        el("td", {}, j.name),
        el("td", {}, el("span", { class: "badge " + j.state, "data-testid": "state" }, j.state)),
        el("td", {}, progressBar(j)),
        el("td", {}, j.progress ? num(j.progress.t) : "–"),
        el("td", {}, j.state === "running" && j.progress ? duration(j.progress.eta_s) : "–"),
        el("td", { class: "wide" }, j.particles === null ? "–" : String(j.particles)),
        el("td", { class: "wide" }, String(j.priority)),
        el("td", { class: "wide" }, (j.created_at || "").replace("T", " ").replace(/\.\d+Z$/, "Z")))));
    } catch (e) {
      if (e.status !== 401) setConnection("daemon unreachable", false);
      if (e.status === 401) return;
    }
    if (!stopped) timer = setTimeout(refresh, 1000);
  }
  refresh();
  return { stop() { stopped = true; clearTimeout(timer); } };
}

// ---------- the job page ----------

class Plot {
  constructor(canvas) {
    this.canvas = canvas;
    this.points = [];
    this.queued = false;
    new ResizeObserver(() => this.draw()).observe(canvas);
  }
  add(p) { this.points.push(p); this.request(); }
  request() {
    if (this.queued) return;
    this.queued = true;
    requestAnimationFrame(() => { this.queued = false; this.draw(); });
  }
  draw() {
    const c = this.canvas, dpr = window.devicePixelRatio || 1;
    const w = c.clientWidth, h = c.clientHeight;
    if (w === 0 || h === 0) return;
    c.width = Math.round(w * dpr);
    c.height = Math.round(h * dpr);
    const g = c.getContext("2d");
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    g.font = "12px system-ui, sans-serif";
    const pts = this.points;
    const left = 58, right = 10, gap = 26, top = 8, bottom = 22;
    const ph = (h - top - bottom - gap) / 2;
    const t0 = pts.length ? pts[0].t : 0, t1 = pts.length ? pts[pts.length - 1].t : 1;
    const tx = (t) => left + (w - left - right) * (t1 > t0 ? (t - t0) / (t1 - t0) : 0.5);
    const panels = [["cd", "C_D", "#1f6feb", top], ["cl", "C_L", "#d9480f", top + ph + gap]];
    for (const [key, label, color, y0] of panels) {
      const vals = pts.map((p) => p[key]).filter((v) => typeof v === "number");
      let lo = Math.min(...vals), hi = Math.max(...vals);
      if (!vals.length) { lo = -1; hi = 1; }
      if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
      const pad = 0.05 * (hi - lo);
      lo -= pad; hi += pad;
      const ty = (v) => y0 + ph * (1 - (v - lo) / (hi - lo));
      g.strokeStyle = "#ccc";
      g.lineWidth = 1;
      g.strokeRect(left, y0, w - left - right, ph);
      g.fillStyle = "#555";
      g.textAlign = "right";
      g.textBaseline = "middle";
      for (const v of [lo + pad, (lo + hi) / 2, hi - pad]) {
        // Round-off around zero ("5.6e-17") reads as 0.
        g.fillText(num(Math.abs(v) < 1e-9 * (hi - lo) ? 0 : v, 3), left - 4, ty(v));
      }
      g.textAlign = "left";
      g.textBaseline = "top";
      g.fillStyle = color;
      g.fillText(label, left + 6, y0 + 4);
      g.strokeStyle = color;
      g.lineWidth = 1.5;
      g.beginPath();
      let started = false;
      for (const p of pts) {
        if (typeof p[key] !== "number") continue;
        if (started) g.lineTo(tx(p.t), ty(p[key])); else g.moveTo(tx(p.t), ty(p[key]));
        started = true;
      }
      g.stroke();
    }
    g.fillStyle = "#555";
    g.textAlign = "center";
    g.textBaseline = "top";
    g.fillText(`t = ${num(t0)}`, left + 30, h - bottom + 6);
    g.fillText(`t = ${num(t1)}`, w - right - 30, h - bottom + 6);
  }
}

function keyValues(obj) {
  if (!obj || typeof obj !== "object") return [el("tr", {}, el("td", { class: "hint" }, "none"))];
  return Object.entries(obj).map(([k, v]) => el("tr", {}, el("th", {}, k),
    el("td", { "data-key": k }, typeof v === "object" ? JSON.stringify(v) : num(v, 6))));
}

function jobPage(main, jobId) {
  const stream = { lastSeq: 0, seqs: [], points: [] };  // window.sphStream, for tests
  window.sphStream = stream;
  const title = el("h1", {}, jobId);
  const state = el("span", { class: "badge", "data-testid": "job-state" }, "…");
  const info = el("p", { class: "info", "data-testid": "job-info" });
  const cancel = el("button", { type: "button", "data-testid": "cancel", hidden: true }, "Cancel");
  const del = el("button", { type: "button", "data-testid": "delete", hidden: true }, "Delete");
  const message = el("p", { class: "error", "data-testid": "job-error" });
  const vt = el("span", { "data-testid": "t" }, "–");
  const vcd = el("span", { "data-testid": "cd" }, "–");
  const vcl = el("span", { "data-testid": "cl" }, "–");
  const bodyName = el("span", { class: "hint" });
  const canvas = el("canvas", { class: "plot", "data-testid": "plot" });
  const diag = el("tbody"), probes = el("tbody"), errors = el("tbody");
  const snaps = el("ul", { class: "snapshots", "data-testid": "snapshots" });
  const seqView = el("span", { "data-testid": "seq" }, "0");
  main.append(
    el("div", { class: "title" }, title, state, cancel, del),
    info, message,
    el("div", { class: "latest" },
      el("div", {}, el("span", { class: "label" }, "t"), vt),
      el("div", {}, el("span", { class: "label" }, "C_D"), vcd),
      el("div", {}, el("span", { class: "label" }, "C_L"), vcl),
      el("div", {}, el("span", { class: "label" }, "seq"), seqView)),
    el("p", {}, bodyName),
    canvas,
    el("div", { class: "panels" },
      el("section", {}, el("h2", {}, "Diagnostics"), el("table", { class: "kv", "data-testid": "diagnostics" }, diag)),
      el("section", {}, el("h2", {}, "Probes"), el("table", { class: "kv", "data-testid": "probes" }, probes)),
      el("section", {}, el("h2", {}, "Errors against the exact solution"), el("table", { class: "kv" }, errors)),
      el("section", {}, el("h2", {}, "Snapshots"), snaps)));
  const plot = new Plot(canvas);
  let job = null;

  function showJob(j) {
    job = j;
    title.textContent = `${j.job_id} · ${j.name}`;
    state.textContent = j.state;
    state.className = "badge " + j.state;
    const p = j.progress;
    info.textContent = [
      p ? `t ${num(p.t)} of ${num(p.end_time)}, step ${p.step}` : "not started",
      p && j.state === "running" ? `ETA ${duration(p.eta_s)}` : null,
      `priority ${j.priority}`,
      j.resumes ? `resumed ${j.resumes}×` : null,
      j.cancel_requested && !FINAL.has(j.state) ? "cancel requested" : null,
    ].filter(Boolean).join(" · ");
    message.textContent = j.error || "";
    cancel.hidden = FINAL.has(j.state);
    del.hidden = !FINAL.has(j.state);
  }
  async function refreshJob() {
    try { showJob(await api("GET", `/api/jobs/${jobId}`)); } catch (e) {
      if (e.status === 404 || e.status === 410) message.textContent = e.message;
    }
  }
  async function refreshSnapshots() {
    try {
      const { snapshots } = await api("GET", `/api/jobs/${jobId}/snapshots`);
      snaps.replaceChildren(...snapshots.map((s) => el("li", {},
        el("a", { href: `/api/jobs/${jobId}/snapshots/${s.index}`, "data-index": String(s.index),
          onclick: (ev) => { ev.preventDefault(); download(s); } },
          `${String(s.index).padStart(6, "0")}.h5`),
        ` t = ${num(s.t)}, ${(s.bytes / 1024).toFixed(0)} KiB`)));
      if (!snapshots.length) snaps.replaceChildren(el("li", { class: "hint" }, "none yet"));
    } catch (e) { /* shown by the connection state */ }
  }
  // The API wants the token in a header, which a plain link cannot send: fetch, then save.
  async function download(s) {
    const r = await api("GET", `/api/jobs/${jobId}/snapshots/${s.index}`);
    const blob = await r.blob();
    const a = el("a", { href: URL.createObjectURL(blob),
      download: `${jobId}-${String(s.index).padStart(6, "0")}.h5` });
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 10000);
  }

  function onEvent(e) {
    if (e.job_id !== jobId || e.seq <= stream.lastSeq) return;  // a duplicate: never drawn twice
    if (e.seq !== stream.lastSeq + 1) {
      // Cannot happen with the server's ordering; start the stream over from what we have.
      live.call("job.subscribe", { job_id: jobId, after_seq: stream.lastSeq }).catch(() => {});
      return;
    }
    stream.lastSeq = e.seq;
    stream.seqs.push(e.seq);
    seqView.textContent = String(e.seq);
    if (e.kind === "sample") {
      const b = (e.bodies || [])[0];
      const point = { t: e.t, cd: b ? b.cd : null, cl: b ? b.cl : null };
      stream.points.push(point);
      plot.add(point);
      vt.textContent = num(e.t, 6);
      if (b) {
        vcd.textContent = num(b.cd, 6);
        vcl.textContent = num(b.cl, 6);
        bodyName.textContent = `body: ${b.body}` + (e.bodies.length > 1 ? ` (of ${e.bodies.length})` : "");
      } else {
        bodyName.textContent = "This case has no bodies: no C_D or C_L.";
      }
      diag.replaceChildren(...keyValues(e.diagnostics));
      probes.replaceChildren(...keyValues(e.probes));
      errors.replaceChildren(...keyValues(e.errors));
    } else if (e.kind === "progress") {
      if (job && job.state === "running") {
        job.progress = { t: e.t, end_time: e.end_time, step: e.step, dt: e.dt, wall_s: e.wall_s, eta_s: e.eta_s };
        showJob(job);
      }
    } else if (e.kind === "state") {
      refreshJob();
    } else if (e.kind === "snapshot") {
      refreshSnapshots();
    }
  }
  const live = new Live(() => {
    refreshJob();
    refreshSnapshots();
    live.call("job.subscribe", { job_id: jobId, after_seq: stream.lastSeq })
      .catch((e) => { message.textContent = e.message; });
  }, onEvent);
  cancel.addEventListener("click", async () => {
    try { await api("POST", `/api/jobs/${jobId}/cancel`); refreshJob(); } catch (e) { message.textContent = e.message; }
  });
  del.addEventListener("click", async () => {
    if (!confirm(`Delete ${jobId} with its files?`)) return;
    try { await api("DELETE", `/api/jobs/${jobId}`); go("/"); } catch (e) { message.textContent = e.message; }
  });
  return { stop() { live.stop(); } };
}

// ---------- submit ----------

function submitPage(main) {
  const text = el("textarea", { rows: "18", spellcheck: "false", "data-testid": "case-text",
    placeholder: '{"name": "taylor_green", "dx": 0.05, "end_time": 0.3, ...}' });
  const file = el("input", { type: "file", accept: ".json,application/json", "data-testid": "case-file" });
  const priority = el("input", { type: "number", value: "0", step: "1", "data-testid": "priority" });
  const key = el("input", { type: "text", "data-testid": "idempotency-key" });
  const error = el("p", { class: "error", "data-testid": "submit-error" });
  const path = el("code", { "data-testid": "error-path" });
  const pathLine = el("p", { class: "hint", hidden: true }, "In the case at JSON Pointer ", path);
  const button = el("button", { type: "submit", "data-testid": "submit" }, "Submit");
  file.addEventListener("change", async () => {
    if (file.files.length) text.value = await file.files[0].text();
  });
  const form = el("form", { class: "submit" },
    el("label", {}, "Case JSON (paste, or choose a file) ", file), text,
    el("div", { class: "row" },
      el("label", {}, "Priority ", priority),
      el("label", {}, "Idempotency key ", key), button),
    error, pathLine);
  form.addEventListener("submit", async (ev) => {
    ev.preventDefault();
    error.textContent = "";
    path.textContent = "";
    pathLine.hidden = true;
    let c;
    try { c = JSON.parse(text.value); } catch (e) {
      error.textContent = `the case is not JSON: ${e.message}`;
      return;
    }
    if (c === null || typeof c !== "object" || Array.isArray(c)) {
      error.textContent = "a case is a JSON object";
      return;
    }
    const params = { case: c, priority: Number(priority.value || 0) };
    if (key.value) params.idempotency_key = key.value;
    try {
      const r = await api("POST", "/api/jobs", params);
      go("/jobs/" + r.job_id);
    } catch (e) {
      error.textContent = e.message;
      if (e.data && e.data.path !== undefined) {
        path.textContent = e.data.path;
        pathLine.hidden = false;
      }
    }
  });
  main.append(el("h1", {}, "Submit a case"), form);
  return { stop() {} };
}

// ---------- routing ----------

function go(path) {
  history.pushState(null, "", path);
  route();
}

function route() {
  if (page) { page.stop(); page = null; }
  const main = document.getElementById("main");
  main.replaceChildren();
  const path = location.pathname;
  const m = path.match(/^\/jobs\/([^/]+)$/);
  if (m) page = jobPage(main, decodeURIComponent(m[1]));
  else if (path === "/submit") page = submitPage(main);
  else page = jobsPage(main);
}

document.addEventListener("click", (ev) => {
  const a = ev.target.closest("a");
  if (!a || a.target || a.hasAttribute("download") || ev.ctrlKey || ev.metaKey || ev.shiftKey) return;
  const url = new URL(a.href, location.href);
  if (url.origin !== location.origin || url.pathname.startsWith("/api/")) return;
  ev.preventDefault();
  go(url.pathname);
});
window.addEventListener("popstate", route);
document.getElementById("login-form").addEventListener("submit", (ev) => {
  ev.preventDefault();
  login(document.getElementById("token").value);
});
document.getElementById("logout").addEventListener("click", () => {
  localStorage.removeItem(TOKEN_KEY);
  token = null;
  showLogin("");
});

// A token in the fragment (#token=...) is taken, then removed from the address bar.
const fragment = location.hash.match(/[#&]token=([^&]+)/);
if (fragment) {
  history.replaceState(null, "", location.pathname);
  login(decodeURIComponent(fragment[1]));
} else if (token) {
  login(token);
} else {
  showLogin("");
}
