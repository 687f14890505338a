// The live view: polls /status, draws /frame.png when a new pass is in,
// and shows the ray tree of a clicked pixel (/explain) over the image.
"use strict";
const $ = (id) => document.getElementById(id);
const frame = $("frame"), overlay = $("overlay");
const ctx = frame.getContext("2d"), octx = overlay.getContext("2d");
let shown = { frame: -1, tonemap: "", exposure: NaN, generation: -1 };
let loading = false, status = null, tree = null, started = false;

function post(path) {
  return fetch(path, { method: "POST", headers: { "X-Prism": "1" } }).then((r) => r.json()).then((j) => {
    if (j.error) { $("saved").textContent = j.error; }
    return j;
  });
}

function seconds(s) {
  if (s === null || s === undefined) return "–";
  if (s < 60) return s.toFixed(1) + " s";
  return Math.floor(s / 60) + " min " + Math.round(s % 60) + " s";
}

function count(n) {
  if (n >= 1e9) return (n / 1e9).toFixed(1) + " G";
  if (n >= 1e6) return (n / 1e6).toFixed(1) + " M";
  if (n >= 1e3) return (n / 1e3).toFixed(1) + " k";
  return n.toFixed(0);
}

function showStatus(s) {
  status = s;
  $("scene").textContent = s.scene;
  $("state").textContent = s.state;
  $("done").textContent = s.done.toFixed(s.done % 1 ? 1 : 0);
  $("total").textContent = s.total;
  $("rays").textContent = count(s.rays_per_s);
  $("elapsed").textContent = seconds(s.elapsed);
  $("eta").textContent = s.state === "rendering" ? seconds(s.eta) : "–";
  $("progress").value = s.total ? s.done / s.total : 0;
  $("pause").textContent = s.state === "paused" ? "resume" : "pause";
  $("pause").disabled = s.state === "complete" || s.state === "failed";
  $("error").hidden = !s.error;
  $("error").textContent = s.error || "";
  if (!started) {
    started = true;
    $("spp").value = s.spp;
    $("max-depth").value = s.max_depth;
    $("tonemap").value = s.tonemap;
    $("exposure").value = s.exposure;
    $("exposure-value").textContent = s.exposure;
    const sel = $("integrator");
    for (const name of s.integrators) {
      const o = document.createElement("option");
      o.textContent = name;
      sel.appendChild(o);
    }
    sel.value = s.integrator;
  }
  if (frame.width !== s.width || frame.height !== s.height) {
    // Keep the last image until the new one comes (a resize is a new scene).
    frame.width = overlay.width = s.width;
    frame.height = overlay.height = s.height;
    shown.frame = -1;
  }
  if (s.generation !== shown.generation) {
    shown.generation = s.generation;
    if (tree) explain(tree.pixel[0], tree.pixel[1]);
  }
  refresh();
}

function refresh() {
  if (!status || loading || status.frame === 0) return;
  const tonemap = $("tonemap").value, exposure = parseFloat($("exposure").value);
  if (status.frame === shown.frame && tonemap === shown.tonemap && exposure === shown.exposure) return;
  loading = true;
  const want = { frame: status.frame, tonemap, exposure };
  const img = new Image();
  // Drawn only once decoded, over the last one: no flicker.
  img.onload = () => {
    if (img.width === frame.width && img.height === frame.height) ctx.drawImage(img, 0, 0);
    Object.assign(shown, want);
    frame.dataset.frame = want.frame;
    loading = false;
    refresh();
  };
  img.onerror = () => { loading = false; };
  img.src = `frame.png?tonemap=${tonemap}&exposure=${exposure}&v=${want.frame}`;
}

function poll() {
  fetch("status").then((r) => r.json()).then(showStatus).catch(() => {
    $("state").textContent = "server gone";
  }).finally(() => setTimeout(poll, 200));
}

function pixelOf(ev) {
  const r = frame.getBoundingClientRect();
  const x = Math.floor((ev.clientX - r.left) / r.width * frame.width);
  const y = Math.floor((ev.clientY - r.top) / r.height * frame.height);
  return [Math.min(Math.max(x, 0), frame.width - 1), Math.min(Math.max(y, 0), frame.height - 1)];
}

let hoverBusy = false, hoverNext = null;
function hover(x, y) {
  if (hoverBusy) { hoverNext = [x, y]; return; }
  hoverBusy = true;
  fetch(`pixel?x=${x}&y=${y}`).then((r) => r.json()).then((j) => {
    if (j.rgb) $("hover").textContent = `pixel ${x},${y}: linear RGB (${j.rgb.map((v) => v.toFixed(4)).join(", ")}) at ${j.spp} spp`;
  }).finally(() => {
    hoverBusy = false;
    if (hoverNext) { const [a, b] = hoverNext; hoverNext = null; hover(a, b); }
  });
}

const v3 = (v) => "(" + v.map((c) => c.toFixed(3)).join(", ") + ")";

function nodeHtml(n) {
  const d = document.createElement("details");
  d.open = true;
  d.className = n.kind;
  const s = document.createElement("summary");
  const what = n.hit ? `hits ${n.hit.name ? '"' + n.hit.name + '" ' : ""}(${n.hit.shape} #${n.hit.object}), material #${n.hit.material}, t = ${n.hit.t.toFixed(3)}` : "hits nothing";
  s.textContent = `[${n.depth}] ${n.kind} ray, weight ${v3(n.weight)}: ${what}`;
  d.appendChild(s);
  const line = (text, cls) => {
    const p = document.createElement("div");
    p.textContent = text;
    if (cls) p.className = cls;
    d.appendChild(p);
  };
  line(`origin ${v3(n.origin)}, direction ${v3(n.dir)}`);
  if (n.hit) {
    line(`point ${v3(n.hit.point)}, normal ${v3(n.hit.normal)}, from ${n.hit.inside ? "inside" : "outside"}`);
    for (const sh of n.shadows) {
      const at = sh.dist === null ? "at infinity" : `at distance ${sh.dist.toFixed(3)}`;
      line(`shadow ray to light ${sh.light} (${sh.kind} ${at}): n·l = ${sh.cos.toFixed(3)}, ` +
        (sh.visible ? `visible, adds ${v3(sh.contribution)}` : "blocked, adds nothing"), sh.visible ? "shadow" : "shadow blocked");
    }
    line(`local colour ${v3(n.local)}`);
  }
  line(`stop: ${n.stop}`, "stop");
  for (const c of n.children) d.appendChild(nodeHtml(c));
  line(`returns ${v3(n.radiance)}`);
  return d;
}

const colours = { primary: "#fd6", reflected: "#6df", refracted: "#d8f" };
function drawTree() {
  octx.clearRect(0, 0, overlay.width, overlay.height);
  if (!tree) return;
  const [px, py] = tree.pixel;
  const walk = (n, from) => {
    octx.strokeStyle = colours[n.kind];
    octx.fillStyle = colours[n.kind];
    octx.lineWidth = Math.max(1, overlay.width / 400);
    const to = n.hit && n.hit.px;
    if (from && to) {
      octx.beginPath();
      octx.moveTo(from[0], from[1]);
      octx.lineTo(to[0], to[1]);
      octx.stroke();
    }
    if (to) {
      octx.beginPath();
      octx.arc(to[0], to[1], octx.lineWidth * 3, 0, 2 * Math.PI);
      octx.fill();
    }
    for (const c of n.children) walk(c, to || from);
  };
  walk(tree.root, [px + 0.5, py + 0.5]);
  octx.strokeStyle = "#fff";
  octx.strokeRect(px - 2, py - 2, 5, 5);
}

function explain(x, y) {
  fetch(`explain?x=${x}&y=${y}`).then((r) => r.json()).then((j) => {
    const t = $("tree");
    t.textContent = "";
    if (j.error) { t.textContent = j.error; return; }
    tree = j;
    $("tree-pixel").textContent = `of pixel ${x},${y}`;
    if (j.note) {
      const p = document.createElement("div");
      p.textContent = "note: " + j.note;
      t.appendChild(p);
    }
    t.appendChild(nodeHtml(j.root));
    const p = document.createElement("div");
    p.textContent = `${j.rays} rays traced; integrator ${j.integrator}, max depth ${j.max_depth}`;
    t.appendChild(p);
    drawTree();
  });
}

frame.addEventListener("mousemove", (ev) => { const [x, y] = pixelOf(ev); hover(x, y); });
frame.addEventListener("click", (ev) => { const [x, y] = pixelOf(ev); explain(x, y); });
$("exposure").addEventListener("input", () => { $("exposure-value").textContent = $("exposure").value; refresh(); });
$("tonemap").addEventListener("change", refresh);
$("pause").addEventListener("click", () => post(status && status.state === "paused" ? "resume" : "pause").then(showStatusIfOk));
$("restart").addEventListener("click", () => {
  const q = `spp=${$("spp").value}&max_depth=${$("max-depth").value}&integrator=${$("integrator").value}`;
  post("restart?" + q).then(showStatusIfOk);
});
const saveQuery = () => `tonemap=${$("tonemap").value}&exposure=${$("exposure").value}`;
$("save").addEventListener("click", () => post("save?" + saveQuery()).then((j) => { if (j.wrote) $("saved").textContent = "wrote " + j.wrote; }));
$("checkpoint").addEventListener("click", () => post("checkpoint?" + saveQuery()).then((j) => { if (j.wrote) $("saved").textContent = "wrote " + j.wrote; }));
function showStatusIfOk(j) { if (!j.error) showStatus(j); }
poll();
