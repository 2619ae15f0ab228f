// Certified-region maps (docs/API.md, "Certified-region map"): the fields a
// map can vary (POST /api/region/fields) and the progressive stream
// (GET /api/region/ws). Every number of a map is a bound computed by the
// server (aerobat-lmi); the browser only shows it.

import { request } from './http';
import type { ApiErrorBody, RunConfig } from './types';
import type { components } from './generated/openapi';

type Schemas = components['schemas'];

/** A numeric parameter of the configuration a map can vary (label, unit, range, configured value, suggested scale). */
export type RegionField = Schemas['RegionField'];
export type RegionFields = Schemas['FieldsReply'];
export type RegionScale = Schemas['AxisScale'];
export type RegionAxis = Schemas['AxisSpec'];
/** A map request, with the editor's `RunConfig` (see api/types.ts). */
export type RegionRequest = Omit<Schemas['RegionRequest'], 'config'> & { config: RunConfig };
/** An axis of a computed map: `values` are its n nodes, lo..hi (evenly in log10 on a log axis). */
export type RegionAxisOut = Schemas['RegionAxis'];
export type RegionCell = Schemas['RegionCell'];
/** A boundary segment between certified and uncertified nodes, in axis values. */
export type RegionSegment = [[number, number], [number, number]];
/** A whole map, with its contour as segments (the schema says nested number arrays). */
export type RegionMap = Omit<Schemas['RegionMap'], 'contour'> & { contour: RegionSegment[] };
type Event = Schemas['RegionEvent'];
/** A message of GET /api/region/ws: a map's event (`done` carries the whole map), or an error; with the request's id. */
export type RegionMessage = { id?: number | null } & (
  | Extract<Event, { type: 'start' | 'cells' }>
  | (Omit<Extract<Event, { type: 'level' }>, 'contour'> & { contour: RegionSegment[] })
  | (RegionMap & { type: 'done' })
  | { type: 'error'; error: ApiErrorBody }
);

/** POST /api/region/fields: the fields of `config` a map can vary, with their ranges and values. */
export async function regionFields(config: RunConfig): Promise<RegionFields> {
  return request<RegionFields>('POST', '/api/region/fields', { config });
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
