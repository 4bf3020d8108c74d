// pfnav viewer: the plan view (drag, plan, field) and the match view (a WebSocket).
"use strict";
const $ = (id) => document.getElementById(id);
const canvas = $("field"), ctx = canvas.getContext("2d");
const state = { scenario: null, method: null, plan: null, field: null, drag: null,
                planBusy: false, planAgain: false, fieldBusy: false, fieldAgain: false,
                pendingSince: null };
// Read by the browser test: each redrawn plan's wait since the first move it answers (ms).
window.pfnav = { latencies: [], plans: 0, state };

function scale() { return canvas.width / state.scenario.field.size[0]; }
function toCanvas(x, y) { const s = scale(); return [x * s, canvas.height - y * s]; }
function toField(px, py) { const s = scale(); return [px / s, (canvas.height - py) / s]; }

async function api(path, body) {
  const r = await fetch(path, body === undefined ? {} :
    { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body) });
  const data = await r.json();
  if (!r.ok) throw new Error(typeof data.detail === "string" ? data.detail : JSON.stringify(data.detail));
  return data;
}

function showError(e) { $("error").textContent = e ? String(e.message || e) : ""; }

async function replan() {
  if (state.planBusy) { state.planAgain = true; return; }
  state.planBusy = true;
  const since = state.pendingSince;
  state.pendingSince = null;
  try {
    state.plan = await api("/api/plan", { scenario: state.scenario, method: state.method });
    window.pfnav.plans += 1;
    showError(null);
    draw();
    if (since !== null) window.pfnav.latencies.push(performance.now() - since);
  } catch (e) { showError(e); }
  state.planBusy = false;
  if (state.planAgain) { state.planAgain = false; replan(); }
}

async function refield() {
  if (state.fieldBusy) { state.fieldAgain = true; return; }
  state.fieldBusy = true;
  try {
    state.field = await api("/api/field", { scenario: state.scenario, nx: 75, ny: 65,
                                            forces: $("forces").checked });
    draw();
  } catch (e) { showError(e); }
  state.fieldBusy = false;
  if (state.fieldAgain) { state.fieldAgain = false; refield(); }
}

// While dragging, the heat map follows at most every 150 ms, so that the path (what the
// eye follows) does not wait behind it; on release it catches up.
let fieldAt = 0;
function changed() {
  if (state.pendingSince === null) state.pendingSince = performance.now();
  replan();
  const now = performance.now();
  if (!state.drag || now - fieldAt > 150) { fieldAt = now; refield(); }
}

function heat(v) {  // 0..1 → a viridis-like ramp
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const t = Math.max(0, Math.min(1, v)) * (stops.length - 1), i = Math.min(stops.length - 2, Math.floor(t)), f = t - i;
  return stops[i].map((c, k) => Math.round(c + f * (stops[i + 1][k] - c)));
}

// Contour lines of the clipped potential: marching squares over the grid, 12 levels.
function drawContours(f, lo, hi) {
  const nx = f.x.length, ny = f.y.length, u = (i, j) => (f.u[j][i] === null ? hi : f.u[j][i]);
  ctx.strokeStyle = "rgba(255,255,255,0.55)"; ctx.lineWidth = 0.8; ctx.beginPath();
  for (let l = 1; l < 12; l++) {
    const level = lo + (hi - lo) * l / 12;
    for (let j = 0; j < ny - 1; j++) for (let i = 0; i < nx - 1; i++) {
      const c = [[i, j], [i + 1, j], [i + 1, j + 1], [i, j + 1]], v = c.map(([a, b]) => u(a, b)), pts = [];
      for (let e = 0; e < 4; e++) {
        const a = v[e], b = v[(e + 1) % 4];
        if ((a < level) !== (b < level)) {
          const t = (level - a) / (b - a), [i0, j0] = c[e], [i1, j1] = c[(e + 1) % 4];
          pts.push(toCanvas(f.x[i0] + t * (f.x[i1] - f.x[i0]), f.y[j0] + t * (f.y[j1] - f.y[j0])));
        }
      }
      for (let q = 0; q + 1 < pts.length; q += 2) { ctx.moveTo(...pts[q]); ctx.lineTo(...pts[q + 1]); }
    }
  }
  ctx.stroke();
}

function draw() {
  const s = state.scenario; if (!s) return;
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const f = state.field;
  if (f) {
    const nx = f.x.length, ny = f.y.length, img = ctx.createImageData(nx, ny);
    let lo = Infinity, hi = -Infinity;
    for (const row of f.u) for (const v of row) if (v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    for (let j = 0; j < ny; j++) for (let i = 0; i < nx; i++) {
      const v = f.u[j][i], c = heat(v === null ? 1 : (v - lo) / ((hi - lo) || 1)), k = 4 * ((ny - 1 - j) * nx + i);
      img.data[k] = c[0]; img.data[k + 1] = c[1]; img.data[k + 2] = c[2]; img.data[k + 3] = 150;
    }
    const off = document.createElement("canvas"); off.width = nx; off.height = ny;
    off.getContext("2d").putImageData(img, 0, 0);
    ctx.imageSmoothingEnabled = true; ctx.drawImage(off, 0, 0, canvas.width, canvas.height);
    drawContours(f, lo, hi);
    if (f.fx) {
      ctx.strokeStyle = "rgba(255,255,255,0.8)"; ctx.lineWidth = 1;
      for (let j = 0; j < ny; j += 3) for (let i = 0; i < nx; i += 3) {
        const [px, py] = toCanvas(f.x[i], f.y[j]);
        ctx.beginPath(); ctx.moveTo(px, py); ctx.lineTo(px + 8 * f.fx[j][i], py - 8 * f.fy[j][i]); ctx.stroke();
      }
    }
  }
  const k = scale(), d0 = s.params.d0;
  for (const o of s.obstacles) {
    const size = o.size || 0.075, [px, py] = toCanvas(o.center[0], o.center[1]);
    ctx.strokeStyle = "rgba(59,74,107,0.6)"; ctx.setLineDash([4, 4]);
    ctx.beginPath(); ctx.arc(px, py, (size / 2 + d0) * k, 0, 2 * Math.PI); ctx.stroke(); ctx.setLineDash([]);
    ctx.fillStyle = "#3b4a6b"; ctx.fillRect(px - size / 2 * k, py - size / 2 * k, size * k, size * k);
  }
  const p = state.plan;
  if (p && p.path.length) {
    ctx.strokeStyle = "#c0392b"; ctx.lineWidth = 2; ctx.beginPath();
    p.path.forEach(([x, y], i) => { const [px, py] = toCanvas(x, y); i ? ctx.lineTo(px, py) : ctx.moveTo(px, py); });
    ctx.stroke();
    if (p.minimum) { const [mx, my] = toCanvas(p.minimum[0], p.minimum[1]);
      ctx.fillStyle = "#8e0000"; ctx.beginPath(); ctx.arc(mx, my, 6, 0, 2 * Math.PI); ctx.fill(); }
  }
  const [bx, by] = toCanvas(s.goal[0], s.goal[1]);
  ctx.fillStyle = "#f08a24"; ctx.beginPath(); ctx.arc(bx, by, 0.0215 * k, 0, 2 * Math.PI); ctx.fill();
  const [sx, sy] = toCanvas(s.start[0], s.start[1]), th = s.start[2] * Math.PI / 180;
  ctx.fillStyle = "#d62728"; ctx.beginPath(); ctx.arc(sx, sy, 7, 0, 2 * Math.PI); ctx.fill();
  ctx.strokeStyle = "#d62728"; ctx.beginPath(); ctx.moveTo(sx, sy); ctx.lineTo(sx + 18 * Math.cos(th), sy - 18 * Math.sin(th)); ctx.stroke();
  if (p) {
    const what = p.outcome.replace("_", " ");
    $("outcome").textContent = `${p.method}: ${what} after ${p.steps} steps; path ${p.length_m.toFixed(3)} m` +
      (p.min_clearance_m === null ? "" : `, min clearance ${p.min_clearance_m.toFixed(3)} m`);
    $("outcome").dataset.outcome = p.outcome;
  }
}

function hit(px, py) {
  const s = state.scenario, k = scale(), near = (x, y, r) => Math.hypot(px - x, py - y) <= r;
  const [bx, by] = toCanvas(s.goal[0], s.goal[1]); if (near(bx, by, 12)) return { kind: "ball" };
  const [sx, sy] = toCanvas(s.start[0], s.start[1]); if (near(sx, sy, 12)) return { kind: "start" };
  for (let i = s.obstacles.length - 1; i >= 0; i--) {
    const o = s.obstacles[i], [ox, oy] = toCanvas(o.center[0], o.center[1]);
    if (near(ox, oy, Math.max(10, (o.size || 0.075) * k * 0.7))) return { kind: "robot", index: i };
  }
  return null;
}

function clampToField(x, y) {
  const [L, W] = state.scenario.field.size;
  return [Math.min(Math.max(x, 0.001), L - 0.001), Math.min(Math.max(y, 0.001), W - 0.001)];
}

canvas.addEventListener("pointerdown", (e) => {
  const h = hit(e.offsetX, e.offsetY); if (!h) return;
  if (h.kind === "robot" && e.shiftKey) { state.scenario.obstacles.splice(h.index, 1); changed(); return; }
  state.drag = h; canvas.setPointerCapture(e.pointerId);
});
canvas.addEventListener("pointermove", (e) => {
  if (!state.drag) return;
  const [x, y] = clampToField(...toField(e.offsetX, e.offsetY)), s = state.scenario, d = state.drag;
  if (d.kind === "ball") s.goal = [x, y];
  else if (d.kind === "start") s.start = [x, y, s.start[2]];
  else s.obstacles[d.index].center = [x, y];
  draw(); changed();
});
canvas.addEventListener("pointerup", () => { if (state.drag) { state.drag = null; refield(); } });
canvas.addEventListener("dblclick", (e) => {
  const [x, y] = clampToField(...toField(e.offsetX, e.offsetY));
  state.scenario.obstacles.push({ center: [x, y], shape: "square", size: 0.075 }); changed();
});

function bindSlider(id) {
  const el = $(id), out = $(id + "-v");
  el.addEventListener("input", () => { state.scenario.params[id] = Number(el.value); out.textContent = el.value; changed(); });
}

function syncSliders() {
  for (const id of ["xi", "eta", "d0", "delta"]) { $(id).value = state.scenario.params[id]; $(id + "-v").textContent = state.scenario.params[id]; }
}

async function loadBuiltin(name) {
  state.scenario = await api(`/api/scenarios/${name}`);
  state.method = state.scenario.method; $("method").value = state.method;
  syncSliders(); changed();
}

async function init() {
  const [methods, names] = await Promise.all([api("/api/methods"), api("/api/scenarios")]);
  for (const m of methods) $("method").add(new Option(m.name, m.name));
  for (const n of names) $("builtin").add(new Option(n, n));
  $("builtin").value = "paper-2";
  $("method").addEventListener("change", () => { state.method = $("method").value; changed(); });
  $("builtin").addEventListener("change", () => loadBuiltin($("builtin").value));
  $("forces").addEventListener("change", refield);
  ["xi", "eta", "d0", "delta"].forEach(bindSlider);
  $("save").addEventListener("click", async () => {
    try {
      const { yaml } = await api("/api/yaml", { scenario: state.scenario });
      const a = document.createElement("a");
      a.href = URL.createObjectURL(new Blob([yaml], { type: "text/yaml" }));
      a.download = `${state.scenario.name || "scenario"}.yaml`; a.click();
    } catch (e) { showError(e); }
  });
  $("load").addEventListener("change", async (e) => {
    const file = e.target.files[0]; if (!file) return;
    try { state.scenario = (await api("/api/load", { text: await file.text() })).scenario;
          state.method = state.scenario.method; $("method").value = state.method; syncSliders(); changed();
    } catch (err) { showError(err); }
  });
  await loadBuiltin("paper-2");
}

// --- the match view ---------------------------------------------------------------------
const pitch = $("pitch"), pctx = pitch.getContext("2d");
const live = { ws: null, playing: false, speed: 1, last: null };
// The layers drawn over a state (intent.js's): f(ctx, state, view) after the field, the
// ball and the robots; a click on the pitch is a "pfnav-pick" event in field coordinates.
window.pfnavLayers = [];
window.pfnavRedraw = () => { if (live.last) drawMatch(live.last); };
pitch.addEventListener("click", (e) => {
  const k = pitch.width / 1.5, r = pitch.getBoundingClientRect();
  const x = (e.clientX - r.left) * pitch.width / r.width / k;
  const y = (pitch.height - (e.clientY - r.top) * pitch.height / r.height) / k;
  pitch.dispatchEvent(new CustomEvent("pfnav-pick", { detail: { x, y, state: live.last } }));
});

function drawMatch(m) {
  const k = pitch.width / 1.5, H = pitch.height;
  pctx.clearRect(0, 0, pitch.width, H);
  pctx.strokeStyle = "#5b7b52"; pctx.beginPath(); pctx.moveTo(pitch.width / 2, 0); pctx.lineTo(pitch.width / 2, H); pctx.stroke();
  m.robots.forEach(([x, y, th], i) => {
    pctx.save(); pctx.translate(x * k, H - y * k); pctx.rotate(-th);
    pctx.fillStyle = i < 3 ? "#1f5fd1" : "#e8c21a"; pctx.fillRect(-0.0375 * k, -0.0375 * k, 0.075 * k, 0.075 * k);
    pctx.fillStyle = "#000"; pctx.fillRect(0.03 * k, -0.0375 * k, 0.0075 * k, 0.075 * k); pctx.restore();
  });
  pctx.fillStyle = "#f08a24"; pctx.beginPath(); pctx.arc(m.ball[0] * k, H - m.ball[1] * k, 0.0215 * k, 0, 2 * Math.PI); pctx.fill();
  const view = { toCanvas: (x, y) => [x * k, H - y * k], scale: k, canvas: pitch };
  for (const f of window.pfnavLayers) f(pctx, m, view);
  $("score").textContent = `blue ${m.score[0]} : ${m.score[1]} yellow`;
  $("clock").textContent = `${m.t.toFixed(1)} s` + (m.over ? " (full time)" : "");
  const names = ["goalkeeper", "defender", "attacker"];
  $("roles").textContent = m.roles ? "blue: " + m.roles.map((r, i) => `${i} ${names[r]}`).join(", ") : "";
}

function startMatch() {
  if (live.ws) { live.playing = true; return; }
  const q = new URLSearchParams({ seed: $("seed").value, blue: $("blue").value, yellow: $("yellow").value });
  if ($("seconds")) q.set("seconds", $("seconds").value);
  live.ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws/match?${q}`);
  live.ws.onmessage = (e) => {
    const m = JSON.parse(e.data);
    if (m.error) { $("score").textContent = m.error; live.ws = null; return; }
    drawMatch(m); live.last = m;
    if (m.over) { live.playing = false; live.ws.close(); live.ws = null; return; }
    if (live.playing) requestAnimationFrame(() => live.ws && live.ws.send(JSON.stringify({ ticks: live.speed })));
  };
  live.ws.onopen = () => { live.playing = true; live.ws.send(JSON.stringify({ ticks: live.speed })); };
}

$("play").addEventListener("click", () => { const was = live.playing; startMatch();
  if (!was && live.ws && live.ws.readyState === 1) live.ws.send(JSON.stringify({ ticks: live.speed })); });
$("pause").addEventListener("click", () => { live.playing = false; });
$("speed1").addEventListener("click", () => { live.speed = 1; });
$("speed4").addEventListener("click", () => { live.speed = 4; });

// --- the run view: a simulated run of the plan view's scene, played back -----------------
const road = $("road"), rctx = road.getContext("2d");
const run = { data: null, i: 0, playing: false, speed: 1 };

function drawRun() {
  const d = run.data; if (!d) return;
  const size = state.scenario.field.size, k = road.width / size[0], H = road.height;
  const tick = d.per_tick[Math.min(run.i, d.per_tick.length - 1)];
  rctx.clearRect(0, 0, road.width, H);
  rctx.strokeStyle = "#c0392b"; rctx.lineWidth = 2; rctx.beginPath();
  d.per_tick.slice(0, run.i + 1).forEach((t, j) => { const x = t.robot[0] * k, y = H - t.robot[1] * k; j ? rctx.lineTo(x, y) : rctx.moveTo(x, y); });
  rctx.stroke();
  rctx.fillStyle = "#3b4a6b";
  for (const [x, y] of tick.obstacles) rctx.fillRect(x * k - 0.0375 * k, H - y * k - 0.0375 * k, 0.075 * k, 0.075 * k);
  rctx.fillStyle = "#f08a24"; rctx.beginPath(); rctx.arc(tick.ball[0] * k, H - tick.ball[1] * k, 0.0215 * k, 0, 2 * Math.PI); rctx.fill();
  const [x, y, deg] = tick.robot;
  rctx.save(); rctx.translate(x * k, H - y * k); rctx.rotate(-deg * Math.PI / 180);
  rctx.fillStyle = "#1f6fb2"; rctx.fillRect(-0.0375 * k, -0.0375 * k, 0.075 * k, 0.075 * k);
  rctx.fillStyle = "#000"; rctx.fillRect(0.03 * k, -0.0375 * k, 0.0075 * k, 0.075 * k); rctx.restore();
  $("run-clock").textContent = `${tick.t.toFixed(2)} s`;
  if (run.i >= d.per_tick.length - 1) $("run-outcome").textContent = `${d.outcome.replace("_", " ")} in ${d.time_s.toFixed(2)} s`;
}

function stepRun() {
  if (!run.playing || !run.data) return;
  run.i = Math.min(run.i + run.speed, run.data.per_tick.length - 1);
  drawRun();
  if (run.i >= run.data.per_tick.length - 1) { run.playing = false; return; }
  requestAnimationFrame(stepRun);
}

$("simulate").addEventListener("click", async () => {
  try {
    run.data = await api("/api/simulate", { scenario: state.scenario });
    run.i = 0; $("run-outcome").textContent = ""; run.playing = true; requestAnimationFrame(stepRun);
  } catch (e) { $("run-outcome").textContent = String(e.message || e); }
});
$("run-play").addEventListener("click", () => { if (!run.playing) { run.playing = true; requestAnimationFrame(stepRun); } });
$("run-pause").addEventListener("click", () => { run.playing = false; });
$("run-speed1").addEventListener("click", () => { run.speed = 1; });
$("run-speed4").addEventListener("click", () => { run.speed = 4; });

const VIEWS = [["tab-plan", "plan-view"], ["tab-run", "run-view"], ["tab-match", "match-view"]];
for (const [tab, view] of VIEWS) {
  $(tab).addEventListener("click", () => {
    document.querySelectorAll(".tab").forEach((t) => t.classList.toggle("active", t.id === tab));
    for (const [, v] of VIEWS) $(v).hidden = v !== view;
  });
}

init().catch(showError);
