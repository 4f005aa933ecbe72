// The teaching viewer's page: HTML controls around the engine (staples.js / .wasm,
// web/bindings.cpp) and Chart.js plots. Physics runs inside each animation frame for a
// fixed wall-time budget, so that a large system lowers the step rate, not the page's
// responsiveness. docs/web.md describes the page.
"use strict";

// Physics per animation frame: 8 ms, or up to 40 % of the time between frames when the
// browser delivers frames slowly (a busy machine, a software GPU), at most 20 ms, so that
// input is still answered within a frame and the steps per second do not collapse.
const PHYSICS_BUDGET_MS = 8;
const PHYSICS_BUDGET_MAX_MS = 20;
const PLOT_INTERVAL_MS = 250;    // how often the plots are redrawn
const MAX_POINTS = 1500;         // plotted samples per curve (older ones are thinned)

const $ = (id) => document.getElementById(id);

const staples = {
  ready: false,
  frames: 0,
  fps: 0,
  stepsPerSecond: 0,
  firstFrameMs: null,
  status: null,
  errors: [],
  messages: [],
};
window.staples = staples;

function showMessage(text) {
  $("message").textContent = text;
  if (text) staples.messages.push(text);
}

// The engine's message for an override names the key ("--set: stage.0.rate: ..."): name
// the field instead, keeping the engine's words.
const FIELD_OF_KEY = {
  "system.N": "N", "system.A": "A", "system.phi0": "φ₀", "system.seed": "seed",
  "stage.0.rate": "rate", "stage.0.until_phi": "target φ",
};
function explain(message, rateField) {
  let text = message.replace(/^--set:\s*/, "");
  for (const [key, field] of Object.entries(FIELD_OF_KEY)) {
    if (text.startsWith(key + ":")) {
      const name = key === "stage.0.rate" ? rateField : field;
      return `${name}: ${text.slice(key.length + 1).trim()} (nothing was changed)`;
    }
  }
  return `${text} (nothing was changed)`;
}

function download(name, blob) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

// ---- plots ----
function lineChart(canvas, datasets, xTitle, yAxes) {
  const scales = { x: { type: "linear", title: { display: true, text: xTitle } } };
  for (const [id, axis] of Object.entries(yAxes)) scales[id] = axis;
  return new Chart(canvas, {
    type: "line",
    data: { datasets },
    options: {
      animation: false, parsing: false, normalized: true, responsive: false,
      elements: { point: { radius: 0 }, line: { borderWidth: 1.5 } },
      plugins: { legend: { labels: { boxWidth: 12 } } },
      scales,
    },
  });
}

function makePlots() {
  const compress = lineChart($("plot-compress"), [
    { label: "p", data: [], borderColor: "#1f77b4", yAxisID: "y" },
    { label: "⟨z⟩", data: [], borderColor: "#2ca02c", yAxisID: "z" },
    { label: "z = 6", data: [], borderColor: "#d62728", borderDash: [4, 3], yAxisID: "z" },
  ], "φ", {
    y: { type: "linear", position: "left", title: { display: true, text: "p" } },
    z: { type: "linear", position: "right", title: { display: true, text: "⟨z⟩" }, grid: { drawOnChartArea: false } },
  });
  const shear = lineChart($("plot-shear"), [
    { label: "ω̄/γ̇", data: [], borderColor: "#9467bd" },
    { label: "½", data: [], borderColor: "#d62728", borderDash: [4, 3] },
    { label: "isolated ½√(1−C²)", data: [], borderColor: "#ff7f0e", borderDash: [2, 2] },
  ], "strain γ", { y: { type: "linear", title: { display: true, text: "ω̄/γ̇" } } });
  const theta = new Chart($("plot-theta"), {
    type: "bar",
    data: {
      labels: [],
      datasets: [
        { type: "line", label: "isolated staple", data: [], borderColor: "#d62728", pointRadius: 0, borderWidth: 1.5 },
        { type: "bar", label: "P(θ)", data: [], backgroundColor: "#7fa7d0", barPercentage: 1.0, categoryPercentage: 1.0 },
      ],
    },
    options: {
      animation: false, responsive: false,
      scales: { x: { title: { display: true, text: "θ (degrees)" }, ticks: { maxTicksLimit: 7 } },
                y: { beginAtZero: true, title: { display: true, text: "P(θ)" } } },
      plugins: { legend: { labels: { boxWidth: 12 } } },
    },
  });
  return { compress, shear, theta };
}

function thin(points) {
  if (points.length <= MAX_POINTS) return;
  const kept = [];
  for (let k = 0; k < points.length; k += 2) kept.push(points[k]);
  points.length = 0;
  points.push(...kept);
}

// ---- the page ----
async function main() {
  const t0 = performance.now();
  let Module;
  try {
    Module = await createStaples({ canvas: $("scene"), printErr: (text) => console.warn(text) });
  } catch (e) {
    showMessage("The engine did not load: " + e);
    throw e;
  }
  let page;
  try {
    page = new Module.Page("#scene");
  } catch (e) {
    showMessage("This page needs WebGL2: " + (e.message || e));
    throw e;
  }
  staples.page = page;
  staples.module = Module;
  $("version").textContent = "engine " + Module.version() + " · WebAssembly, scalar pair kernel, one thread";

  const presets = JSON.parse(Module.presets());
  staples.presets = presets;
  for (const [k, p] of presets.entries()) {
    const option = document.createElement("option");
    option.value = String(k);
    option.textContent = p.title;
    $("preset").appendChild(option);
  }

  const plots = makePlots();
  const samples = { p: [], z: [], ratio: [] };
  let lastPlot = 0;
  let paused = false;
  let stepRequests = 0;
  let timeBudget = 0;

  function clearSamples() {
    samples.p.length = 0; samples.z.length = 0; samples.ratio.length = 0;
  }

  // Shows the scene's settings in the fields.
  function showScene() {
    const info = JSON.parse(page.sceneInfo());
    staples.scene = info;
    $("description").textContent = info.description || info.title;
    $("N").value = info.N; $("A").value = info.A; $("phi0").value = info.phi0; $("seed").value = info.seed;
    $("color").value = info.color;
    $("contacts").checked = info.contacts;
    const first = info.stages[0];
    if (first) {
      const drive = first.protocol === "compress" ? (first.rate < 0 ? "decompress" : "compress") : first.protocol;
      $("drive").value = drive;
      if (first.protocol === "compress") {
        setRate("epsilon", Math.abs(first.rate));
        if (first.until_phi !== undefined) $("target").value = first.until_phi;
      } else if (first.protocol === "shear") {
        setRate("gamma", first.rate);
      }
    }
  }
  function setRate(id, value) {
    $(id).value = String(value);
    if (value > 0) $(id + "-slider").value = String(Math.log10(value));
  }
  function applyStyle() {
    const message = page.setStyle($("color").value, $("contacts").checked, $("overlay").checked);
    if (message) showMessage(message);
  }

  function loadPreset(k) {
    const p = presets[k];
    const message = page.loadScene(p.text, p.file);
    if (message) { showMessage(message); return; }
    showMessage("");
    clearSamples();
    showScene();
    applyStyle();
  }
  staples.loadScene = (text, name) => {
    const message = page.loadScene(text, name || "scene.toml");
    if (!message) { clearSamples(); showScene(); applyStyle(); }
    return message;
  };

  function reset() {
    const overrides = [["N", "system.N"], ["A", "system.A"], ["phi0", "system.phi0"], ["seed", "system.seed"]]
      .map(([id, key]) => `${key}=${$(id).value.trim()}`);
    const message = page.reset(JSON.stringify(overrides));
    if (message) { showMessage(explain(message, "rate")); return false; }
    showMessage("");
    clearSamples();
    return true;
  }
  function applyDrive() {
    const drive = $("drive").value;
    const rateField = drive === "shear" ? "γ̇" : "ε";
    const rate = drive === "shear" ? $("gamma").value.trim() : $("epsilon").value.trim();
    const message = page.setDrive(drive, rate, $("target").value.trim());
    if (message) { showMessage(explain(message, rateField)); return false; }
    showMessage("");
    return true;
  }
  staples.reset = reset;
  staples.applyDrive = applyDrive;

  $("preset").addEventListener("change", () => loadPreset(Number($("preset").value)));
  $("reset").addEventListener("click", reset);
  for (const id of ["N", "A", "phi0", "seed"])
    $(id).addEventListener("keydown", (e) => { if (e.key === "Enter") reset(); });
  $("apply").addEventListener("click", applyDrive);
  $("drive").addEventListener("change", applyDrive);
  for (const id of ["target", "epsilon", "gamma"])
    $(id).addEventListener("keydown", (e) => { if (e.key === "Enter") applyDrive(); });
  for (const id of ["epsilon", "gamma"]) {
    $(id + "-slider").addEventListener("input", () => {
      $(id).value = Number(Math.pow(10, Number($(id + "-slider").value)).toPrecision(3)).toString();
    });
    $(id + "-slider").addEventListener("change", applyDrive);
  }
  $("pause").addEventListener("click", () => {
    paused = !paused;
    $("pause").textContent = paused ? "Run" : "Pause";
    $("pause").setAttribute("aria-pressed", String(paused));
  });
  $("step").addEventListener("click", () => { stepRequests += 1; });
  for (const id of ["color", "contacts", "overlay"]) $(id).addEventListener("change", applyStyle);
  staples.setPaused = (value) => { if (paused !== value) $("pause").click(); };

  $("save-xyz").addEventListener("click", () =>
    download("staples-state.xyz", new Blob([page.stateXyz()], { type: "text/plain" })));
  $("save-toml").addEventListener("click", () =>
    download("staples-scene.toml", new Blob([page.sceneToml()], { type: "application/toml" })));
  $("save-png").addEventListener("click", () =>
    $("scene").toBlob((blob) => download("staples.png", blob), "image/png"));

  loadPreset(0);

  // Counters of the page itself: frames and steps over the last second.
  let windowStart = performance.now(), windowFrames = 0, windowSteps = 0;
  let lastTime = performance.now();

  function updatePlots(status, stats) {
    samples.p.push({ x: status.phi, y: status.p });
    samples.z.push({ x: status.phi, y: status.z });
    if (status.shear_rate !== 0) samples.ratio.push({ x: Math.abs(status.strain), y: status.rotation_ratio });
    thin(samples.p); thin(samples.z); thin(samples.ratio);
    const c = plots.compress;
    c.data.datasets[0].data = samples.p;
    c.data.datasets[1].data = samples.z;
    const phis = samples.p.map((s) => s.x);
    const lo = Math.min(...phis), hi = Math.max(...phis);
    c.data.datasets[2].data = phis.length ? [{ x: lo, y: 6 }, { x: hi, y: 6 }] : [];
    c.update("none");
    const s = plots.shear;
    s.data.datasets[0].data = samples.ratio;
    const strains = samples.ratio.map((q) => q.x);
    const a = strains.length ? Math.min(...strains) : 0, b = strains.length ? Math.max(...strains) : 1;
    s.data.datasets[1].data = [{ x: a, y: 0.5 }, { x: b, y: 0.5 }];
    s.data.datasets[2].data = [{ x: a, y: stats.isolated_ratio }, { x: b, y: stats.isolated_ratio }];
    s.update("none");
    const t = plots.theta;
    const bins = stats.density.length;
    t.data.labels = stats.density.map((_, k) => ((k + 0.5) * 360 / bins).toFixed(0));
    t.data.datasets[1].data = stats.density;
    // The isolated staple: P(theta) = omega-bar / (2 pi gamma-dot f(theta)), f = (1 - C cos 2 theta) / 2.
    const C = stats.anisotropy;
    t.data.datasets[0].data = stats.density.map((_, k) => {
      const th = (k + 0.5) * 2 * Math.PI / bins;
      return stats.isolated_ratio / (2 * Math.PI * 0.5 * (1 - C * Math.cos(2 * th)));
    });
    t.update("none");
  }

  let frameInterval = 16.7;  // ms between animation frames, smoothed
  function frame(now) {
    const wall = Math.max(0, now - lastTime) / 1000;
    lastTime = now;
    frameInterval = 0.8 * frameInterval + 0.2 * Math.min(1000, wall * 1000);
    let steps = 0;
    try {
      const speed = Number($("speed").value);
      if (!paused) {
        let maxTime = 0;
        if (speed > 0) {
          timeBudget = Math.min(timeBudget + speed * wall, speed * 0.1);
          maxTime = Math.max(timeBudget, 1e-300);
        }
        const before = performance.now();
        const budget = Math.min(PHYSICS_BUDGET_MAX_MS, Math.max(PHYSICS_BUDGET_MS, 0.4 * frameInterval));
        steps = page.advance(budget, 1e12, maxTime);
        staples.physicsBudgetMs = budget;
        staples.physicsMs = performance.now() - before;
      } else if (stepRequests > 0) {
        steps = page.advance(1e9, stepRequests, 0);
        stepRequests = 0;
      }
      const canvas = $("scene");
      const dpr = window.devicePixelRatio || 1;
      const size = Math.max(64, Math.round(canvas.clientWidth * dpr)) & ~1;
      if (canvas.width !== size || canvas.height !== size) { canvas.width = size; canvas.height = size; }
      const drawStart = performance.now();
      const status = JSON.parse(page.draw(canvas.width, canvas.height));
      staples.drawMs = performance.now() - drawStart;
      // The simulated time the steps took comes off the time budget.
      if (!paused && Number($("speed").value) > 0 && staples.status) timeBudget -= status.t - staples.status.t;
      staples.status = status;
      if (status.draw_error) showMessage("drawing: " + status.draw_error);
      if (status.error) showMessage("the simulation stopped: " + status.error + " (change a setting or Reset)");
      staples.frames += 1;
      windowFrames += 1;
      windowSteps += steps;
      if (staples.firstFrameMs === null) staples.firstFrameMs = performance.now() - t0;
      if (now - windowStart >= 1000) {
        staples.fps = windowFrames * 1000 / (now - windowStart);
        staples.stepsPerSecond = windowSteps * 1000 / (now - windowStart);
        windowStart = now; windowFrames = 0; windowSteps = 0;
      }
      $("status").textContent =
        `N = ${status.N}   t = ${status.t.toFixed(2)}   φ = ${status.phi.toFixed(4)}   γ = ${status.strain.toFixed(3)}   ` +
        `p = ${status.p.toExponential(3)}   ⟨z⟩ = ${status.z.toFixed(3)}   ${status.drive}` +
        (status.stages_done ? " (stages done)" : `   stage ${status.stage + 1} of ${status.stages}`);
      $("counters").textContent =
        `${staples.fps.toFixed(1)} frames/s   ${staples.stepsPerSecond.toFixed(0)} steps/s\n` +
        `step ${status.steps}   dt = ${status.dt}\nfirst frame after ${staples.firstFrameMs.toFixed(0)} ms`;
      if (now - lastPlot >= PLOT_INTERVAL_MS) {
        lastPlot = now;
        const plotStart = performance.now();
        updatePlots(status, JSON.parse(page.statistics()));
        staples.plotMs = performance.now() - plotStart;
      }
    } catch (e) {
      staples.errors.push(String(e));
      showMessage("page error: " + (e.message || e));
    }
    requestAnimationFrame(frame);
  }
  staples.ready = true;
  requestAnimationFrame(frame);
}

main();
