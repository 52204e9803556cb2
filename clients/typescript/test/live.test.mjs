// Calls a running affirl service through the built client (dist/, `npm run build`).
// AFFIRL_URL names the service (skipped when unset); AFFIRL_API_KEY is sent as X-API-Key when
// set. tests/integration/test_clients.py runs this against a live `affirl serve`.
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { test } from "node:test";

import { createAffirlClient } from "../dist/index.js";

const url = process.env.AFFIRL_URL;
const skip = url ? false : "AFFIRL_URL is not set (the base URL of a running affirl serve)";
// A bundled CAD-120 sample demonstration (stacking objects) with labelled segments.
const demoFile =
  process.env.AFFIRL_DEMO ??
  new URL("../../../service/data/cad120/demos/1204144410.json", import.meta.url);
const client = url ? createAffirlClient(url, { apiKey: process.env.AFFIRL_API_KEY }) : null;

test("GET /health answers with the version", { skip }, async () => {
  const { data, error, response } = await client.GET("/health");
  assert.equal(response.status, 200, JSON.stringify(error));
  assert.equal(typeof data.version, "string");
});

test("GET /advice/state gives the QDC vocabulary", { skip }, async () => {
  const { data, error } = await client.GET("/advice/state");
  assert.equal(error, undefined, JSON.stringify(error));
  assert.ok(data.vocabulary.length > 0);
  assert.ok(Object.keys(data.units).length > 0);
});

test("POST /recognize ranks the intents of a sample demonstration", { skip }, async () => {
  const demonstration = JSON.parse(await readFile(demoFile, "utf8"));
  const { data, error } = await client.POST("/recognize", { body: { demonstration } });
  assert.equal(error, undefined, JSON.stringify(error));
  assert.equal(data.demonstration_id, demonstration.id);
  assert.ok(data.ranking.length > 1, "several intents ranked");
  // Ranks start at 1 and never fall (tied intents share one).
  assert.equal(data.ranking[0].rank, 1);
  data.ranking.slice(1).forEach((r, i) => assert.ok(r.rank >= data.ranking[i].rank));
  assert.equal(data.intent, data.ranking[0].intent);
  assert.ok(data.best.includes(data.intent));
});

test("an unknown model answers a problem naming the known ones", { skip }, async () => {
  const { data, error, response } = await client.GET("/models/{model_id}", {
    params: { path: { model_id: "no-such-model" } },
  });
  assert.equal(data, undefined);
  assert.equal(response.status, 404);
  assert.match(response.headers.get("content-type") ?? "", /application\/problem\+json/);
  assert.equal(error.status, 404);
  assert.ok(error.detail.length > 0);
});
