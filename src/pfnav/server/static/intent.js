// pfnav viewer: each robot's intent over the match view (its role, goal, approach and its
// Navigator's direction; for a robot picked by a click, its field and its dynamic window),
// and the two teams picked from the registered strategies with their settings.
// It draws through app.js's window.pfnavLayers (the heat map through window.pfnavUnderlays,
// under the robots) and listens for its "pfnav-pick" events.
"use strict";
(() => {
  const $ = (id) => document.getElementById(id);
  const LAYERS = [["role", "roles"], ["goal", "goals"], ["approach", "approaches"],
                  ["direction", "Navigator's direction"], ["field", "picked robot's field"],
                  ["window", "picked robot's window"]];
  // Read by the browser tests: the picked robot, its field's answer, answers so far.
  const it = window.pfnavIntent = { picked: null, field: null, fields: 0, busy: false,
                                    on: {}, error: null, lastView: null, lastState: null };
  const keyOf = (state) => `${it.picked}@${state.t}`;

  function arrow(ctx, x0, y0, angle, length, color, width) {
    const x1 = x0 + length * Math.cos(angle), y1 = y0 - length * Math.sin(angle);
    ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = width;
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
    const h = 6, a = Math.atan2(y1 - y0, x1 - x0);
    ctx.beginPath(); ctx.moveTo(x1, y1);
    ctx.lineTo(x1 - h * Math.cos(a - 0.45), y1 - h * Math.sin(a - 0.45));
    ctx.lineTo(x1 - h * Math.cos(a + 0.45), y1 - h * Math.sin(a + 0.45)); ctx.fill();
  }

  function drawField(ctx, f, view) {
    const nx = f.x.length, ny = f.y.length, off = window.pfnav.heatImage(f, 255).image;  // app.js's
    // The grid covers the field's rectangle; the map and its arrows are drawn inside the
    // walls only (GET /api/pitch's outline: not over the corner triangles).
    const pitch = window.pfnav && window.pfnav.pitch;
    const [x0, y0] = view.toCanvas(0, pitch ? pitch.width : 1.3);
    const [x1, y1] = view.toCanvas(pitch ? pitch.length : 1.5, 0);
    ctx.save();
    if (pitch) {
      ctx.beginPath();
      pitch.outline.forEach(([x, y], i) => { const [px, py] = view.toCanvas(x, y); i ? ctx.lineTo(px, py) : ctx.moveTo(px, py); });
      ctx.closePath(); ctx.clip();
    }
    ctx.globalAlpha = 0.55; ctx.imageSmoothingEnabled = true;
    ctx.drawImage(off, x0, y0, x1 - x0, y1 - y0); ctx.globalAlpha = 1;
    ctx.strokeStyle = "rgba(255,255,255,0.8)"; ctx.lineWidth = 1;
    for (let j = 1; j < ny; j += 4) for (let i = 1; i < nx; i += 4) {
      const [px, py] = view.toCanvas(f.x[i], f.y[j]);
      ctx.beginPath(); ctx.moveTo(px, py); ctx.lineTo(px + 8 * f.fx[j][i], py - 8 * f.fy[j][i]); ctx.stroke();
    }
    ctx.restore();
  }

  const VERDICT = { safe: "#1a9850", soft: "#f39c12", vetoed: "#c0392b" };
  function drawWindow(ctx, f, state, view) {
    const [rx, ry] = view.toCanvas(state.robots[f.robot][0], state.robots[f.robot][1]);
    for (const [, , verdict, , ex, ey] of f.window.pairs) {
      const [px, py] = view.toCanvas(ex, ey);
      ctx.strokeStyle = VERDICT[verdict]; ctx.globalAlpha = 0.35; ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(rx, ry); ctx.lineTo(px, py); ctx.stroke(); ctx.globalAlpha = 1;
      ctx.fillStyle = VERDICT[verdict];
      if (verdict === "vetoed") { ctx.fillRect(px - 3, py - 3, 6, 6); }
      else { ctx.beginPath(); ctx.arc(px, py, 3, 0, 2 * Math.PI); ctx.fill(); }
    }
    const had = f.window.had, [hx, hy] = view.toCanvas(had[4], had[5]);
    ctx.strokeStyle = "#000"; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(hx, hy, 5, 0, 2 * Math.PI); ctx.stroke();
  }

  async function askField(state) {
    if (it.busy || it.picked === null) return;
    const k = it.picked, me = state.intent[k], key = keyOf(state);
    it.busy = true;
    try {
      const r = await fetch("/api/intent/field", { method: "POST", headers: { "content-type": "application/json" },
        body: JSON.stringify({ robots: state.robots, velocities: state.intent.map((i) => i.velocity || [0, 0]),
                               ball: state.ball, ball_velocity: state.ball_velocity || [0, 0],
                               robot: k, goal: me.goal, approach: me.approach, command: me.command }) });
      const data = await r.json();
      if (!r.ok) throw new Error(typeof data.detail === "string" ? data.detail : JSON.stringify(data.detail));
      it.field = { key, data }; it.fields += 1; it.error = null;
    } catch (e) { it.error = String(e.message || e); }
    it.busy = false;
    redraw();
  }

  function redraw() {
    if (typeof window.pfnavRedraw === "function") window.pfnavRedraw();
    else if (it.lastState) layer(it.lastView.canvas.getContext("2d"), it.lastState, it.lastView);
  }

  function layer(ctx, state, view) {
    it.lastState = state; it.lastView = view;
    if (!state.intent) return;
    const on = it.on;
    if (it.picked !== null && (on.field || on.window)) {
      const f = it.field;
      if (f && f.key === keyOf(state)) {
        if (on.window) drawWindow(ctx, f.data, state, view);
      } else askField(state);
    }
    const labels = it.labels = [];  // the role labels placed: {i, x, y (baseline), w} px
    state.intent.forEach((me, i) => {
      const [x, y, th] = state.robots[i], [px, py] = view.toCanvas(x, y), colour = i < 3 ? "#1f5fd1" : "#a88a00";
      if (on.goal && me.goal) {
        const [gx, gy] = view.toCanvas(me.goal[0], me.goal[1]);
        ctx.strokeStyle = colour; ctx.lineWidth = 2; ctx.setLineDash([3, 3]);
        ctx.beginPath(); ctx.moveTo(px, py); ctx.lineTo(gx, gy); ctx.stroke(); ctx.setLineDash([]);
        ctx.beginPath(); ctx.moveTo(gx - 6, gy - 6); ctx.lineTo(gx + 6, gy + 6); ctx.moveTo(gx + 6, gy - 6); ctx.lineTo(gx - 6, gy + 6); ctx.stroke();
        if (on.approach && me.approach !== null) arrow(ctx, gx, gy, me.approach, 28, "#8e44ad", 2);
      }
      if (on.direction && me.direction !== null) arrow(ctx, px, py, me.direction, 34, "#111", 2);
      if (on.role && me.role) {
        // Beside the robot, inside the pitch: to its left near the right edge, below it
        // near the top; in its team's colour on a light edge (readable on a heat map);
        // moved a line down (up near the bottom) off a label already there.
        const d = 0.045 * view.scale, right = px > view.canvas.width - 90;
        ctx.font = "12px system-ui, sans-serif";
        const w = ctx.measureText(me.role).width, x = right ? px - d - w : px + d;
        let y = py < 2 * d ? py + d + 10 : py - d;
        const step = y > view.canvas.height - 40 ? -14 : 14;
        for (let n = 0; n < 6 && labels.some((b) => x < b.x + b.w && b.x < x + w && Math.abs(y - b.y) < 14); n++) y += step;
        labels.push({ i, x, y, w });
        const colours = (window.pfnav && window.pfnav.colors) ? window.pfnav.colors.label : {};
        ctx.lineJoin = "round"; ctx.lineWidth = 3; ctx.strokeStyle = "rgba(255,255,255,0.85)";
        ctx.strokeText(me.role, x, y);
        ctx.fillStyle = (i < 3 ? colours.blue : colours.yellow) || "#111"; ctx.fillText(me.role, x, y);
      }
      if (i === it.picked) { ctx.strokeStyle = "#d62728"; ctx.lineWidth = 2;
        ctx.beginPath(); ctx.arc(px, py, 0.065 * view.scale, 0, 2 * Math.PI); ctx.stroke(); }
    });
  }

  function pick(e) {
    const { x, y, state } = e.detail; if (!state) return;
    let best = null, far = 0.08;  // m: a click this near a robot's centre picks it
    state.robots.forEach(([rx, ry], i) => { const d = Math.hypot(rx - x, ry - y); if (d < far) { far = d; best = i; } });
    it.picked = best; it.field = null;
    redraw();
  }

  function layerToggles() {
    const box = $("layers"); if (!box) return;
    box.append(Object.assign(document.createElement("legend"), { textContent: "layers" }));
    for (const [name, label] of LAYERS) {
      const l = document.createElement("label"), c = document.createElement("input");
      c.type = "checkbox"; c.id = `layer-${name}`; c.checked = true; it.on[name] = true;
      c.addEventListener("change", () => { it.on[name] = c.checked; redraw(); });
      l.append(c, ` ${label}`); box.append(l);
    }
  }

  // --- the teams: a registered strategy each, with its settings ---------------------------
  let strategies = [];
  function spec(side) {
    const name = $(`${side}-name`).value, s = strategies.find((t) => t.name === name);
    const changed = [];
    for (const input of document.querySelectorAll(`#${side}-settings input`)) {
      const d = s.settings.find((t) => t.name === input.dataset.key);
      const v = input.type === "checkbox" ? (input.checked ? 1 : 0) : input.value.trim();
      if (v !== "" && Number(v) !== d.default) changed.push(`${d.name}=${v}`);
    }
    return changed.length ? `${name}[${changed.join(",")}]` : name;
  }

  async function check() {
    for (const side of ["blue", "yellow"]) $(side).value = spec(side);
    const body = { blue: $("blue").value, yellow: $("yellow").value, seed: $("seed").value,
                   seconds: $("seconds").value, periods: $("periods").value };
    const r = await fetch("/api/teams", { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body) });
    const data = await r.json();
    $("teams-error").textContent = r.ok ? "" : (typeof data.detail === "string" ? data.detail : JSON.stringify(data.detail));
  }

  function settingsOf(side) {
    const box = $(`${side}-settings`), s = strategies.find((t) => t.name === $(`${side}-name`).value);
    box.replaceChildren(Object.assign(document.createElement("summary"), { textContent: `${side} settings (${s.settings.length})` }));
    box.title = s.description;
    for (const d of s.settings) {
      const l = document.createElement("label"), input = document.createElement("input");
      input.dataset.key = d.name;
      if (d.kind === "switch") { input.type = "checkbox"; input.checked = d.default === 1; }
      else { input.type = "number"; input.step = "any"; input.placeholder = String(d.default);
             if (d.min !== null) input.min = d.min; if (d.max !== null) input.max = d.max;
             input.title = `${d.min ?? "−∞"} to ${d.max ?? "∞"}, default ${d.default}`; }
      input.addEventListener("change", check);
      l.append(`${d.name} `, input); box.append(l);
    }
  }

  async function teams() {
    strategies = await (await fetch("/api/strategies")).json();
    const seed = $("seed"); if (!seed) return;
    const seconds = Object.assign(document.createElement("label"), { textContent: "seconds " });
    seconds.append(Object.assign(document.createElement("input"), { id: "seconds", type: "number", value: "60", min: "1", max: "600" }));
    seed.parentElement.after(seconds);
    // One period, or two halves (the ends change at half time): pfnav match --periods.
    const periods = Object.assign(document.createElement("label"), { textContent: "periods " });
    const halves = Object.assign(document.createElement("select"), { id: "periods", title: "2: two halves, the ends change at half time" });
    for (const n of ["1", "2"]) halves.add(new Option(n, n));
    periods.append(halves);
    seconds.after(periods);
    for (const input of [seed, $("seconds"), halves]) input.addEventListener("change", check);
    for (const side of ["blue", "yellow"]) {
      const text = $(side), select = document.createElement("select"), box = document.createElement("details");
      select.id = `${side}-name`; box.id = `${side}-settings`;
      box.style.maxHeight = "14em"; box.style.overflowY = "auto";  // the aside stays short
      for (const s of strategies) select.add(new Option(s.name, s.name));
      select.value = text.value; text.hidden = true;
      text.after(select); text.parentElement.after(box);
      select.addEventListener("change", () => { settingsOf(side); check(); });
      settingsOf(side);
    }
    const error = Object.assign(document.createElement("p"), { id: "teams-error", role: "alert" });
    $("yellow-settings").after(error);
  }

  window.pfnavLayers = window.pfnavLayers || [];
  window.pfnavLayers.push(layer);
  // The picked robot's field under the lines and the robots (app.js draws them over it).
  window.pfnavUnderlays = window.pfnavUnderlays || [];
  window.pfnavUnderlays.push((ctx, state, view) => {
    const f = it.field;
    if (state.intent && it.picked !== null && it.on.field && f && f.key === keyOf(state)) drawField(ctx, f.data, view);
  });
  const canvas = $("pitch");
  if (canvas) canvas.addEventListener("pfnav-pick", pick);
  layerToggles();
  teams().catch((e) => { it.error = String(e); });
})();
