// The live page: speaks the Foxglove WebSocket protocol (foxglove.websocket.v1) to the viz_node that served
// it, plots q, q_d, e, tau and the estimates, and switches controllers through client publish.
import { CdrReader, decoders } from "./cdr.js";

const WINDOW_S = 10;        // simulated seconds shown
const MAX_POINTS = 1000;    // kept and drawn per series and window
const FRAMES_PER_S = 10;    // redraws (enough to watch, light on a loaded machine)
const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2"];
const $ = (id) => document.getElementById(id);

const series = { q: [], qd: [], e: [], tau: [], est: [] };  // per joint (or parameter): [[t, v], ...]
let lastTime = 0, controllers = [], active = "", selectChannel = null, ws = null;
const channels = new Map();       // channel id -> channel
const subscriptions = new Map();  // subscription id -> channel
let nextSubscription = 1;

function log(text) {
  const el = $("log");
  el.textContent = (new Date().toISOString().slice(11, 19) + " " + text + "\n" + el.textContent).slice(0, 4000);
}

// At most MAX_POINTS per window are kept (a point closer than WINDOW_S / MAX_POINTS to the last is skipped),
// and the old ones are cut in batches: a page on a loaded machine must keep up with 1 kHz streams.
function push(name, index, t, v) {
  const list = (series[name][index] ??= []);
  const last = list[list.length - 1];
  if (last && t >= last[0] && t - last[0] < WINDOW_S / MAX_POINTS) return;
  list.push([t, v]);
  if (list[0][0] < t - 1.1 * WINDOW_S) {
    let cut = 0;
    while (cut < list.length && list[cut][0] < t - WINDOW_S) cut++;
    list.splice(0, cut);
  }
}

function onState(m) {
  lastTime = m.sim_time;
  $("time").textContent = m.sim_time.toFixed(3);
  $("step").textContent = m.step;
  m.q.forEach((v, j) => push("q", j, m.sim_time, v));
}

// q_d and e = q_d - q as viz_node pairs them (tracking_error, JSON, at its derived rate).
function onTracking(m) {
  m.q_d.forEach((v, j) => push("qd", j, m.sim_time, v));
  m.e.forEach((v, j) => push("e", j, m.sim_time, v));
}

function onCommand(m) {
  m.tau.forEach((v, j) => push("tau", j, lastTime, v));
}

function onEstimate(m) {
  $("estimator").textContent = m.estimator + (m.valid ? "" : ", not valid yet");
  m.parameters.forEach((v, j) => { if (v !== 0 || series.est[j]) push("est", j, m.sim_time, v); });
}

function onControllerStatus(m) {
  active = m.active;
  $("active").textContent = m.active + (m.fallback_active ? " (fallback)" : "");
  for (const name of [m.active, m.previous]) if (name && !controllers.includes(name)) controllers.push(name);
  drawButtons();
}

let drawnButtons = "";
function drawButtons() {
  // Rebuilt only when something changed: a button replaced between press and release loses the click.
  const key = controllers.join(",") + "|" + active;
  if (key === drawnButtons) return;
  drawnButtons = key;
  const box = $("controllers");
  box.replaceChildren(...controllers.map((name) => {
    const b = document.createElement("button");
    b.textContent = name;
    b.dataset.controller = name;
    b.className = name === active ? "active" : "";
    b.onclick = () => select(name);
    return b;
  }));
}

function select(name) {
  if (!selectChannel) {
    selectChannel = 1;
    ws.send(JSON.stringify({ op: "advertise", channels: [{ id: selectChannel, topic: "ntvarm/controller_select",
      encoding: "json", schemaName: "ntvarm::msg::ControllerSelect" }] }));
  }
  const body = new TextEncoder().encode(JSON.stringify({ controller: name }));
  const frame = new Uint8Array(5 + body.length);
  frame[0] = 1;
  new DataView(frame.buffer).setUint32(1, selectChannel, true);
  frame.set(body, 5);
  ws.send(frame);
  log("asked to switch to '" + name + "'");
}

const handlers = {
  "ntvarm::msg::JointState": onState,
  "ntvarm::msg::JointCommand": onCommand,
  "ntvarm::msg::ParameterEstimate": onEstimate,
  "ntvarm::msg::ControllerStatus": onControllerStatus,
};

function wanted(channel, info) {
  if (channel.topic === "tracking_error") return channel.encoding === "json";
  const topics = [info.state_topic || "ntvarm/joint_state", "ntvarm/joint_command", "ntvarm/parameter_estimate",
    "ntvarm/controller_status"];
  return channel.encoding === "cdr" && topics.includes(channel.topic) && handlers[channel.schemaName];
}

function draw(canvas, lists, dashed) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth * dpr, h = canvas.clientHeight * dpr;
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  const g = canvas.getContext("2d");
  g.clearRect(0, 0, w, h);
  const all = lists.flatMap((l) => l.filter(Boolean));
  let lo = Infinity, hi = -Infinity;
  for (const l of all) for (const [, v] of l) { if (v < lo) lo = v; if (v > hi) hi = v; }
  if (!isFinite(lo)) return;
  if (hi - lo < 1e-9) { hi += 1e-3; lo -= 1e-3; }
  const pad = 0.08 * (hi - lo); lo -= pad; hi += pad;
  const t1 = Math.max(lastTime, WINDOW_S), t0 = t1 - WINDOW_S;
  const x = (t) => ((t - t0) / WINDOW_S) * w, y = (v) => h - ((v - lo) / (hi - lo)) * h;
  g.fillStyle = "#666"; g.font = `${11 * dpr}px sans-serif`;
  g.fillText(hi.toPrecision(3), 4, 12 * dpr); g.fillText(lo.toPrecision(3), 4, h - 4);
  g.strokeStyle = "#ddd"; g.beginPath(); g.moveTo(0, y(0)); g.lineTo(w, y(0)); g.stroke();
  lists.forEach((perJoint, k) => perJoint.forEach((l, j) => {
    if (!l || l.length < 2) return;
    g.strokeStyle = COLORS[j % COLORS.length]; g.lineWidth = 1.5 * dpr;
    g.setLineDash(dashed[k] ? [6 * dpr, 4 * dpr] : []);
    g.beginPath();
    for (let i = 0; i < l.length; i++) (i ? g.lineTo : g.moveTo).call(g, x(l[i][0]), y(l[i][1]));
    g.stroke();
  }));
  g.setLineDash([]);
}

function frame() {
  draw($("plot-q"), [series.q, series.qd], [false, true]);
  draw($("plot-e"), [series.e], [false]);
  draw($("plot-tau"), [series.tau], [false]);
  draw($("plot-est"), [series.est], [false]);
  setTimeout(() => requestAnimationFrame(frame), 1000 / FRAMES_PER_S);
}

function connect() {
  let info = {};
  subscriptions.clear();
  channels.clear();
  ws = new WebSocket(`ws://${location.host}/`, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  ws.onopen = () => { $("connection").textContent = "open"; };
  ws.onclose = () => { $("connection").textContent = "closed, retrying"; selectChannel = null; setTimeout(connect, 1000); };
  ws.onmessage = (event) => {
    if (typeof event.data === "string") {
      const m = JSON.parse(event.data);
      if (m.op === "serverInfo") {
        info = m.metadata || {};
        $("robot").textContent = info.robot || "?";
        controllers = (info.controllers || "").split(",").filter(Boolean);
        drawButtons();
      } else if (m.op === "advertise") {
        const subs = [];
        for (const c of m.channels) {
          channels.set(c.id, c);
          if (wanted(c, info)) {
            const id = nextSubscription++;
            subscriptions.set(id, c);
            subs.push({ id, channelId: c.id });
          }
        }
        if (subs.length) ws.send(JSON.stringify({ op: "subscribe", subscriptions: subs }));
      } else if (m.op === "status") {
        log(m.message);
      }
      return;
    }
    const view = new DataView(event.data);
    if (view.getUint8(0) !== 1) return;
    const channel = subscriptions.get(view.getUint32(1, true));
    if (!channel) return;
    try {
      const payload = event.data.slice(13);
      if (channel.encoding === "json") onTracking(JSON.parse(new TextDecoder().decode(payload)));
      else handlers[channel.schemaName](decoders[channel.schemaName](new CdrReader(payload)));
    } catch (e) {
      log("cannot decode " + channel.topic + ": " + e);
    }
  };
}

connect();
requestAnimationFrame(frame);
