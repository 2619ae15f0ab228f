// POST /api/certify (docs/API.md, "Certificates"): wire types and the call.
// Every number in a CertifyReport is a bound computed by the server
// (aerobat-lmi); the browser only shows and plots it.

import type { RunConfig } from './types';
import type { components } from './generated/openapi';
import { ApiError, toApiError } from './http';

type Schemas = components['schemas'];

export type Rhos = Schemas['Rhos'];
export type Diagnosis = Schemas['Diagnosis'];
export type Certificate = Schemas['Certificate'];
export type HullVertex = Schemas['VertexEig'];
export type SegmentCertificate = Schemas['SegmentCertificate'];
export type Envelope = Schemas['Envelope'];
export type CertifyReport = Schemas['CertifyReport'];
/** POST /api/certify's body, with the editor's `RunConfig` (see api/types.ts). */
export type CertifyBody = Omit<Schemas['CertifyRequest'], 'config'> & { config: RunConfig };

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
