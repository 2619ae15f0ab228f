// POST /api/certify (docs/API.md, "Certificates"): wire types and the call.
// Every number in a CertifyReport is a bound computed by the server
// (aerobat-lmi); the browser only shows and plots it.

import type { RunConfig } from './types';
import { ApiError, toApiError } from './http';

export interface Rhos {
  rho1: number;
  rho2: number;
  rho3: number;
}

export interface Diagnosis {
  margin: number;
  binding_block: string;
}

export interface Certificate {
  certified: boolean;
  solver_status: string;
  rhos: Rhos | null;
  decay_rate_per_s: number | null;
  overshoot: number | null;
  diagnosis: Diagnosis | null;
}

export interface HullVertex {
  omega_rad_s: number;
  min_eig: number;
  max_eig: number;
}

export interface SegmentCertificate {
  segment: number;
  axis: [number, number, number];
  omega_max_rad_s: number;
  start_s: number;
  horizon_s: number;
  certified: boolean;
  gamma_per_s?: number;
  certificate?: Certificate;
  rho_bound_rad?: number;
  attitude_bound_rad?: number;
  hull?: { certified: boolean; vertices: [HullVertex, HullVertex]; detail: string | null };
  q1?: [number, number, number];
  binding_block?: string;
  margin?: number;
}

export interface Envelope {
  label: string;
  t_s: number[];
  e_omega_bound_rad_s: number[];
  attitude_bound_rad: number[];
}

export interface CertifyReport {
  kind: 'bound';
  controller: string;
  method: 'proposition_2_5' | 'hull_4_26_4_27' | 'hull_5_40' | null;
  certified: boolean | null;
  reason?: string;
  e_omega0_rad_s: number;
  theta0_rad: number;
  maneuver_start_s: number;
  maneuver_index: number;
  t0_s: number;
  horizon_s: number;
  worst_segment: number | null;
  decay_rate_per_s: number | null;
  overshoot: number | null;
  rho_bound_rad: number | null;
  attitude_bound_rad: number | null;
  binding_block: string | null;
  margin: number | null;
  segments: SegmentCertificate[];
  envelope: Envelope | null;
}

export interface CertifyBody {
  config: RunConfig;
  e0_rad_s?: number;
  theta0_rad?: number;
  /** Start of the bounds, s from the run start (default: the first maneuver's start). */
  t0_s?: number;
}

/** POST /api/certify; aborted requests reject with an AbortError. */
export async function postCertify(body: CertifyBody, signal?: AbortSignal): Promise<CertifyReport> {
  let res: Response;
  try {
    res = await fetch('/api/certify', {
      method: 'POST',
      headers: { 'content-type': 'application/json' },
      body: JSON.stringify(body),
      ...(signal ? { signal } : {}),
    });
  } catch (e) {
    if (e instanceof DOMException && e.name === 'AbortError') throw e;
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
    const err = (parsed as { error?: ApiError['body'] } | undefined)?.error;
    throw new ApiError(err ?? { status: res.status, code: 'http', message: `${res.status} ${res.statusText}` });
  }
  return parsed as CertifyReport;
}
