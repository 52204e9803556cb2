// The affordance-irl client: openapi-fetch calls typed by the paths that openapi-typescript
// generated from ../openapi.json (src/schema.d.ts; `make clients` regenerates it).
import createClient, { type Client, type ClientOptions } from "openapi-fetch";
import type { components, operations, paths } from "./schema.js";

export type { components, operations, paths };
/** The request and response bodies, e.g. `Schemas["RecognizeResponse"]`. */
export type Schemas = components["schemas"];
export type AffirlClient = Client<paths>;

export interface AffirlOptions extends ClientOptions {
  /** Sent as X-API-Key: needed for POST/DELETE /models (the server's AFFIRL_API_KEY), and
   * for reads when the server sets AFFIRL_READ_KEY. */
  apiKey?: string;
}

/** A client for the service at `baseUrl` (default: `make serve`'s address). */
export function createAffirlClient(
  baseUrl = "http://127.0.0.1:8000",
  { apiKey, ...options }: AffirlOptions = {},
): AffirlClient {
  const client = createClient<paths>({ baseUrl: baseUrl.replace(/\/+$/, ""), ...options });
  if (apiKey) {
    // A middleware rather than default headers, so it also holds when a call passes its own.
    client.use({
      onRequest({ request }) {
        request.headers.set("X-API-Key", apiKey);
        return request;
      },
    });
  }
  return client;
}
