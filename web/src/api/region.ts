// Certified-region maps (docs/API.md, "Certified-region map"): the fields a
// map can vary (POST /api/region/fields) and the progressive stream
// (GET /api/region/ws). Every number of a map is a bound computed by the
// server (aerobat-lmi); the browser only shows it.

import { ApiError, toApiError } from './http';
import type { ApiErrorBody, RunConfig } from './types';

// PROVISIONAL wire types, written from the wire format until the server's
// OpenAPI document has them (then aliases of the generated schemas).

/** A numeric parameter of the configuration a map can vary. */
export interface RegionField {
  field: string;
  label: string;
  unit: string;
  min: number;
  max: number;
  /** As configured (defaults filled). */
  value: number;
  /** The suggested scale. */
  log: boolean;
}
export interface RegionFields {
  fields: RegionField[];
}
export type RegionScale = 'linear' | 'log';
export interface RegionAxis {
  field: string;
  lo: number;
  hi: number;
  scale: RegionScale;
}
export interface RegionRequest {
  config: RunConfig;
  x: RegionAxis;
  y: RegionAxis;
  n?: number;
  e0_rad_s?: number;
  id?: number;
}
export interface RegionAxisOut extends RegionAxis {
  label: string;
  unit: string;
  /** The grid nodes lo..hi (even in log10 on a log axis). */
  values: number[];
}
export interface RegionCell {
  ix: number;
  iy: number;
  x: number;
  y: number;
  certified: boolean;
  decay_rate_per_s: number | null;
  rho_bound_rad: number | null;
  margin: number | null;
  binding_block: string | null;
  /** Why the node has no answer. */
  error?: string;
  level: number;
}
/** A boundary segment between certified and uncertified cells, in axis values. */
export type RegionSegment = [[number, number], [number, number]];
export interface RegionMap {
  kind: 'bound';
  controller: string;
  method: string;
  x: RegionAxisOut;
  y: RegionAxisOut;
  current: { x: number; y: number };
  n: number;
  cells: RegionCell[];
  contour: RegionSegment[];
  counts: { cells: number; certified: number };
  elapsed_ms: number;
}
export type RegionMessage =
  | {
      type: 'start';
      x: RegionAxisOut;
      y: RegionAxisOut;
      n: number;
      current: { x: number; y: number };
      method: string;
      controller: string;
      total_cells: number;
      levels: number[];
      id?: number | null;
    }
  | { type: 'cells'; level: number; stride: number; cells: RegionCell[]; done_cells: number; total_cells: number; id?: number | null }
  | { type: 'level'; level: number; stride: number; contour: RegionSegment[]; id?: number | null }
  | { type: 'done'; map: RegionMap; id?: number | null }
  | { type: 'error'; id?: number | null; error: ApiErrorBody };

/** POST /api/region/fields: the fields of `config` a map can vary, with their ranges and values. */
export async function regionFields(config: RunConfig): Promise<RegionFields> {
  let res: Response;
  try {
    res = await fetch('/api/region/fields', { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify({ config }) });
  } catch (e) {
    throw toApiError(e);
  }
  const text = await res.text();
  let parsed: unknown;
  try {
    parsed = text ? JSON.parse(text) : undefined;
  } catch {
    parsed = undefined;
  }
  if (!res.ok) {
    const err = (parsed as { error?: ApiErrorBody } | undefined)?.error;
    throw new ApiError(err ?? { status: res.status, code: 'http', message: `${res.status} ${res.statusText}` });
  }
  return parsed as RegionFields;
}

/**
 * The map stream: one socket, one map at a time. `request` sends a map
 * request (the server cancels the running one); each request carries an
 * `id` the server echoes in every reply, and replies to an older request
 * are dropped. (A reply with a null `id` answers a request the server could
 * not read: the latest one.)
 */
export class RegionStream {
  private ws: WebSocket | null = null;
  private queued: string | null = null;
  private sent = 0;
  private readonly url: string;
  private readonly onMessage: (m: RegionMessage) => void;
  private readonly onClose: (reason: string) => void;

  constructor(url: string, onMessage: (m: RegionMessage) => void, onClose: (reason: string) => void) {
    this.url = url;
    this.onMessage = onMessage;
    this.onClose = onClose;
  }

  request(req: Omit<RegionRequest, 'id'>): void {
    this.sent += 1;
    const text = JSON.stringify({ ...req, id: this.sent });
    if (this.ws?.readyState === WebSocket.OPEN) this.ws.send(text);
    else {
      this.queued = text;
      if (!this.ws) this.open();
    }
  }

  /** Closes the socket (the server cancels the map). */
  close(): void {
    const ws = this.ws;
    this.ws = null;
    this.queued = null;
    ws?.close();
  }

  private open(): void {
    const ws = new WebSocket(this.url);
    this.ws = ws;
    ws.addEventListener('open', () => {
      if (this.queued) ws.send(this.queued);
      this.queued = null;
    });
    ws.addEventListener('message', (e: MessageEvent<unknown>) => {
      if (typeof e.data !== 'string') return;
      let m: RegionMessage;
      try {
        m = JSON.parse(e.data) as RegionMessage;
      } catch {
        return;
      }
      if (m.id == null || m.id === this.sent) this.onMessage(m);
    });
    ws.addEventListener('close', (c) => {
      if (this.ws !== ws) return;
      this.ws = null;
      this.onClose(c.reason || `the map stream closed (${c.code})`);
    });
  }
}
