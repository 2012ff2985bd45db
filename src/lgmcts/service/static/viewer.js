// lgmcts viewer: plain JavaScript against the service's /v1 API (no build step).
// Page convention as in lgmcts.viz ("robot view"): world +x (away from the robot) points up,
// world +y (the robot's left) points left; the robot stands below the table.
"use strict";

const $ = (id) => document.getElementById(id);
const PURPOSE_COLOR = { goal: "#2ca02c", relocate: "#ff7f0e", unstack: "#9467bd" };
const MARGIN_PX = 14, ROBOT_PX = 22, STEP_MS = 900;

const state = {
  scene: null,       // lgmcts.scene/1 document
  parsed: null,      // /v1/parse answer
  plan: null,        // lgmcts.plan/1 document
  states: [],        // states[k]: {poses: {id: [x, y, yaw]}, on: {id: id|null}} after k actions
  step: 0,           // actions shown as done
  anim: null,        // {from, to, t0} while a move is animated
  playing: false,
  timer: null,
};

// -- HTTP ------------------------------------------------------------------------------------
function headers(json) {
  const h = {};
  if (json) h["Content-Type"] = "application/json";
  const token = $("token").value.trim();
  if (token) h["Authorization"] = "Bearer " + token;
  return h;
}

async function api(method, path, body) {
  const resp = await fetch(path, { method, headers: headers(body !== undefined),
                                   body: body === undefined ? undefined : JSON.stringify(body) });
  const type = resp.headers.get("content-type") || "";
  const data = type.includes("json") ? await resp.json() : await resp.blob();
  if (!resp.ok) {
    const err = new Error(data.message || ("HTTP " + resp.status));
    err.remedy = data.remedy || ""; err.kind = data.error || ""; err.status = resp.status;
    throw err;
  }
  return { data, headers: resp.headers };
}

function say(text, isError = false) {
  const el = $("status");
  el.textContent = text;
  el.classList.toggle("error", isError);
}

function sayError(err) {
  say(`error: ${err.message}` + (err.remedy ? `\n  fix: ${err.remedy}` : ""), true);
}

// -- geometry --------------------------------------------------------------------------------
function objById(id) { return state.scene.objects.find((o) => o.id === id); }

function localOutline(shape) {
  if (shape.type === "box") {
    const [a, b] = [shape.size[0] / 2, shape.size[1] / 2];
    return [[-a, -b], [a, -b], [a, b], [-a, b]];
  }
  if (shape.type === "cylinder") {
    const pts = [];
    for (let k = 0; k < 32; k++) {
      const t = (2 * Math.PI * k) / 32;
      pts.push([shape.radius * Math.cos(t), shape.radius * Math.sin(t)]);
    }
    return pts;
  }
  return shape.polygon;  // prism: the footprint in the object frame
}

function worldOutline(shape, pose) {
  const [x, y, yaw] = pose, c = Math.cos(yaw), s = Math.sin(yaw);
  return localOutline(shape).map(([u, v]) => [x + c * u - s * v, y + s * u + c * v]);
}

function view(canvas, workspace) {
  const [x0, x1] = workspace.x, [y0, y1] = workspace.y;
  const scale = (canvas.width - 2 * MARGIN_PX) / (y1 - y0);
  return {
    scale,
    toCanvas: (x, y) => [MARGIN_PX + (y1 - y) * scale, MARGIN_PX + (x1 - x) * scale],
    height: Math.round((x1 - x0) * scale + 2 * MARGIN_PX + ROBOT_PX),
  };
}

function cssColor(name) {
  const n = (name || "").toLowerCase().replace(/\s+/g, "");
  const alias = { wood: "burlywood", wooden: "burlywood", transparent: "whitesmoke", clear: "whitesmoke",
                  metal: "lightsteelblue", grey: "gray" };
  const c = alias[n] || n;
  return CSS.supports("color", c) ? c : "#b0b0b0";
}

// -- plan states -----------------------------------------------------------------------------
function startState(scene) {
  const poses = {}, on = {};
  for (const o of scene.objects) { poses[o.id] = o.pose.slice(); on[o.id] = o.on ?? null; }
  return { poses, on };
}

function buildStates() {
  const s0 = startState(state.scene);
  state.states = [s0];
  for (const a of state.plan ? state.plan.actions : []) {
    const prev = state.states[state.states.length - 1];
    const next = { poses: { ...prev.poses }, on: { ...prev.on } };
    next.poses[a.object] = a.to.slice();
    next.on[a.object] = a.on;
    state.states.push(next);
  }
}

function stackDepth(s, id) {
  let d = 0, cur = s.on[id];
  while (cur !== null && cur !== undefined && d < 50) { d++; cur = s.on[cur]; }
  return d;
}

// -- drawing the table -----------------------------------------------------------------------
function drawTable() {
  const canvas = $("table");
  if (!state.scene) return;
  const ws = state.scene.workspace, v = view(canvas, ws);
  if (canvas.height !== v.height) canvas.height = v.height;
  const g = canvas.getContext("2d");
  g.clearRect(0, 0, canvas.width, canvas.height);
  const [a, b] = v.toCanvas(ws.x[1], ws.y[1]), [c, d] = v.toCanvas(ws.x[0], ws.y[0]);
  g.fillStyle = "#f1ede4"; g.fillRect(a, b, c - a, d - b);
  g.strokeStyle = "#8a8070"; g.lineWidth = 1; g.strokeRect(a, b, c - a, d - b);
  g.fillStyle = "#555"; g.font = "12px system-ui";
  g.fillText("robot", (a + c) / 2 - 16, d + 16);

  const k = state.step, s = poseState();
  const action = state.plan && k > 0 ? state.plan.actions[k - 1] : null;
  const ids = state.scene.objects.map((o) => o.id).sort((p, q) => stackDepth(s, p) - stackDepth(s, q));
  for (const id of ids) {
    const o = objById(id), pts = worldOutline(o.shape, s.poses[id]).map(([x, y]) => v.toCanvas(x, y));
    g.beginPath();
    pts.forEach(([u, w], i) => (i ? g.lineTo(u, w) : g.moveTo(u, w)));
    g.closePath();
    g.fillStyle = cssColor(o.color); g.globalAlpha = 0.85; g.fill(); g.globalAlpha = 1;
    const moved = action && action.object === id;
    g.lineWidth = moved ? 3 : (s.on[id] !== null ? 2 : 1);
    g.strokeStyle = moved ? PURPOSE_COLOR[action.purpose] : (s.on[id] !== null ? "#000" : "#444");
    g.stroke();
    const [u, w] = v.toCanvas(s.poses[id][0], s.poses[id][1]);
    g.fillStyle = "#000"; g.font = "11px system-ui";
    g.fillText(String(id), u - 3, w + 4);
  }
  if (action && !state.anim) drawArrow(g, v, action);
}

function drawArrow(g, v, a) {
  const [u0, w0] = v.toCanvas(a.from[0], a.from[1]), [u1, w1] = v.toCanvas(a.to[0], a.to[1]);
  g.save();
  g.strokeStyle = PURPOSE_COLOR[a.purpose]; g.fillStyle = g.strokeStyle; g.lineWidth = 2.5;
  if (a.purpose !== "goal") g.setLineDash([6, 4]);
  g.beginPath(); g.moveTo(u0, w0); g.lineTo(u1, w1); g.stroke();
  g.setLineDash([]);
  const t = Math.atan2(w1 - w0, u1 - u0), h = 9;
  g.beginPath(); g.moveTo(u1, w1);
  g.lineTo(u1 - h * Math.cos(t - 0.4), w1 - h * Math.sin(t - 0.4));
  g.lineTo(u1 - h * Math.cos(t + 0.4), w1 - h * Math.sin(t + 0.4));
  g.closePath(); g.fill();
  g.beginPath(); g.arc(u0, w0, 4, 0, 2 * Math.PI); g.stroke();
  g.restore();
}

function poseState() {
  const s = state.states[state.step] || startState(state.scene);
  if (!state.anim) return s;
  const t = Math.min(1, (performance.now() - state.anim.t0) / (STEP_MS * 0.6));
  const a = state.plan.actions[state.step - 1], p = { poses: { ...s.poses }, on: { ...s.on } };
  const ease = t * t * (3 - 2 * t);
  p.poses[a.object] = a.from.map((f, i) => f + (a.to[i] - f) * ease);
  if (t >= 1) state.anim = null;
  return p;
}

function animate() {
  drawTable();
  if (state.anim) requestAnimationFrame(animate);
}

// -- steps -----------------------------------------------------------------------------------
function describeAction(a) {
  const o = objById(a.object);
  const onto = a.on !== null && a.on !== undefined ? ` onto ${a.on}` : "";
  return `${a.purpose}: ${o.color} ${o.name} (${a.object}) → [${a.to[0].toFixed(3)}, ${a.to[1].toFixed(3)}]${onto}`;
}

function setStep(k, { animateMove = false } = {}) {
  const n = state.plan ? state.plan.actions.length : 0;
  k = Math.max(0, Math.min(n, k));
  const forward = k === state.step + 1;
  state.step = k;
  state.anim = animateMove && forward && k > 0 ? { t0: performance.now() } : null;
  $("slider").max = String(n); $("slider").value = String(k);
  const label = $("step-label");
  label.dataset.step = String(k);
  if (k === 0) {
    label.textContent = n ? `step 0/${n}: start` : "no actions";
    delete label.dataset.object; delete label.dataset.purpose;
  } else {
    const a = state.plan.actions[k - 1];
    label.textContent = `step ${k}/${n}: ${describeAction(a)}`;
    label.dataset.object = String(a.object); label.dataset.purpose = a.purpose;
  }
  for (const row of $("actions").tBodies[0].rows) {
    const i = Number(row.dataset.index);
    row.classList.toggle("current", i === k);
    row.classList.toggle("done", i < k);
  }
  animate();
}

function play(on) {
  state.playing = on;
  $("play").textContent = on ? "⏸ pause" : "▶ play";
  $("play").setAttribute("aria-label", on ? "pause" : "play");
  clearInterval(state.timer);
  if (!on) return;
  const n = state.plan ? state.plan.actions.length : 0;
  if (state.step >= n) setStep(0);
  state.timer = setInterval(() => {
    if (state.step >= n) { play(false); return; }
    setStep(state.step + 1, { animateMove: true });
  }, STEP_MS);
}

// -- rendering answers -----------------------------------------------------------------------
function showScene(doc, label) {
  state.scene = doc; state.plan = null; state.parsed = null;
  buildStates(); state.step = 0;
  $("scene-info").textContent = `${label}: ${doc.objects.length} objects`;
  $("goals").innerHTML = ""; $("actions").tBodies[0].innerHTML = ""; $("plan-status").textContent = "";
  $("execute").disabled = true; $("prior-btn").disabled = true; $("exec-media").innerHTML = "";
  setStep(0);
}

function markClause(ev) {
  // The clause with the words that chose the pattern, objects, relation and anchor marked.
  const spans = [];
  const lower = ev.clause.toLowerCase();
  for (const [kind, words] of [["pattern", ev.pattern_words], ["objects", ev.object_words],
                               ["relation", ev.relation_words], ["anchor", ev.anchor_words]]) {
    if (!words) continue;
    const at = lower.indexOf(words.toLowerCase());
    if (at >= 0 && !spans.some((s) => at < s.end && at + words.length > s.start)) {
      spans.push({ start: at, end: at + words.length, kind });
    }
  }
  spans.sort((p, q) => p.start - q.start);
  const frag = document.createDocumentFragment();
  let pos = 0;
  for (const s of spans) {
    frag.append(ev.clause.slice(pos, s.start));
    const m = document.createElement("mark");
    m.className = s.kind; m.title = s.kind; m.textContent = ev.clause.slice(s.start, s.end);
    frag.append(m); pos = s.end;
  }
  frag.append(ev.clause.slice(pos));
  return frag;
}

function showGoals(parsed) {
  const list = $("goals"), sel = $("prior-goal");
  list.innerHTML = ""; sel.innerHTML = "";
  parsed.goals.goals.forEach((goal, k) => {
    const ev = parsed.evidence[k], li = document.createElement("li");
    li.dataset.pattern = goal.pattern; li.dataset.objects = goal.objects.join(",");
    const head = document.createElement("div");
    const rel = goal.relation && goal.relation.length ? ` ${goal.relation.join(" and ")} of ${goal.anchor}` : "";
    head.innerHTML = `<strong>${goal.pattern}</strong> of objects <span class="ids"></span>${rel}`;
    head.querySelector(".ids").textContent = `[${goal.objects.join(", ")}]`;
    li.append(head);
    if (ev) {
      const clause = document.createElement("div");
      clause.className = "clause"; clause.append("“", markClause(ev), "”");
      const why = document.createElement("div");
      why.className = "why";
      why.textContent = `pattern from “${ev.pattern_words}” (${ev.match}); objects from “${ev.object_words}”` +
        (ev.anchor_words ? `; anchor from “${ev.anchor_words}”` : "") + (ev.notes ? `; ${ev.notes.join(" ")}` : "");
      li.append(clause, why);
    }
    list.append(li);
    const opt = document.createElement("option");
    opt.value = String(k); opt.textContent = `${k + 1}: ${goal.pattern} [${goal.objects.join(", ")}]`;
    sel.append(opt);
  });
  $("prior-btn").disabled = parsed.goals.goals.length === 0;
}

function showPlan(plan, message) {
  state.plan = plan; buildStates();
  const badge = $("plan-status");
  badge.textContent = plan.status; badge.className = "badge " + plan.status;
  const body = $("actions").tBodies[0];
  body.innerHTML = "";
  plan.actions.forEach((a, i) => {
    const tr = document.createElement("tr");
    tr.dataset.index = String(i + 1);
    for (const cell of [i + 1, a.object, a.purpose, a.to[0].toFixed(3), a.to[1].toFixed(3), a.to[2].toFixed(2),
                        a.on ?? "table"]) {
      const td = document.createElement("td"); td.textContent = String(cell); tr.append(td);
    }
    tr.children[2].style.color = PURPOSE_COLOR[a.purpose];
    tr.addEventListener("click", () => setStep(i + 1));
    body.append(tr);
  });
  $("execute").disabled = plan.actions.length === 0;
  setStep(0);
  const st = plan.stats || {};
  say(`${plan.status}: ${plan.actions.length} action(s), ${st.iterations ?? "?"} iterations, ` +
      `${((st.time_s ?? 0) * 1000).toFixed(0)} ms` + (message ? ` — ${message}` : ""));
  $("table").focus();
}

// -- heat maps -------------------------------------------------------------------------------
function heatColor(t) {  // black -> red -> yellow -> white
  const r = Math.min(1, t * 3), g = Math.min(1, Math.max(0, t * 3 - 1)), b = Math.max(0, t * 3 - 2);
  return [r * 255, g * 255, b * 255];
}

function drawHeat(canvas, rows, grid, scene) {
  const { nx, ny } = grid;  // rows[i][j]: world (x0 + j cell, y0 + i cell); page: x up, y left
  const img = new ImageData(ny, nx);
  for (let i = 0; i < ny; i++) {
    for (let j = 0; j < nx; j++) {
      const c = heatColor(rows[i][j]), col = ny - 1 - i, row = nx - 1 - j, p = 4 * (row * ny + col);
      img.data[p] = c[0]; img.data[p + 1] = c[1]; img.data[p + 2] = c[2]; img.data[p + 3] = 255;
    }
  }
  const off = document.createElement("canvas");
  off.width = ny; off.height = nx; off.getContext("2d").putImageData(img, 0, 0);
  const ws = scene.workspace, v = view(canvas, ws);
  canvas.height = v.height - ROBOT_PX;
  const g = canvas.getContext("2d");
  g.imageSmoothingEnabled = false;
  const [a, b] = v.toCanvas(ws.x[1], ws.y[1]), [c, d] = v.toCanvas(ws.x[0], ws.y[0]);
  g.fillStyle = "#fff"; g.fillRect(0, 0, canvas.width, canvas.height);
  g.drawImage(off, a, b, c - a, d - b);
  g.lineWidth = 1;
  for (const o of scene.objects) {
    const pts = worldOutline(o.shape, o.pose).map(([x, y]) => v.toCanvas(x, y));
    g.beginPath(); pts.forEach(([u, w], i) => (i ? g.lineTo(u, w) : g.moveTo(u, w))); g.closePath();
    g.strokeStyle = cssColor(o.color); g.stroke();
  }
}

async function showPrior() {
  const index = Number($("prior-goal").value || 0), placed = Number($("prior-placed").value || 0);
  $("prior-info").textContent = "computing…";
  try {
    const { data } = await api("POST", "/v1/prior", { scene: state.scene, goal: state.parsed.goals, index, placed,
                                                      seed: Number($("seed").value || 0) });
    for (const k of ["prior", "free", "product"]) drawHeat($("hm-" + k), data[k], data.grid, data.scene);
    const o = objById(data.object);
    $("prior-info").textContent = `goal ${index + 1}: next member ${o.color} ${o.name} (${data.object}) after ` +
      `${data.placed_count} placed` + (data.support !== null ? `, onto ${data.support}` : "");
    $("prior-info").dataset.object = String(data.object);
  } catch (err) { $("prior-info").textContent = ""; sayError(err); }
}

// -- execution -------------------------------------------------------------------------------
async function mediaElement(url, kind) {
  const { data } = await api("GET", url);
  const el = document.createElement(kind);
  el.src = URL.createObjectURL(data);
  if (kind === "video") { el.controls = true; el.muted = true; el.autoplay = true; el.loop = true; }
  else el.alt = url.split("/").pop();
  return el;
}

async function execute() {
  const media = $("exec-media"), mode = $("mode").value;
  media.innerHTML = "";
  const canMp4 = document.createElement("video").canPlayType('video/mp4; codecs="avc1.42E01E"') !== "";
  const video = $("want-video").checked ? (canMp4 ? "mp4" : "gif") : null;
  $("exec-status").textContent = `executing (${mode})…`;
  $("execute").disabled = true;
  try {
    const { data } = await api("POST", "/v1/execute", { scene: state.scene, plan: state.plan,
                                                        goal: state.parsed ? state.parsed.goals : null, mode, video });
    $("exec-status").textContent = data.success ? `executed successfully (${data.wall_time_s.toFixed(1)} s)` :
      `FAILED` + (data.failed_action ? ` at action ${data.failed_action}` : "") + ` (${data.code}): ${data.reason}`;
    $("exec-status").dataset.success = String(data.success);
    if (data.video) media.append(await mediaElement(data.video, data.video.endsWith(".gif") ? "img" : "video"));
    for (const p of data.pictures) media.append(await mediaElement(p, "img"));
    if (data.render_note) media.append(document.createTextNode(data.render_note));
  } catch (err) { $("exec-status").textContent = ""; sayError(err); }
  $("execute").disabled = false;
}

// -- flow ------------------------------------------------------------------------------------
async function parseAndPlan(ev) {
  ev.preventDefault();
  if (!state.scene) { say("choose a scene first", true); return; }
  play(false);
  const instruction = $("instruction").value;
  say("parsing…");
  try {
    const parsed = (await api("POST", "/v1/parse", { scene: state.scene, instruction })).data;
    state.parsed = parsed; showGoals(parsed);
    say("planning…");
    const { data, headers: h } = await api("POST", "/v1/plan", {
      scene: state.scene, goal: parsed.goals, options: { seed: Number($("seed").value || 0) } });
    showPlan(data, h.get("x-lgmcts-message") || "");
  } catch (err) { sayError(err); }
}

let loadSeq = 0;  // only the latest scene choice is shown, whatever order the answers come in

async function loadExample(name) {
  const seq = ++loadSeq;
  try {
    const { data } = await api("GET", "/v1/examples/" + encodeURIComponent(name));
    if (seq !== loadSeq) return;
    showScene(data.scene, name);
    if (data.instruction) $("instruction").value = data.instruction;
    say("scene loaded; edit the instruction and press Enter");
  } catch (err) { sayError(err); }
}

function uploadScene(file) {
  const reader = new FileReader();
  reader.onload = () => {
    try {
      const doc = JSON.parse(reader.result);
      loadSeq++;
      showScene(doc.scene && doc.scene.objects ? doc.scene : doc, file.name);
      say("scene loaded from file (the service checks it when you plan)");
    } catch (e) { say(`error: ${file.name} is not valid JSON (${e.message})\n  fix: upload a lgmcts.scene/1 file`, true); }
  };
  reader.readAsText(file);
}

async function pollHealth() {
  try {
    const { data } = await api("GET", "/v1/health");
    $("health").textContent = `service ${data.version}: ${data.ready ? "ready" : "warming up"}, ` +
      `model ${data.model}, ${data.workers} worker(s), ${data.planning.in_flight} job(s) running`;
    return data;
  } catch (err) { $("health").textContent = `service: ${err.message}`; return null; }
}

async function loadExamples() {
  if ($("example").options.length) return;  // listed once; a new token only retries a failed listing
  try {
    const { data } = await api("GET", "/v1/examples");
    const sel = $("example");
    sel.innerHTML = "";
    for (const ex of data) {
      const opt = document.createElement("option");
      opt.value = ex.name; opt.textContent = `${ex.name} (${ex.objects} objects)`;
      sel.append(opt);
    }
    if (data.length && !state.scene) await loadExample(sel.value);
  } catch (err) { sayError(err); }
}

$("example").addEventListener("change", (e) => loadExample(e.target.value));
$("upload").addEventListener("change", (e) => e.target.files[0] && uploadScene(e.target.files[0]));
$("instruction-form").addEventListener("submit", parseAndPlan);
$("first").addEventListener("click", () => { play(false); setStep(0); });
$("prev").addEventListener("click", () => { play(false); setStep(state.step - 1); });
$("next").addEventListener("click", () => { play(false); setStep(state.step + 1, { animateMove: true }); });
$("last").addEventListener("click", () => { play(false); setStep(Infinity); });
$("play").addEventListener("click", () => play(!state.playing));
$("slider").addEventListener("input", (e) => { play(false); setStep(Number(e.target.value)); });
$("execute").addEventListener("click", execute);
$("prior-btn").addEventListener("click", showPrior);
document.addEventListener("keydown", (e) => {
  const t = e.target;
  if (t instanceof HTMLInputElement && t.type !== "range" || t instanceof HTMLSelectElement) return;
  const keys = { ArrowRight: () => $("next").click(), ArrowLeft: () => $("prev").click(),
                 Home: () => $("first").click(), End: () => $("last").click(), " ": () => $("play").click() };
  if (keys[e.key] && !(t instanceof HTMLButtonElement && e.key === " ")) { e.preventDefault(); keys[e.key](); }
});

$("token").value = sessionStorage.getItem("lgmcts-token") || "";
$("token").addEventListener("change", () => {
  sessionStorage.setItem("lgmcts-token", $("token").value);
  pollHealth(); loadExamples();
});

window.lgmctsViewer = { state, setStep, view: () => view($("table"), state.scene.workspace) };
pollHealth();
setInterval(pollHealth, 5000);
loadExamples();
