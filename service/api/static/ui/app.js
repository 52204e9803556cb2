// The recognition page: it reads the same public API as every client (GET /models,
// GET /samples, POST /recognize, /streams...) and draws one /recognize answer with render();
// a stream's answers are drawn by calling render() again for each one.

const SVG = "http://www.w3.org/2000/svg";
const QDC = ["touch", "near", "medium", "far"];
const HANDS = ["right_hand", "left_hand"];
const JOINTS = ["head", "right_hand", "left_hand", "torso", "right_elbow", "left_elbow"];

const $ = (id) => document.getElementById(id);

// What render() draws besides the answer: the per-frame relations of the demonstration that
// was sent (an answer has its states, not its frames) and the models' weights, read once each.
const state = { relations: null, models: new Map(), samples: new Map() };

// -- the API ---------------------------------------------------------------------------------

class Problem extends Error {
  constructor(status, doc) {
    super(doc.detail || doc.title || `HTTP ${status}`);
    this.status = status;
    this.doc = doc;
  }
}

async function api(path, { body, as = "json", method } = {}) {
  const headers = {};
  const key = $("key").value.trim();
  if (key) headers["X-API-Key"] = key;
  const init = { headers, method: method ?? (body === undefined ? "GET" : "POST") };
  if (body !== undefined) {
    headers["Content-Type"] = "application/json";
    init.body = JSON.stringify(body);
  }
  const response = await fetch(path, init);
  if (!response.ok) {
    const text = await response.text();
    let doc;
    try {
      doc = JSON.parse(text);
    } catch {
      doc = { title: response.statusText, detail: text };
    }
    throw new Problem(response.status, doc);
  }
  if (response.status === 204) return null;
  return as === "blob" ? response.blob() : response.json();
}

function showProblem(error) {
  const box = $("problem");
  box.replaceChildren();
  if (error instanceof Problem) {
    const { doc, status } = error;
    box.append(el("strong", {}, `${doc.title || "Error"} (${status})`), el("p", {}, doc.detail));
    if (doc.errors?.length) {
      box.append(el("ul", {}, ...doc.errors.map((e) => el("li", {}, el("code", {}, e.field), `: ${e.reason}`))));
    }
    if (doc.known?.length) box.append(el("p", {}, `Known: ${doc.known.join(", ")}`));
    if (status === 401) $("key").focus();
  } else {
    box.append(el("strong", {}, "Error"), el("p", {}, String(error.message || error)));
  }
  box.hidden = false;
}

// A recognition or a stream that failed: the answer drawn before is another demonstration's
// (or this one's, unfinished), so it goes with the status and only the problem is left.
function failed(error) {
  $("status").textContent = "";
  $("result").hidden = true;
  showProblem(error);
}

// -- small DOM and SVG helpers ---------------------------------------------------------------

function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  node.append(...children.filter((c) => c !== null && c !== undefined));
  return node;
}

function svg(tag, attrs = {}, ...children) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  node.append(...children);
  return node;
}

function titled(node, text) {
  node.append(svg("title", {}, text));
  return node;
}

// The text that fits in a band ``width`` units wide (about 5.6 units a character at 10px);
// the band's tooltip has all of it.
function fit(text, width) {
  const n = Math.floor((width - 6) / 5.6);
  if (n >= text.length) return text;
  return n >= 4 ? `${text.slice(0, n - 1)}…` : "";
}

const fmt = (x, digits = 3) => (Math.abs(x) >= 1e-3 || x === 0 ? x.toFixed(digits) : x.toExponential(1));

// A stable colour per name (actions, affordances), from a small palette readable behind black text.
const PALETTE = ["#a6cee3", "#b2df8a", "#fdbf6f", "#cab2d6", "#fb9a99", "#ffff99", "#8dd3c7",
  "#bebada", "#80b1d3", "#fccde5", "#d9d9d9", "#ccebc5", "#ffed6f"];
function colour(name) {
  if (name === "null" || name === "stationary") return "#eeeeee";
  let h = 0;
  for (const c of name) h = (h * 31 + c.charCodeAt(0)) >>> 0;
  return PALETTE[h % PALETTE.length];
}

// -- drawing one recognition -----------------------------------------------------------------

export function render(recognition) {
  $("result").hidden = false;
  renderVerdict(recognition);
  renderRanking(recognition);
  renderTimeline(recognition.trajectory, state.relations);
  renderDrivers(recognition);
  renderWeights(recognition);
}

function renderVerdict(r) {
  const decided = r.decided
    ? el("span", { class: "badge decided" }, "decided")
    : el("span", { class: "badge undecided" }, "undecided");
  const sure = r.confidence == null
    ? "no calibrated confidence"
    : `confidence ${r.confidence.toFixed(2)}`;
  const box = el("div", { class: "verdict", "data-intent": r.intent },
    el("span", { class: "intent" }, r.intent), decided,
    el("span", { class: "confidence" }, sure));
  if (!r.decided && r.undecided) box.append(el("p", { class: "reason" }, `Why: ${r.undecided}`));
  const facts = [`demonstration ${r.demonstration_id}`, `model ${r.model} (${r.model_level} level)`,
    `method ${r.method}`, `recognised at the ${r.level} level`];
  if (r.labelled_intent) facts.push(`its own label: ${r.labelled_intent} (never used)`);
  if (r.timing) facts.push(`${Math.round(r.timing.total_ms)} ms`);
  box.append(el("p", { class: "facts" }, facts.join(" · ")));
  $("verdict").replaceChildren(box);
  $("warnings").replaceChildren(...(r.warnings || []).map((w) => el("p", { class: "warning" }, `Repaired: ${w}`)));
}

function renderRanking(r) {
  const top = Math.max(...r.ranking.map((x) => Math.abs(x.score)), 1e-12);
  const tiedWith = new Map(r.ties.flatMap((group) => group.map((i) => [i, group])));
  const rows = r.ranking.map((x) => {
    const group = tiedWith.get(x.intent);
    const bar = el("div", { class: "bar" + (r.best.includes(x.intent) ? " best" : "") });
    bar.style.width = `${Math.max(0.5, (100 * Math.abs(x.score)) / top)}%`;
    return el("div", { class: "rank-row", "data-intent": x.intent, "data-rank": String(x.rank) },
      el("span", { class: "rank" }, `${x.rank}.`),
      el("span", { class: "name" }, x.intent),
      el("span", { class: "track" }, bar),
      el("span", { class: "score" }, fmt(x.score)),
      group ? el("span", { class: "tie", title: `tied with ${group.filter((i) => i !== x.intent).join(", ")}` }, "tie") : null);
  });
  $("ranking").replaceChildren(...rows);
}

// The per-frame relations of a demonstration: from its relations, or (metric frames only)
// as the State advice abstracts them.
async function relationsOf(demo) {
  if (demo.relations?.length) return demo.relations;
  if (!demo.frames?.length) return null;
  const objects = Object.fromEntries(demo.objects.map((o) => [o.id, o.type]));
  const answer = await api("/advice/state", { body: { objects, frames: demo.frames, units: demo.units || "m" } });
  return answer.relations;
}

// The pairs drawn under the symbolic level: each involving an object, hands first.
function pairRows(relations) {
  const keys = new Set();
  for (const f of relations) for (const k of Object.keys(f.pairs)) keys.add(k);
  const order = (k) => {
    const [a, b] = k.split("|");
    const joint = [a, b].find((p) => JOINTS.includes(p));
    if (!joint) return 9; // object to object
    return HANDS.includes(joint) ? HANDS.indexOf(joint) : 2 + JOINTS.indexOf(joint);
  };
  return [...keys]
    .filter((k) => k.split("|").some((p) => !JOINTS.includes(p)))
    .sort((a, b) => order(a) - order(b) || a.localeCompare(b));
}

function renderTimeline(trajectory, relations) {
  const steps = trajectory.steps;
  if (!steps.length && !relations) {
    const why = trajectory.untouched?.length ? `: no hand handles ${trajectory.untouched.join(", ")}` : "";
    $("timeline").replaceChildren(el("p", { class: "note" }, `No state to draw${why}.`));
    return;
  }
  const objects = Object.keys(trajectory.objects);
  const pairs = relations ? pairRows(relations) : [];
  const frames = steps.flatMap((s) => [s.start, s.end]).concat(relations ? relations.map((f) => f.frame) : []);
  const first = Math.min(...frames);
  const last = Math.max(...frames);
  const W = 1000, LEFT = 170, ROW = 26, GAP = 10;
  const x = (frame) => LEFT + ((frame - first) / Math.max(1, last + 1 - first)) * (W - LEFT);
  const bandRows = 1 + objects.length;
  const H = ROW * bandRows + (pairs.length ? GAP + ROW * 0.8 * pairs.length : 0) + 24;
  const root = svg("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", class: "timeline-svg",
    "aria-label": `${steps.length} states over frames ${first} to ${last}` });

  const label = (y, text) => root.append(svg("text", { x: 4, y: y + ROW / 2 + 4, class: "row-label" }, text));
  label(0, "action");
  objects.forEach((o, i) => label(ROW * (i + 1), `${o} (${trajectory.objects[o]})`));

  steps.forEach((s, n) => {
    const x0 = x(s.start), w = Math.max(1, x(s.end + 1) - x0);
    const band = svg("g", { class: "step", "data-step": String(n), "data-action": s.action });
    const p = s.action_marginals?.[s.action];
    const actionText = p === undefined ? s.action : `${s.action} ${Math.round(100 * p)}%`;
    band.append(titled(svg("rect", { x: x0, y: 0, width: w, height: ROW - 2, fill: colour(s.action), class: "band" }),
      `frames ${s.start}-${s.end}: ${actionText} (${s.source})`));
    band.append(svg("text", { x: x0 + 3, y: ROW / 2 + 4, class: "band-text" }, fit(actionText, w)));
    objects.forEach((o, i) => {
      const aff = s.affordances[o];
      if (!aff) return;
      const q = s.affordance_marginals?.[o]?.[aff];
      const text = s.source === "label" ? `${aff} (label)` : `${aff} ${q === undefined ? "" : Math.round(100 * q) + "%"}`;
      const y = ROW * (i + 1);
      band.append(titled(svg("rect", { x: x0, y, width: w, height: ROW - 2, fill: colour(aff), class: "affordance" }),
        `${o}, frames ${s.start}-${s.end}: ${text}`));
      band.append(svg("text", { x: x0 + 3, y: y + ROW / 2 + 4, class: "band-text" }, fit(text, w)));
    });
    root.append(band);
  });

  if (pairs.length) {
    const top = ROW * bandRows + GAP, h = ROW * 0.8;
    pairs.forEach((pair, i) => {
      const y = top + i * h;
      root.append(svg("text", { x: 4, y: y + h / 2 + 4, class: "row-label" }, pair.replace("|", " – ")));
      const row = svg("g", { class: "relation-row", "data-pair": pair });
      // consecutive frames with one relation are drawn as one cell (a run)
      let run = null;
      const flush = (end) => {
        if (!run) return;
        row.append(titled(svg("rect", { x: x(run.start), y, width: Math.max(0.5, x(end + 1) - x(run.start)),
          height: h - 2, class: `qdc qdc-${run.value}` }), `${pair}, frames ${run.start}-${end}: ${run.value}`));
      };
      let previous = null;
      for (const f of relations) {
        const value = f.pairs[pair];
        if (!run || value !== run.value) {
          flush(previous ?? f.frame);
          run = value ? { start: f.frame, value } : null;
        }
        previous = f.frame;
      }
      flush(previous);
      root.append(row);
    });
    // where the states were cut, across the relation rows
    for (const s of steps.slice(1)) {
      root.append(svg("line", { x1: x(s.start), x2: x(s.start), y1: 0, y2: top + pairs.length * h, class: "cut" }));
    }
  }
  const axisY = H - 6;
  for (const frame of [first, Math.round((first + last) / 2), last]) {
    root.append(svg("text", { x: x(frame), y: axisY, class: "axis", "text-anchor": frame === first ? "start" : frame === last ? "end" : "middle" }, `frame ${frame}`));
  }
  const legend = el("p", { class: "legend" }, ...QDC.map((q) => el("span", {}, el("i", { class: `swatch qdc-${q}` }), q)));
  const notes = [];
  if (!relations) notes.push(el("p", { class: "note" }, "This demonstration has labelled segments only: no per-frame relations to draw."));
  if (trajectory.untouched?.length) notes.push(el("p", { class: "note" }, `Untouched, left out of the states: ${trajectory.untouched.join(", ")}`));
  $("timeline").replaceChildren(root, pairs.length ? legend : "", ...notes);
}

function renderDrivers(r) {
  if (!r.drivers.length) {
    $("drivers").replaceChildren(el("p", { class: "note" }, "No feature drove the decision."));
    return;
  }
  const top = Math.max(...r.drivers.map((d) => Math.abs(d.contribution)), 1e-12);
  const rows = r.drivers.map((d) => {
    const bar = el("div", { class: "bar " + (d.contribution < 0 ? "negative" : "positive") });
    bar.style.width = `${(50 * Math.abs(d.contribution)) / top}%`;
    return el("div", { class: "driver-row" }, el("code", {}, d.feature), el("span", { class: "signed" }, bar),
      el("span", { class: "score" }, fmt(d.contribution)));
  });
  const what = r.method === "likelihood"
    ? "how often the demonstration activates the feature, times the first intent's reward weight less the second's"
    : "the feature's share of the first intent's score (its local priority times the criterion's weight)";
  $("drivers").replaceChildren(el("p", { class: "note" }, `Contribution: ${what}. Key object: ${r.key_object ?? "none"}.`), ...rows);
}

async function modelDetail(id) {
  if (!state.models.has(id)) state.models.set(id, api(`/models/${encodeURIComponent(id)}`));
  return state.models.get(id);
}

async function renderWeights(r) {
  const box = $("weights");
  if (!r.reward_weights) { // a stream's answers rank without fitting the demonstration's own
    box.replaceChildren(el("p", { class: "note" }, "The demonstration's own reward weights are fitted for a whole recognition (explain), not for a stream's answers."));
    return;
  }
  let winner = {};
  try {
    const detail = await modelDetail(r.model);
    winner = detail.levels[r.model_level]?.weights[r.intent] ?? {};
  } catch (error) {
    box.replaceChildren(el("p", { class: "note" }, `The model's weights could not be read: ${error.message}`));
    return;
  }
  const own = r.reward_weights;
  const drivers = new Set(r.drivers.map((d) => d.feature));
  // The features whose weight is not the demonstration's most common one (that of the
  // features it never activates, in practice) and the drivers: the others would be hundreds
  // of equal bars.
  const counts = new Map();
  for (const w of Object.values(own)) counts.set(w, (counts.get(w) ?? 0) + 1);
  const unseen = [...counts].reduce((a, b) => (b[1] > a[1] ? b : a))[0];
  const features = Object.keys(own).filter((f) => own[f] !== unseen || drivers.has(f))
    .sort((a, b) => own[b] - own[a]).slice(0, 24);
  const top = Math.max(...features.flatMap((f) => [Math.abs(own[f]), Math.abs(winner[f] ?? 0)]), 1e-12);
  const bar = (value, cls) => {
    const b = el("div", { class: `bar ${cls} ${value < 0 ? "negative" : "positive"}` });
    b.style.width = `${(50 * Math.abs(value)) / top}%`;
    return el("span", { class: "signed", title: fmt(value) }, b);
  };
  const rows = features.map((f) => el("div", { class: "weight-row" + (drivers.has(f) ? " driver" : "") },
    el("code", {}, f), bar(own[f], "own"), bar(winner[f] ?? 0, "winner"),
    el("span", { class: "score" }, `${fmt(own[f], 2)} / ${fmt(winner[f] ?? 0, 2)}`)));
  const left = Object.keys(own).length - features.length;
  box.replaceChildren(
    el("p", { class: "legend" }, el("span", {}, el("i", { class: "swatch own" }), "this demonstration"),
      el("span", {}, el("i", { class: "swatch winner" }), `${r.intent} (the model's)`)),
    ...rows,
    el("p", { class: "note" }, `${left} more features, all at the demonstration's most common weight (${fmt(unseen, 2)}), are left out.`));
}

// -- the page's inputs -----------------------------------------------------------------------

const intentOf = (sample) => sample.intent ?? "unlabelled";

async function loadSamples() {
  const { samples } = await api("/samples");
  state.samples = new Map(samples.map((s) => [s.id, s]));
  const chosen = $("sample").value;
  // the activity leads each option too: a closed list shows the chosen option, not its group;
  // grouped by world, then activity
  const byGroup = Map.groupBy(samples, (s) => `${s.world}: ${intentOf(s)}`);
  const select = $("sample");
  select.replaceChildren(el("option", { value: "" }, "(none: use the file)"));
  for (const [group, members] of [...byGroup].sort()) {
    select.append(el("optgroup", { label: group }, ...members.map((s) => el("option", { value: s.id },
      `${intentOf(s)} · ${s.id} · ${s.subject ?? ""} · ${s.levels.join("+")} · ${s.objects.map((o) => o.type).join(", ")}`))));
  }
  // a reload (a key typed) keeps the choice
  const first = samples.find((s) => s.levels.includes("qualitative")) ?? samples[0];
  const keep = samples.some((s) => s.id === chosen);
  select.value = keep ? chosen : (first?.id ?? "");
}

async function loadModels() {
  const { models, default: fallback } = await api("/models");
  const select = $("model");
  const chosen = select.value;
  const available = models.filter((m) => m.available);
  select.replaceChildren(...available.map((m) => el("option", { value: m.id }, `${m.id} (${m.world})`)));
  const keep = available.find((m) => m.id === chosen) ?? available.find((m) => m.id === fallback);
  if (keep) select.value = keep.id;
  const list = models.map((m) => {
    const item = el("li", {}, el("strong", {}, m.id), m.available
      ? ` · ${m.world} · ${m.levels.join(", ")} · ${m.intents.length} intents · ${m.description}`
      : ` · refused: ${m.error}`);
    if (m.available) {
      for (const level of m.levels) {
        const b = el("button", { type: "button", class: "link" }, `weights (${level})`);
        b.addEventListener("click", () => showPlot(m.id, level).catch(showProblem));
        item.append(" ", b);
      }
    }
    return item;
  });
  $("model-list").replaceChildren(el("ul", {}, ...list));
}

async function showPlot(id, level) {
  // fetched, not linked, so the API key goes with it when reads are keyed
  const blob = await api(`/models/${encodeURIComponent(id)}/reward.png?level=${level}`, { as: "blob" });
  const img = el("img", { src: URL.createObjectURL(blob), alt: `reward weights of model ${id} at the ${level} level` });
  img.addEventListener("load", () => URL.revokeObjectURL(img.src));
  $("model-plot").replaceChildren(img);
}

async function chosenDemonstration() {
  const file = $("file").files[0];
  if (file) {
    try {
      return JSON.parse(await file.text());
    } catch (error) {
      throw new Error(`${file.name} is not JSON: ${error.message}`);
    }
  }
  const id = $("sample").value;
  if (!id) throw new Error("choose a bundled sample or a demonstration/v1 file");
  return api(`/samples/${encodeURIComponent(id)}`);
}

async function recognise(event) {
  event.preventDefault();
  $("problem").hidden = true;
  $("run").disabled = true;
  $("status").textContent = "recognising...";
  try {
    const demonstration = await chosenDemonstration();
    // explain: the demonstration's own reward weights, drawn beside the winner's
    const body = { demonstration, model: $("model").value || null, explain: true };
    if ($("method").value) body.method = $("method").value;
    if ($("level").value) body.level = $("level").value;
    const recognition = await api("/recognize", { body });
    state.relations = await relationsOf(demonstration).catch((error) => {
      showProblem(error); // the recognition is drawn all the same, without the relations
      return null;
    });
    render(recognition);
    $("status").textContent = `recognised ${recognition.demonstration_id}`;
  } catch (error) {
    failed(error);
  } finally {
    $("run").disabled = false;
  }
}

// -- a stream: the demonstration sent as a camera would, the answer redrawn after each chunk --

const CHUNK = 30; // frames: one second of CAD-120 video
const FPS = 30;
const SEGMENT_MS = 400; // between two segments of a symbolic stream: a segmenter's pace, sped up

async function playStream() {
  $("problem").hidden = true;
  $("run").disabled = $("stream").disabled = true;
  let stream = null;
  try {
    const demonstration = await chosenDemonstration();
    // the most concrete part it carries: a segment stream is what an action segmenter sends
    const part = ["relations", "frames", "segments"].find((p) => demonstration[p]?.length);
    if (!part) throw new Error("a stream needs per-frame relations, metric frames or labelled segments");
    const level = { relations: "qualitative", frames: "metric", segments: "symbolic" }[part];
    // frames leave at the camera's pace, CHUNK at a time; segments one by one, SEGMENT_MS apart
    const size = part === "segments" ? 1 : CHUNK;
    const pace = part === "segments" ? SEGMENT_MS : (size * 1000) / FPS;
    const opening = {
      objects: demonstration.objects,
      level,
      units: demonstration.units || "m",
      id: demonstration.id,
      model: $("model").value || "default",
    };
    if ($("method").value) opening.method = $("method").value;
    stream = await api("/streams", { body: opening });
    const all = await relationsOf(demonstration).catch(() => null);
    const frames = demonstration[part];
    const began = performance.now();
    for (let i = 0; i < frames.length; i += size) {
      // each chunk leaves when its last frame would have been recorded
      const due = began + ((i / size) + 1) * pace;
      await new Promise((done) => setTimeout(done, Math.max(0, due - performance.now())));
      const chunk = { [part]: frames.slice(i, i + size), end: i + size >= frames.length };
      const answer = await api(`/streams/${stream.id}/frames`, { body: chunk });
      $("status").textContent = `stream: ${answer.frames_seen} of ${frames.length} ${part}`;
      if (answer.recognition) {
        state.relations = all && all.filter((r) => r.frame <= answer.last_frame);
        render(answer.recognition);
      }
    }
    $("status").textContent = `stream ended: ${frames.length} ${part} of ${demonstration.id}`;
  } catch (error) {
    failed(error);
  } finally {
    if (stream) await api(`/streams/${stream.id}`, { method: "DELETE" }).catch(() => null);
    $("run").disabled = $("stream").disabled = false;
  }
}

function wireDrop() {
  const drop = $("drop");
  drop.addEventListener("dragover", (e) => { e.preventDefault(); drop.classList.add("over"); });
  drop.addEventListener("dragleave", () => drop.classList.remove("over"));
  drop.addEventListener("drop", (e) => {
    e.preventDefault();
    drop.classList.remove("over");
    if (e.dataTransfer.files.length) $("file").files = e.dataTransfer.files;
    $("file").dispatchEvent(new Event("change"));
  });
  $("file").addEventListener("change", () => {
    const file = $("file").files[0];
    $("drop-hint").textContent = file ? `${file.name} (used instead of the sample)` : "drop a file here";
  });
}

// A sample of another world is read by the model the service learned from that world's
// sample: choosing it chooses that model, when it is there.
function followSample() {
  const sample = state.samples.get($("sample").value);
  const select = $("model");
  if (sample && [...select.options].some((o) => o.value === sample.model)) select.value = sample.model;
}

// Both reads end before a problem is shown, so the message is the last word on the page.
async function load() {
  $("problem").hidden = true;
  const results = await Promise.allSettled([loadSamples(), loadModels()]);
  followSample();
  const failed = results.find((r) => r.status === "rejected");
  if (failed) showProblem(failed.reason);
}

// The key is kept for this tab only (sessionStorage), so a reload does not ask for it again.
const KEY_ITEM = "affirl-api-key";

async function start() {
  wireDrop();
  $("form").addEventListener("submit", recognise);
  $("stream").addEventListener("click", playStream);
  $("sample").addEventListener("change", followSample);
  $("key").value = sessionStorage.getItem(KEY_ITEM) ?? "";
  // a key typed after a 401 reloads what the page could not read without it
  $("key").addEventListener("change", () => {
    sessionStorage.setItem(KEY_ITEM, $("key").value.trim());
    state.models.clear();
    load();
  });
  await load();
  document.body.dataset.ready = "true";
}

start();
