// HTTP client for docs/API.md. Every failure becomes an ApiError carrying the
// server's error body, so views can show the message next to `field`.

import type {
  ApiErrorBody,
  CompareAnswer,
  CompareRequest,
  ControllerInfo,
  FullRun,
  LibraryPreset,
  ManeuverCheck,
  Maneuver,
  Preset,
  PresetFile,
  Reproduction,
  RunConfig,
  SettingsCatalog,
  VehicleInfo,
  JsonObject,
} from './types';

export class ApiError extends Error {
  readonly body: ApiErrorBody;
  constructor(body: ApiErrorBody) {
    super(body.message);
    this.name = 'ApiError';
    this.body = body;
  }
  get field(): string | undefined {
    return this.body.field ?? undefined;
  }
}

/** Turns anything thrown by fetch or the server into an ApiError. */
export function toApiError(e: unknown): ApiError {
  if (e instanceof ApiError) return e;
  const message = e instanceof Error ? e.message : String(e);
  return new ApiError({ status: 0, code: 'network', message: `network error: ${message}` });
}

/** One JSON request; any failure (network or the server's error body) becomes an ApiError. */
export async function request<T>(method: string, path: string, body?: unknown, headers: Record<string, string> = {}): Promise<T> {
  let res: Response;
  try {
    res = await fetch(path, {
      method,
      headers: body === undefined ? headers : { 'content-type': 'application/json', ...headers },
      body: body === undefined ? null : JSON.stringify(body),
    });
  } catch (e) {
    throw toApiError(e);
  }
  if (res.status === 204) return undefined as T;
  const text = await res.text();
  let parsed: unknown = undefined;
  try {
    parsed = text ? JSON.parse(text) : undefined;
  } catch {
    parsed = undefined;
  }
  if (!res.ok) {
    const err = (parsed as { error?: ApiErrorBody } | undefined)?.error;
    throw new ApiError(err ?? { status: res.status, code: 'http', message: `${res.status} ${res.statusText}: ${text.slice(0, 200)}` });
  }
  return parsed as T;
}

export const api = {
  vehicles: () => request<VehicleInfo[]>('GET', '/api/vehicles'),
  library: () => request<LibraryPreset[]>('GET', '/api/presets/library'),
  controllers: (vehicle: string) => request<ControllerInfo[]>('GET', `/api/controllers?vehicle=${encodeURIComponent(vehicle)}`),
  settings: (vehicle: string) => request<SettingsCatalog>('GET', `/api/settings?vehicle=${encodeURIComponent(vehicle)}`),
  checkManeuver: (vehicle: string | JsonObject, maneuver: Maneuver, flight?: JsonObject, gravity?: number) =>
    request<ManeuverCheck>('POST', '/api/maneuvers/check', {
      vehicle,
      maneuver,
      ...(flight ? { flight } : {}),
      ...(gravity !== undefined ? { gravity_m_s2: gravity } : {}),
      samples: 400,
    }),
  simulate: (config: RunConfig, maxPoints = 2000) =>
    request<FullRun>('POST', '/api/simulate', { config, max_points: maxPoints }),
  compare: (req: CompareRequest) => request<CompareAnswer>('POST', '/api/compare', req),
  reproduce: (runs: number) => request<Reproduction>('GET', `/api/reproduce?runs=${encodeURIComponent(String(runs))}`),
  getPreset: (id: string) => request<Preset>('GET', `/api/presets/${encodeURIComponent(id)}`),
  listPresets: (q: string, limit = 20) =>
    request<{ items: Omit<Preset, 'config'>[]; total: number }>('GET', `/api/presets?q=${encodeURIComponent(q)}&limit=${limit}&offset=0`),
  savePreset: (title: string, description: string, config: RunConfig) =>
    request<Preset>('POST', '/api/presets', { title, description, config }),
  updatePreset: (id: string, token: string, revision: number, title: string, description: string, config: RunConfig) =>
    request<Preset>('PUT', `/api/presets/${encodeURIComponent(id)}`, { title, description, config }, {
      authorization: `Bearer ${token}`,
      'if-match': String(revision),
    }),
  forkPreset: (id: string, title?: string) =>
    request<Preset>('POST', `/api/presets/${encodeURIComponent(id)}/fork`, title ? { title } : {}),
  importPreset: (file: PresetFile) => request<Preset>('POST', '/api/presets/import', file),
};
