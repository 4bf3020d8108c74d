// pfnav viewer: the plan view (drag, plan, field), the run view and the match view (a
// WebSocket, or a record replayed), each on the league's field as the server gives it.
"use strict";
const $ = (id) => document.getElementById(id);
const canvas = $("field"), ctx = canvas.getContext("2d");
const state = { scenario: null, method: null, plan: null, field: null, drag: null,
                planBusy: false, planAgain: false, fieldBusy: false, fieldAgain: false,
                pendingSince: null };
// Read by the browser test: each redrawn plan's wait since the first move it answers (ms).
window.pfnav = { latencies: [], plans: 0, state };

// --- the league's field, drawn in every view --------------------------------------------
// PITCH is GET /api/pitch: the field's numbers from soccer/field (the physics' walls), never
// a copy here. A view maps the field's frame (m, origin at a corner) to a canvas, at one
// scale; on the league's field it leaves room for the goals' pockets behind the lines.
let PITCH = null;
const COLORS = { outside: "#c4cfbf", field: "#e9f2e4", line: "#5b7b52", wall: "#1e2a1c",
                 blue: "#1f5fd1", yellow: "#e8c21a", ball: "#f08a24",
                 goal: { blue: "#b3c8f3", yellow: "#f3e19a", none: "#d5dad1" },
                 label: { blue: "#173f8f", yellow: "#6f5a00" } };
window.pfnav.colors = COLORS;
const MARGIN_M = 0.03;  // around the walls (m)

function isLeague(size) {
  return PITCH !== null && Math.abs(size[0] - PITCH.length) < 1e-9 && Math.abs(size[1] - PITCH.width) < 1e-9;
}

function makeView(cv, size) {
  const league = isLeague(size), mx = league ? PITCH.goal_depth + MARGIN_M : 0, my = league ? MARGIN_M : 0;
  const spanX = size[0] + 2 * mx, spanY = size[1] + 2 * my;
  const k = Math.min(cv.width / spanX, cv.height / spanY);
  const ox = (cv.width - spanX * k) / 2 + mx * k, oy = (cv.height + spanY * k) / 2 - my * k;
  return { canvas: cv, scale: k, league, size,
           toCanvas: (x, y) => [ox + x * k, oy - y * k],
           toField: (px, py) => [(px - ox) / k, (oy - py) / k] };
}

function polygon(c, v, pts) {
  c.beginPath();
  pts.forEach(([x, y], i) => { const [px, py] = v.toCanvas(x, y); i ? c.lineTo(px, py) : c.moveTo(px, py); });
  c.closePath();
}

function box(c, v, [[x0, y0], [x1, y1]]) {
  const [px, py] = v.toCanvas(x0, y1);
  return [px, py, (x1 - x0) * v.scale, (y1 - y0) * v.scale];
}

// The ground: outside the walls, the field inside them, the goals tinted by the team that
// defends each (ends = [the left goal's team, the right's], or null: no teams).
function drawGround(c, v, ends) {
  c.fillStyle = COLORS.outside; c.fillRect(0, 0, v.canvas.width, v.canvas.height);
  c.fillStyle = COLORS.field;
  if (!v.league) { c.fillRect(...box(c, v, [[0, 0], v.size])); return; }
  polygon(c, v, PITCH.outline); c.fill();
  PITCH.goals.forEach((g, side) => { c.fillStyle = COLORS.goal[ends ? ends[side] : "none"]; c.fillRect(...box(c, v, g)); });
}

// The lines over the ground (and over a heat map): the centre line and circle, the goal
// areas, the free-ball and penalty marks, the walls, the ends' names in their goals.
function drawLines(c, v, ends) {
  c.save();
  if (!v.league) { c.strokeStyle = COLORS.wall; c.lineWidth = 2; c.strokeRect(...box(c, v, [[0, 0], v.size])); c.restore(); return; }
  const k = v.scale, [cx, cy] = PITCH.centre;
  c.strokeStyle = COLORS.line; c.lineWidth = 2; c.beginPath();
  c.moveTo(...v.toCanvas(cx, 0)); c.lineTo(...v.toCanvas(cx, PITCH.width));
  const [pcx, pcy] = v.toCanvas(cx, cy);
  c.moveTo(pcx + PITCH.centre_radius * k, pcy); c.arc(pcx, pcy, PITCH.centre_radius * k, 0, 2 * Math.PI);
  for (const [[x0, y0], [x1, y1]] of PITCH.areas) {  // three sides: the fourth is the goal line
    const line = x0 === 0 ? [[0, y0], [x1, y0], [x1, y1], [0, y1]] : [[x1, y0], [x0, y0], [x0, y1], [x1, y1]];
    line.forEach(([x, y], i) => (i ? c.lineTo(...v.toCanvas(x, y)) : c.moveTo(...v.toCanvas(x, y))));
  }
  const arm = 0.015 * k;
  for (const [x, y] of PITCH.free_ball_marks) {
    const [px, py] = v.toCanvas(x, y);
    c.moveTo(px - arm, py); c.lineTo(px + arm, py); c.moveTo(px, py - arm); c.lineTo(px, py + arm);
  }
  c.stroke();
  c.fillStyle = COLORS.line;
  for (const [x, y] of PITCH.penalty_marks) { const [px, py] = v.toCanvas(x, y); c.beginPath(); c.arc(px, py, 3, 0, 2 * Math.PI); c.fill(); }
  c.strokeStyle = COLORS.wall; c.lineWidth = 3; polygon(c, v, PITCH.outline); c.stroke();
  if (ends) {
    c.font = "bold 13px system-ui, sans-serif"; c.textAlign = "center"; c.textBaseline = "middle";
    PITCH.goals.forEach(([[x0], [x1]], side) => {
      const [px, py] = v.toCanvas(0.5 * (x0 + x1), cy);
      c.save(); c.translate(px, py); c.rotate(side === 0 ? -Math.PI / 2 : Math.PI / 2);
      c.fillStyle = COLORS.label[ends[side]]; c.fillText(ends[side].toUpperCase(), 0, 0); c.restore();
    });
  }
  c.restore();
}

function drawRobot(c, v, [x, y, th], color, ghost) {
  const k = v.scale, h = 0.5 * (PITCH ? PITCH.robot_size : 0.075) * k, [px, py] = v.toCanvas(x, y);
  c.save(); c.translate(px, py); c.rotate(-th); c.globalAlpha = ghost ? 0.4 : 1;
  c.fillStyle = color; c.fillRect(-h, -h, 2 * h, 2 * h);
  // Edged: a yellow robot stays seen on a heat map's yellow (the ghost dashed).
  c.strokeStyle = "#000"; c.lineWidth = 1; if (ghost) c.setLineDash([3, 3]);
  c.strokeRect(-h, -h, 2 * h, 2 * h);
  c.fillStyle = "#000"; c.fillRect(0.8 * h, -h, 0.2 * h, 2 * h); c.restore();
}

function drawBall(c, v, [x, y], ghost) {
  const [px, py] = v.toCanvas(x, y), r = (PITCH ? PITCH.ball_radius : 0.0215) * v.scale;
  c.save(); c.globalAlpha = ghost ? 0.45 : 1; c.fillStyle = COLORS.ball;
  c.beginPath(); c.arc(px, py, r, 0, 2 * Math.PI); c.fill();
  if (ghost) { c.setLineDash([2, 2]); c.strokeStyle = "#000"; c.stroke(); }
  c.restore();
}

function planView() { return makeView(canvas, state.scenario.field.size); }
function scale() { return planView().scale; }
function toCanvas(x, y) { return planView().toCanvas(x, y); }
function toField(px, py) { return planView().toField(px, py); }
window.pfnav.toCanvas = toCanvas;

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

// U on a grid (f.x, f.y, f.u; null: clipped) as an nx × ny image on the heat ramp from its
// lowest value to its highest, row 0 at the top, at opacity alpha (0..255); with its range.
// The Plan view's map and intent.js's picked robot's map.
function heatImage(f, alpha) {
  const nx = f.x.length, ny = f.y.length, img = new ImageData(nx, ny);
  let lo = Infinity, hi = -Infinity;
  for (const row of f.u) for (const v of row) if (v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  for (let j = 0; j < ny; j++) for (let i = 0; i < nx; i++) {
    const v = f.u[j][i], c = heat(v === null ? 1 : (v - lo) / ((hi - lo) || 1)), k = 4 * ((ny - 1 - j) * nx + i);
    img.data[k] = c[0]; img.data[k + 1] = c[1]; img.data[k + 2] = c[2]; img.data[k + 3] = alpha;
  }
  const image = document.createElement("canvas"); image.width = nx; image.height = ny;
  image.getContext("2d").putImageData(img, 0, 0);
  return { image, lo, hi };
}
window.pfnav.heatImage = heatImage;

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
  const v = planView();
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  drawGround(ctx, v, null);
  const f = state.field;
  if (f) {
    const nx = f.x.length, ny = f.y.length, { image: off, lo, hi } = heatImage(f, 150);
    ctx.save();
    if (v.league) { polygon(ctx, v, PITCH.outline); ctx.clip(); }  // not over the corner triangles
    ctx.imageSmoothingEnabled = true; ctx.drawImage(off, ...box(ctx, v, [[0, 0], s.field.size]));
    ctx.restore();
    drawContours(f, lo, hi);
    if (f.fx) {
      ctx.strokeStyle = "rgba(255,255,255,0.8)"; ctx.lineWidth = 1;
      for (let j = 0; j < ny; j += 3) for (let i = 0; i < nx; i += 3) {
        const [px, py] = toCanvas(f.x[i], f.y[j]);
        ctx.beginPath(); ctx.moveTo(px, py); ctx.lineTo(px + 8 * f.fx[j][i], py - 8 * f.fy[j][i]); ctx.stroke();
      }
    }
  }
  drawLines(ctx, v, null);
  const k = v.scale, d0 = s.params.d0;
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
  const [methods, names, pitchGeometry] = await Promise.all([api("/api/methods"), api("/api/scenarios"),
                                                           api("/api/pitch")]);
  PITCH = pitchGeometry; window.pfnav.pitch = PITCH;
  drawMatch(null);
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
// Every state received (a live match's or a record's frames) is kept in `match.frames` (at
// most PITCH.max_ticks + 1: the longest match), with its tick in `match.ticks`, so that the
// match can be played, paused, stepped a tick either way, sped from ×¼ to ×8 and scrubbed
// with the slider. The cursor is a tick (match time × rate); the frame shown is the last
// one at or before it. A live match is asked a tick a message, as far ahead of the cursor
// as it needs, so that every tick is kept; only where the server falls behind the speed
// asked (the cursor waiting at the last frame) it is asked a few ticks a message, and
// those stretches keep every few ticks.
const pitch = $("pitch"), pctx = pitch.getContext("2d");
const match = { frames: [], ticks: [], shown: -1, cursor: 0, playing: false, speed: 1, rate: 60,
                ws: null, inflight: 0, asked: 0, over: false, source: null, holdUntil: 0,
                calls: [], seconds: 60 };
window.pfnav.match = match;
// The layers drawn over a state (intent.js's): f(ctx, state, view) after the field, the
// ball and the robots; a click on the pitch is a "pfnav-pick" event in field coordinates.
window.pfnavLayers = window.pfnavLayers || [];
// Drawn under the lines, the robots and the ball (f(ctx, state, view), as the layers): a
// heat map there leaves the robots' colours and the lines as they are.
window.pfnavUnderlays = window.pfnavUnderlays || [];
const HOLD_MS = 600;        // a restart's placements shown as ghosts this long at ×1 (ms)
const AHEAD_TICKS = 6;      // asked ahead of the cursor while playing, × the speed
const MAX_INFLIGHT = 16;    // messages sent and not answered yet
const MAX_BATCH = 8;        // ticks a message at most, where the server falls behind
const TEAM_NAMES = ["blue", "yellow"];

function matchView() { return makeView(pitch, [PITCH.length, PITCH.width]); }
window.pfnav.matchView = matchView;  // the browser tests click where a robot is
function current() { return match.shown >= 0 ? match.frames[match.shown] : null; }
window.pfnavRedraw = () => drawMatch(current());

pitch.addEventListener("click", (e) => {
  if (!PITCH) return;
  const r = pitch.getBoundingClientRect(), sx = pitch.width / r.width;
  const [x, y] = matchView().toField((e.clientX - r.left) * sx, (e.clientY - r.top) * sx);
  pitch.dispatchEvent(new CustomEvent("pfnav-pick", { detail: { x, y, state: current() } }));
});

const words = (name) => name.replace(/[_-]/g, " ").toLowerCase();
function restartOf(m) { return m && m.events ? m.events.find((e) => e.kind === "restart") : undefined; }

function refereeText(r) {
  if (!r) return "";
  const who = (e) => (e.team ? ` (${e.team}'s)` : "") + (e.quadrant ? ` in Q${e.quadrant}` : "");
  const now = r.state === "GAME_ON" ? "game on" : r.state === "HALT" ? "full time"
    : `stop: ${words(r.state)}${who(r.last)}, placing`;
  const last = r.last ? `last restart ${words(r.last.restart)}${who(r.last)} at ${r.last.t.toFixed(2)} s` : "";
  const clocks = r.stuck_s === null ? "" : ` · ball still ${r.stuck_s.toFixed(1)}/${PITCH.stuck_s} s`
    + (r.area_s > 0 ? ` · area ${r.area_s.toFixed(1)}/${PITCH.area_s} s` : "");
  return `${now} · ${last} · ${r.left} defends the left goal` + (r.period === 2 ? " (2nd half)" : "") + clocks;
}

function drawMatch(m) {
  if (!PITCH) return;
  const v = matchView();
  const left = m && m.referee ? m.referee.left : "blue", ends = [left, left === "blue" ? "yellow" : "blue"];
  pctx.clearRect(0, 0, pitch.width, pitch.height);
  drawGround(pctx, v, ends);
  if (m) for (const f of window.pfnavUnderlays) {
    try { f(pctx, m, v); } catch (e) { console.error(e); }
  }
  drawLines(pctx, v, ends);
  if (!m) return;
  // At a restart: the scene before the call, and where the robots and the ball are put.
  const restart = restartOf(m), scene = restart ? restart.before : m;
  if (restart) {
    restart.robots.forEach((p, i) => drawRobot(pctx, v, p, i < 3 ? COLORS.blue : COLORS.yellow, true));
    drawBall(pctx, v, restart.ball, true);
  }
  scene.robots.forEach((p, i) => drawRobot(pctx, v, p, i < 3 ? COLORS.blue : COLORS.yellow, false));
  drawBall(pctx, v, scene.ball, false);
  for (const f of window.pfnavLayers) {
    try { f(pctx, m, v); } catch (e) { console.error(e); }
  }
  $("score").textContent = `blue ${m.score[0]} : ${m.score[1]} yellow`;
  const ref = $("referee");
  ref.textContent = refereeText(m.referee); ref.dataset.state = m.referee ? m.referee.state : "";
  const names = ["goalkeeper", "defender", "attacker"];
  $("roles").textContent = m.roles ? "blue: " + m.roles.map((r, i) => `${i} ${names[r]}`).join(", ") : "";
}

function show(i) {
  match.shown = i;
  const m = match.frames[i];
  drawMatch(m);
  $("scrub").value = String(i);
  $("clock").textContent = `${m.t.toFixed(2)} s · tick ${match.ticks[i]}` + (m.over ? " (full time)" : "");
  $("timeline-cursor").style.left = `${Math.min(100, 100 * m.t / match.seconds)}%`;
}

function eventText(e) {
  const t = `${e.t.toFixed(2)} s  `;
  if (e.kind === "goal") return `${t}goal: ${e.team}`;
  if (e.kind === "foul") return `${t}${words(e.foul)}` + (e.team ? `: ${e.team}'s kick` : "") + (e.quadrant ? ` (Q${e.quadrant})` : "");
  return `${t}half time: ${e.left} defends the left goal`;
}

function renderTimeline() {
  const bar = $("timeline-bar"), list = $("events");
  bar.querySelectorAll(".mark").forEach((n) => n.remove());
  list.replaceChildren();
  for (const e of match.calls) {
    const mark = document.createElement("span"), item = document.createElement("li");
    mark.className = `mark ${e.kind}`; mark.style.left = `${Math.min(100, 100 * e.t / match.seconds)}%`;
    mark.title = item.textContent = eventText(e); item.className = e.kind; item.dataset.kind = e.kind;
    if (e.kind === "foul") item.dataset.foul = e.foul;
    for (const n of [mark, item]) n.addEventListener("click", () => seek(e.tick));
    bar.appendChild(mark); list.appendChild(item);
  }
}

function addFrame(m) {
  if (match.frames.length > PITCH.max_ticks) return;  // bounded: the longest match
  const i = match.frames.length;
  match.frames.push(m); match.ticks.push(Math.round(m.t * match.rate));
  if (m.referee) match.seconds = m.referee.seconds || match.seconds;
  const calls = (m.events || []).filter((e) => e.kind !== "restart");
  for (const e of calls) match.calls.push({ ...e, tick: i });
  if (calls.length) renderTimeline();
  $("scrub").max = String(match.frames.length - 1);
}

function closeLive() {
  if (match.ws) { const ws = match.ws; match.ws = null; ws.close(); }
  match.inflight = 0;
}

function resetMatch(source, rate) {
  closeLive();
  Object.assign(match, { frames: [], ticks: [], shown: -1, cursor: 0, playing: false, over: false,
                         source, rate, holdUntil: 0, calls: [], asked: 0 });
  $("match-error").textContent = ""; $("scrub").max = "0"; $("scrub").value = "0";
  renderTimeline();
}

function send(k) { match.ws.send(JSON.stringify({ ticks: k })); match.inflight += 1; match.asked += k; }

function startLive() {
  resetMatch("live", 60);
  const q = new URLSearchParams({ seed: $("seed").value, blue: $("blue").value, yellow: $("yellow").value });
  if ($("seconds")) q.set("seconds", $("seconds").value);
  if ($("periods")) q.set("periods", $("periods").value);  // intent.js' select: 1 or 2
  match.seconds = $("seconds") ? Number($("seconds").value) || 60 : 60;
  const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws/match?${q}`);
  match.ws = ws;
  ws.onopen = () => { if (match.ws === ws) send(0); };  // the kick-off, before any tick
  ws.onmessage = (e) => {
    if (match.ws !== ws) return;
    match.inflight = Math.max(0, match.inflight - 1);
    const m = JSON.parse(e.data);
    if (m.error) { $("match-error").textContent = m.error; closeLive(); match.playing = false; return; }
    addFrame(m);
    if (m.over) { match.over = true; closeLive(); } else pump();  // not waiting for a frame
  };
  ws.onclose = () => { if (match.ws === ws) { match.ws = null; match.inflight = 0; } };
  match.playing = true;
}

// Ask a live match for the ticks the cursor needs (`asked`: the tick it will be at once
// every message sent is answered), a few messages in flight at once.
function pump() {
  const ws = match.ws;
  if (!ws || ws.readyState !== 1 || match.over) return;
  const last = match.ticks.length ? match.ticks[match.ticks.length - 1] : 0;
  const starved = match.playing && match.cursor >= last && match.speed > 1;
  const want = Math.floor(match.cursor) + (match.playing ? Math.ceil(AHEAD_TICKS * Math.max(1, match.speed)) : 0);
  while (match.inflight < MAX_INFLIGHT && match.asked < want) {
    send(starved ? Math.min(MAX_BATCH, Math.ceil(match.speed)) : 1);
  }
}

// The last frame at or before tick `t` (-1 before the first).
function frameAt(t) {
  let lo = 0, hi = match.ticks.length - 1, at = -1;
  while (lo <= hi) { const mid = (lo + hi) >> 1; if (match.ticks[mid] <= t) { at = mid; lo = mid + 1; } else hi = mid - 1; }
  return at;
}

function seek(i) {
  match.playing = false;
  if (match.frames.length) match.cursor = match.ticks[Math.max(0, Math.min(i, match.frames.length - 1))];
}

let lastNow = null;
function loop(now) {
  const dt = lastNow === null ? 0 : Math.min(0.1, (now - lastNow) / 1000);
  lastNow = now;
  const last = match.frames.length - 1, end = last >= 0 ? match.ticks[last] : 0;
  if (match.playing && last >= 0 && now >= match.holdUntil) {
    let next = Math.min(match.cursor + dt * match.rate * match.speed, match.ws ? end + 1 : end);
    for (let j = match.shown + 1; j <= last && match.ticks[j] <= next; j++) {
      if (restartOf(match.frames[j])) {  // hold on the placements before play resumes
        next = match.ticks[j]; match.holdUntil = now + Math.min(1500, HOLD_MS / match.speed); break;
      }
    }
    match.cursor = next;
    if (!match.ws && match.cursor >= end) match.playing = false;
  }
  pump();
  const i = frameAt(match.cursor);
  if (i >= 0 && i !== match.shown) show(i);
  requestAnimationFrame(loop);
}
requestAnimationFrame(loop);

$("new-match").addEventListener("click", startLive);
$("play").addEventListener("click", () => {
  if (!match.frames.length && !match.ws) { startLive(); return; }
  if (!match.ws && match.shown >= match.frames.length - 1) match.cursor = match.ticks[0];  // from the start again
  match.holdUntil = 0; match.playing = true;
});
$("pause").addEventListener("click", () => { match.playing = false; if (match.shown >= 0) match.cursor = match.ticks[match.shown]; });
$("step").addEventListener("click", () => {  // past the last frame of a live match: a tick more asked
  match.playing = false;
  if (match.shown < 0) return;
  match.cursor = match.shown + 1 < match.frames.length ? match.ticks[match.shown + 1]
    : match.ws && !match.over ? match.ticks[match.shown] + 1 : match.ticks[match.shown];
});
$("step-back").addEventListener("click", () => { match.playing = false; seek(match.shown - 1); });
$("scrub").addEventListener("input", () => seek(Number($("scrub").value)));
document.querySelectorAll(".speeds button").forEach((b) => b.addEventListener("click", () => {
  match.speed = Number(b.dataset.speed);
  document.querySelectorAll(".speeds button").forEach((o) => o.classList.toggle("on", o === b));
}));

// A record (pfnav match --record) opened from the page: gzipped here unless it is already,
// so that the longest match fits the server's 8 MiB bound for a record, and read with
// pfnav replay's reader; its frames are state messages, drawn and scrubbed as a live one.
async function openRecord(file) {
  let body = new Uint8Array(await file.arrayBuffer());
  if (!(body[0] === 0x1f && body[1] === 0x8b) && typeof CompressionStream !== "undefined") {
    const zipped = new Blob([body]).stream().pipeThrough(new CompressionStream("gzip"));
    body = new Uint8Array(await new Response(zipped).arrayBuffer());
  }
  const r = await fetch("/api/record", { method: "POST", body,
                                          headers: { "content-type": "application/octet-stream" } });
  const data = await r.json();
  if (!r.ok) throw new Error(typeof data.detail === "string" ? data.detail : JSON.stringify(data.detail));
  resetMatch("record", data.rate_hz);
  match.seconds = data.header.seconds; match.over = true;
  for (const m of data.frames) addFrame(m);
  match.cursor = match.ticks[0]; match.playing = true;
}
$("record").addEventListener("change", async (e) => {
  const file = e.target.files[0]; if (!file) return;
  e.target.value = "";
  try { await openRecord(file); } catch (err) { $("match-error").textContent = String(err.message || err); }
});

// --- the run view: a simulated run of the plan view's scene, played back -----------------
const road = $("road"), rctx = road.getContext("2d");
const run = { data: null, i: 0, playing: false, speed: 1 };

function drawRun() {
  const d = run.data; if (!state.scenario || !PITCH) return;
  const v = makeView(road, state.scenario.field.size), k = v.scale;
  if (!d) { drawGround(rctx, v, null); drawLines(rctx, v, null); return; }  // the field, before a run
  const tick = d.per_tick[Math.min(run.i, d.per_tick.length - 1)];
  rctx.clearRect(0, 0, road.width, road.height);
  drawGround(rctx, v, null); drawLines(rctx, v, null);
  rctx.strokeStyle = "#c0392b"; rctx.lineWidth = 2; rctx.beginPath();
  d.per_tick.slice(0, run.i + 1).forEach((t, j) => { const [x, y] = v.toCanvas(t.robot[0], t.robot[1]); j ? rctx.lineTo(x, y) : rctx.moveTo(x, y); });
  rctx.stroke();
  rctx.fillStyle = "#3b4a6b";
  for (const [x, y] of tick.obstacles) { const [px, py] = v.toCanvas(x, y); rctx.fillRect(px - 0.0375 * k, py - 0.0375 * k, 0.075 * k, 0.075 * k); }
  drawBall(rctx, v, tick.ball, false);
  const [x, y, deg] = tick.robot;
  drawRobot(rctx, v, [x, y, deg * Math.PI / 180], "#1f6fb2", false);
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
    if (view === "run-view") drawRun();
  });
}

init().catch(showError);
