// The page of `hil monitor --http`: polls /api/all once a second and redraws
// the tables (same figures as the terminal view) and the charts (uPlot, from
// tools/web/node_modules, served by the monitor; absent -> tables only).
"use strict";

const POLL_MS = 1000;
const haveCharts = typeof window.uPlot === "function";
const charts = {};
let updates = 0;

function $(id) { return document.getElementById(id); }

function fmtUs(v) {
  if (v === null || v === undefined) return "–";
  if (v < 1000) return v.toFixed(0) + " µs";
  if (v < 1e6) return (v / 1000).toFixed(2) + " ms";
  return (v / 1e6).toFixed(2) + " s";
}
function fmtNum(v, d = 0) { return v === null || v === undefined ? "–" : Number(v).toFixed(d); }
// " (future_frame 3, non_finite 1)" when inputs were rejected, else "".
function rejectedWhy(by) {
  if (!by || Object.keys(by).length === 0) return "";
  return " (" + Object.entries(by).map(([k, n]) => k + " " + n).join(", ") + ")";
}
function esc(s) { return String(s ?? "–").replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c])); }

function table(el, head, rows) {
  const h = "<tr>" + head.map((c) => `<th class="${c.l ? "l" : ""}">${esc(c.t)}</th>`).join("") + "</tr>";
  const b = rows.map((r) => "<tr>" + r.map((c) => `<td class="${c.c || ""}">${c.h !== undefined ? c.h : esc(c.t)}</td>`).join("") + "</tr>").join("");
  el.innerHTML = h + b;
}

function endpoints(list) {
  if (!list || list.length === 0) return "–";
  return list.map((e) => esc(e.process ?? "?") +
    (e.liveliness === "lost" ? ' <b class="bad">LOST</b>' : "")).join(", ");
}

function renderHeader(s) {
  const r = s.rig;
  $("rig").textContent = `rig ${r.name ?? "?"} · ${r.mode ?? "?"} · domain ${r.domain_id} · ${fmtNum(r.rate_hz)} Hz · ` +
    `uptime ${fmtNum(s.uptime_s, 1)} s · snapshot ${s.seq}`;
  const m = s.metrics;
  const badge = (label, v, bad) => `<span class="${bad ? "bad" : "ok"}">${label} ${fmtNum(v)}</span>`;
  $("badges").innerHTML =
    badge("deadline misses", m.deadline_miss, m.deadline_miss > 0) +
    badge("liveliness lost", m.liveliness_lost, m.liveliness_lost > 0) +
    `<span class="${m.processes_alive < m.processes ? "bad" : "ok"}">alive ${m.processes_alive}/${m.processes}</span>` +
    badge("safe state", m.safe_state, m.safe_state > 0) +
    `<span>loop p99 ${m.loop_p99_ms === null ? "–" : m.loop_p99_ms.toFixed(3) + " ms"}</span>`;
}

function renderLoop(s) {
  const l = s.loop;
  const row = (name, p) => `<tr><td>${name}</td><td>p50 ${fmtUs(p.p50_us)}</td><td>p99 ${fmtUs(p.p99_us)}</td>` +
    `<td>max ${fmtUs(p.max_us)}</td><td>n ${p.samples}</td></tr>`;
  $("loop-table").innerHTML = row("window", l.window) + row("since attach", l.total) +
    row("back at a plant-side reader", l.rx_total) +
    `<tr><td>frames</td><td>${l.frames}</td><td>answered ${l.answered}</td><td>unanswered ${l.unanswered}</td><td></td></tr>`;
}

function renderTopics(s) {
  const rows = s.topics.map((t) => {
    const dl = t.deadline_missed;
    const rateBad = t.configured_rate_hz && t.rate_hz < 0.9 * t.configured_rate_hz;
    const lost = t.lost.monitor_gaps + t.lost.monitor_lost;
    return [
      { t: t.key },
      { h: endpoints(t.writers), c: "l" },
      { h: endpoints(t.readers), c: "l" },
      { t: fmtNum(t.rate_hz) + " / " + fmtNum(t.configured_rate_hz), c: rateBad ? "warn" : "" },
      { t: t.deadline_s === null ? "–" : (t.deadline_s * 1000).toFixed(1) + " ms" },
      { t: fmtUs(t.latency_us.p50_us) }, { t: fmtUs(t.latency_us.p99_us) }, { t: fmtUs(t.latency_us.max_us) },
      { t: dl.offered, c: dl.offered > 0 ? "bad" : "" }, { t: dl.requested, c: dl.requested > 0 ? "bad" : "" },
      { t: lost },
      { t: t.liveliness_lost > 0 ? "LOST ×" + t.liveliness_lost : "ok", c: t.liveliness_lost > 0 ? "bad" : "ok" },
    ];
  });
  table($("topics-table"), [
    { t: "topic", l: 1 }, { t: "writers", l: 1 }, { t: "readers", l: 1 }, { t: "rate / configured Hz" }, { t: "deadline" },
    { t: "latency p50" }, { t: "p99" }, { t: "max" }, { t: "dl miss offered" }, { t: "requested" }, { t: "monitor lost" },
    { t: "liveliness" },
  ], rows);
}

function renderProcesses(s) {
  const rows = s.processes.map((p) => {
    const c = p.compute_us;
    const stateCls = p.state === "running" ? "ok" : (p.state === "safe_state" || p.state === "stopped" ? "bad" : "warn");
    return [
      { t: p.name }, { t: p.host ?? "–" }, { t: p.state, c: stateCls },
      { t: p.liveliness + (p.health_stale ? " (health stale)" : ""), c: p.liveliness === "alive" ? "ok" : "bad" },
      { t: fmtNum(p.cycles) }, { t: fmtNum(p.cycle_rate_hz) },
      { t: c ? fmtUs(c.p50_us) : "–" }, { t: c ? fmtUs(c.p99_us) : "–" }, { t: c ? fmtUs(c.max_us) : "–" },
      { t: fmtNum(p.cpu_percent, 1) }, { t: p.rss_bytes === null ? "–" : (p.rss_bytes / 1048576).toFixed(1) },
      { t: p.deadline_missed ? p.deadline_missed.offered + " / " + p.deadline_missed.requested : "–",
        c: p.deadline_missed && (p.deadline_missed.offered + p.deadline_missed.requested) > 0 ? "bad" : "" },
      { t: fmtNum(p.samples_lost) },
      { t: fmtNum(p.rejected_inputs) + rejectedWhy(p.rejected_by_reason), c: p.rejected_inputs > 0 ? "bad" : "" },
      { t: (p.detail ?? "") + (p.detected_by_check && Object.keys(p.detected_by_check).length
          ? " plausibility:" + rejectedWhy(p.detected_by_check) : ""), c: "l" },
    ];
  });
  table($("processes-table"), [
    { t: "process", l: 1 }, { t: "host" }, { t: "state" }, { t: "liveliness" }, { t: "cycles" }, { t: "Hz" },
    { t: "compute p50" }, { t: "p99" }, { t: "max" }, { t: "CPU %" }, { t: "RSS MB" }, { t: "dl miss o / r" },
    { t: "lost" }, { t: "rejected" }, { t: "detail", l: 1 },
  ], rows);
}

// ---- charts -----------------------------------------------------------------

function width(el) { return Math.max(300, el.clientWidth - 4); }

function chart(id, opts, data) {
  const el = $(id);
  const n = data.length > 0 ? data[0].length : 0;
  el.dataset.points = String(n);
  el.dataset.updated = String(updates);
  if (!haveCharts) return;
  if (!charts[id]) {
    charts[id] = new uPlot(Object.assign({ width: width(el), height: 200 }, opts), data, el);
  } else {
    charts[id].setData(data);
  }
}

const palette = ["#2563eb", "#dc2626", "#059669", "#d97706", "#7c3aed", "#0891b2"];

function renderHistogram(s) {
  const h = s.loop.histogram;
  const centers = [];
  const counts = [];
  for (let i = 0; i + 1 < h.edges_us.length; i++) {
    centers.push(Math.log10(Math.sqrt(h.edges_us[i] * h.edges_us[i + 1])));
    counts.push(h.counts[i]);
  }
  chart("chart-hist", {
    title: "histogram since attach (log latency axis)",
    scales: { x: { time: false } },
    axes: [{ values: (u, vals) => vals.map((v) => fmtUs(Math.pow(10, v))), label: "latency" }, { label: "frames" }],
    series: [{}, { label: "frames", stroke: palette[0], fill: "rgba(37,99,235,.35)",
      paths: haveCharts && uPlot.paths && uPlot.paths.bars ? uPlot.paths.bars({ size: [0.9] }) : undefined, points: { show: false } }],
    legend: { show: false },
  }, [centers, counts]);
}

function renderLatency(hist) {
  const t = hist.t_s;
  const toMs = (a) => a.map((v) => (v === null ? null : v / 1000));
  chart("chart-latency", {
    scales: { x: { time: false } },
    axes: [{ label: "monitor uptime [s]" }, { label: "ms" }],
    series: [{}, { label: "p50", stroke: palette[2] }, { label: "p99", stroke: palette[0] },
      { label: "max", stroke: palette[1] }, { label: "rx p99", stroke: palette[4], dash: [4, 4] }],
  }, [t, toMs(hist.loop_p50_us), toMs(hist.loop_p99_us), toMs(hist.loop_max_us), toMs(hist.loop_rx_p99_us)]);
}

// Series of [t, v] pairs on one shared, sorted x axis.
function align(list) {
  const xs = Array.from(new Set(list.flatMap((s) => s.map((p) => p[0])))).sort((a, b) => a - b);
  const idx = new Map(xs.map((x, i) => [x, i]));
  const ys = list.map((s) => {
    const y = new Array(xs.length).fill(null);
    for (const [x, v] of s) y[idx.get(x)] = v;
    return y;
  });
  return [xs, ...ys];
}

function renderSignals(sig) {
  const s = sig.series;
  const axes = (unit) => [{ label: "rig time [s]" }, { label: unit }];
  chart("chart-zs", { scales: { x: { time: false } }, axes: axes("m"), series: [{}, { label: "z_s", stroke: palette[0] }] },
    align([s.z_s_m]));
  chart("chart-force", { scales: { x: { time: false } }, axes: axes("N"), spanGaps: true,
    series: [{}, { label: "f_a", stroke: palette[0], spanGaps: true }, { label: "f_d", stroke: palette[1], spanGaps: true }] },
    align([s.f_a_n, s.f_d_n]));
  chart("chart-isv", { scales: { x: { time: false } }, axes: axes("m"), series: [{}, { label: "i_sv", stroke: palette[2] }] },
    align([s.i_sv_m]));
  chart("chart-gains", { scales: { x: { time: false } }, axes: axes(""),
    series: [{}, ...[1, 2, 3, 4, 5].map((k) => ({ label: "λ" + k, stroke: palette[k - 1], spanGaps: true,
      points: { show: true, size: 4 } }))] },
    align([s.lambda1, s.lambda2, s.lambda3, s.lambda4, s.lambda5]));
}

async function poll() {
  try {
    const res = await fetch("/api/all", { cache: "no-store" });
    if (!res.ok) throw new Error("HTTP " + res.status);
    const all = await res.json();
    $("error").hidden = true;
    const s = all.snapshot;
    if (s && s.schema) {
      updates += 1;
      document.body.dataset.updates = String(updates);
      document.body.dataset.seq = String(s.seq);
      renderHeader(s);
      renderLoop(s);
      renderTopics(s);
      renderProcesses(s);
      renderHistogram(s);
      renderLatency(all.history);
      renderSignals(all.signals);
    }
  } catch (e) {
    $("error").hidden = false;
    $("error").textContent = "no data from the monitor: " + e.message;
  } finally {
    setTimeout(poll, POLL_MS);
  }
}

$("charts-note").hidden = haveCharts;
window.addEventListener("resize", () => {
  for (const [id, c] of Object.entries(charts)) c.setSize({ width: width($(id)), height: 200 });
});
poll();
