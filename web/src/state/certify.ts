// The live certificate: one POST /api/certify per edit, latest wins.
//
// An edit is sent after `delayMs` (0 by default: at once when nothing is in
// flight, so the badge follows an edit in one round trip); while a request is
// in flight, later edits collapse into one pending request, sent when the
// answer comes back. An answer is shown only if it answers the latest
// request (stale answers are dropped), or the latest configuration: a new
// run moves the initial conditions of the bounds (|e_ω(t0)|, Θ(t0), read
// from the run) and asks again, but the answer for the edit is shown at
// once with the previous initial conditions and then refreshed — the
// badge's verdict does not wait for a second round trip.

import type { CompactRun, RunConfig } from '../api/types';
import type { CertifyBody, CertifyReport } from '../api/certify';
import type { ApiError } from '../api/http';
import { fmtNum } from './diff';
import { jsonEqual } from './patch';

export type Fetcher = (body: CertifyBody, signal: AbortSignal) => Promise<CertifyReport>;

export interface CertifyHandlers {
  result: (report: CertifyReport, info: { seq: number; config: RunConfig; ms: number }) => void;
  error: (err: ApiError, seq: number) => void;
  /** A request was sent (true) or the last answer arrived (false). */
  busy?: (b: boolean) => void;
}

export interface Initial {
  /** Start of the bounds, s from the run start (inside a maneuver window: maneuver and DR-1). */
  t0_s: number;
  e0_rad_s: number;
  theta0_rad: number;
}

/**
 * Where the drawn bounds start: the maneuver start (the seed's t0; the
 * error there is tiny, so is the envelope), the largest simulated |e_ω| in
 * a maneuver window (default: shows what the certificate guarantees from the
 * worst state the run reached), or the plot cursor.
 */
export type BoundsFrom = { mode: 'start' } | { mode: 'peak' } | { mode: 'cursor'; t_s: number };

/** Each maneuver's window of the run, [maneuver start, DR-1 end) in s. */
export function maneuverWindows(run: CompactRun): [number, number][] {
  const out: [number, number][] = [];
  for (const p of run.phases) {
    if (p.phase !== 'maneuver') continue;
    const dr1 = run.phases.find((q) => q.phase === 'dr1' && q.maneuver_index === p.maneuver_index);
    out.push([p.start_s, dr1 ? dr1.end_s : p.end_s]);
  }
  return out;
}

/**
 * |e_ω| and Θ of a run at the start of the bounds (`from`), clamped to the
 * API's ranges; null without a maneuver. A cursor outside every maneuver
 * window falls back to the first maneuver's start.
 */
export function initialFromRun(run: CompactRun | null, from: BoundsFrom = { mode: 'start' }): Initial | null {
  if (!run) return null;
  const t = run.columns['t_s'];
  const e = run.columns['e_omega_norm_rad_s'];
  const th = run.columns['attitude_error_rad'];
  const wins = maneuverWindows(run);
  if (!t || !e || !th || wins.length === 0) return null;
  const n = Math.min(t.length, e.length, th.length);
  const inside = (i: number) => wins.some(([a, b]) => t[i]! >= a - 1e-9 && t[i]! < b - 1e-9);
  /** First sample at or after `s`. */
  const at = (s: number) => {
    for (let i = 0; i < n; i++) if (t[i]! >= s - 1e-9) return i;
    return -1;
  };
  let k = at(wins[0]![0]);
  if (from.mode === 'peak') {
    let best = -Infinity;
    for (let i = 0; i < n; i++) {
      if (inside(i) && Number.isFinite(e[i]) && e[i]! > best) {
        best = e[i]!;
        k = i;
      }
    }
  } else if (from.mode === 'cursor') {
    const i = at(from.t_s);
    if (i >= 0 && inside(i)) k = i;
  }
  if (k < 0 || !inside(k)) return null;
  const clamp = (v: number | undefined, hi: number) => (typeof v === 'number' && Number.isFinite(v) ? Math.min(hi, Math.max(0, v)) : 0);
  return { t0_s: t[k]!, e0_rad_s: clamp(e[k], 100), theta0_rad: clamp(th[k], Math.PI) };
}

export class CertifyClient {
  private seq = 0;
  private inFlight: { seq: number; ctl: AbortController } | null = null;
  private pending: { seq: number; cfgSeq: number; body: CertifyBody; t0: number } | null = null;
  /** Counts configurations (edits); initial-condition refreshes keep it. */
  private cfgSeq = 0;
  /** `cfgSeq` of the answer shown last. */
  private shownCfg = 0;
  private timer: ReturnType<typeof setTimeout> | null = null;
  private initial: Initial | null = null;
  /** The run the initial conditions come from: its configuration and its values at the maneuver start. */
  private initialFor: { config: RunConfig; start: Initial | null } | null = null;
  private config: RunConfig | null = null;
  /** Sequence number of the answer shown last. */
  shown = 0;

  constructor(
    private fetcher: Fetcher,
    private handlers: CertifyHandlers,
    private delayMs = 0,
    private now: () => number = () => performance.now(),
  ) {}

  /** Asks for the certificate of `config` (an edit). */
  request(config: RunConfig): void {
    this.config = config;
    this.cfgSeq += 1;
    this.schedule();
  }

  /**
   * A new run arrived: ask again if its initial conditions differ. `from`
   * names the run's configuration and its values at the maneuver start:
   * while the edited configuration differs from the run's (its maneuver may
   * be timed differently, so the run's t0 may not exist there), requests
   * carry the maneuver-start values and no t0.
   */
  setInitial(init: Initial | null, from: { config: RunConfig; start: Initial | null } | null = null): void {
    this.initialFor = from;
    const same =
      (init === null && this.initial === null) ||
      (init !== null && this.initial !== null && init.t0_s === this.initial.t0_s && init.e0_rad_s === this.initial.e0_rad_s && init.theta0_rad === this.initial.theta0_rad);
    this.initial = init;
    if (!same && this.config) this.schedule();
  }

  /** The latest request's number (answers to older ones are dropped). */
  get latest(): number {
    return this.seq;
  }

  /** The latest edit's verdict has not been shown yet (its request is pending or in flight). */
  get verdictPending(): boolean {
    return this.shownCfg !== this.cfgSeq && (this.inFlight !== null || this.pending !== null);
  }

  private body(): CertifyBody | null {
    if (!this.config) return null;
    const f = this.initialFor;
    if (this.initial && f && !jsonEqual(f.config, this.config)) {
      return { config: this.config, ...(f.start ? { e0_rad_s: f.start.e0_rad_s, theta0_rad: f.start.theta0_rad } : {}) };
    }
    return { config: this.config, ...(this.initial ?? {}) };
  }

  private schedule(): void {
    const body = this.body();
    if (!body) return;
    this.pending = { seq: ++this.seq, cfgSeq: this.cfgSeq, body, t0: this.pending?.t0 ?? this.now() };
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
    if (this.inFlight) return; // sent when the answer comes back
    if (this.delayMs <= 0) this.flush();
    else this.timer = setTimeout(() => ((this.timer = null), this.flush()), this.delayMs);
  }

  private flush(): void {
    const p = this.pending;
    if (!p || this.inFlight) return;
    this.pending = null;
    const ctl = new AbortController();
    this.inFlight = { seq: p.seq, ctl };
    this.handlers.busy?.(true);
    const config = p.body.config;
    this.fetcher(p.body, ctl.signal).then(
      (report) => this.done(p.seq, p.cfgSeq, () => this.handlers.result(report, { seq: p.seq, config, ms: this.now() - p.t0 })),
      (err: unknown) => {
        if (err instanceof Error && err.name === 'AbortError') return this.done(p.seq, p.cfgSeq, () => {});
        this.done(p.seq, p.cfgSeq, () => this.handlers.error(err as ApiError, p.seq));
      },
    );
  }

  private done(seq: number, cfgSeq: number, show: () => void): void {
    if (this.inFlight?.seq === seq) this.inFlight = null;
    // The answer to the latest request, or one for the latest configuration
    // whose initial conditions a newer run has since moved (refreshed next).
    if (seq === this.seq || (cfgSeq === this.cfgSeq && seq > this.shown)) {
      this.shown = seq;
      this.shownCfg = cfgSeq;
      show();
    }
    if (this.pending) {
      if (this.delayMs <= 0) this.flush();
      else if (this.timer === null) this.timer = setTimeout(() => ((this.timer = null), this.flush()), this.delayMs);
    } else this.handlers.busy?.(false);
  }
}

export type BadgeState = 'certified' | 'not-certified' | 'none' | 'error' | 'pending';

export interface BadgeModel {
  state: BadgeState;
  /** Headline, e.g. "certified (Prop. 2.5)". */
  title: string;
  /** The figures, each with its unit. */
  details: string[];
  /** The certificate draws curves on the plots (Proposition 2.5), so where they start can be chosen. */
  curves?: boolean;
}

const METHOD: Record<string, string> = {
  proposition_2_5: 'Prop. 2.5',
  hull_4_26_4_27: '(4.26)–(4.27)',
  hull_5_40: '(5.40)',
};

/** What the badge says for a report (all figures are the server's bounds). */
export function badgeModel(r: CertifyReport): BadgeModel {
  const m = r.method ? (METHOD[r.method] ?? r.method) : '';
  if (r.certified == null) {
    return { state: 'none', title: 'no certificate for this controller', details: r.reason ? [r.reason] : [] };
  }
  const axes = r.segments.length > 1 ? `${r.segments.length} sub-rotations` : '';
  if (r.certified) {
    const details: string[] = [];
    if (r.decay_rate_per_s != null) details.push(`decay rate ρ3/(2ρ2) ≥ ${fmtNum(r.decay_rate_per_s, 3)} 1/s`);
    if (r.rho_bound_rad != null) details.push(`ρ_bound (3.2) ${fmtNum(r.rho_bound_rad, 3)} rad`);
    if (r.overshoot != null) details.push(`overshoot √(ρ2/ρ1) ${fmtNum(r.overshoot, 3)}`);
    if (r.method !== 'proposition_2_5' && r.margin != null) details.push(`margin λ_min/|λ_max| ${fmtNum(r.margin, 3)}`);
    if (r.envelope) {
      const k = r.maneuver_index > 0 ? ` (maneuver ${r.maneuver_index + 1})` : '';
      details.push(`curves from t0 = ${fmtNum(r.t0_s, 4)} s${k}: |e_ω(t0)| = ${fmtNum(r.e_omega0_rad_s, 3)} rad/s, Θ(t0) = ${fmtNum(r.theta0_rad, 3)} rad (simulated state)`);
    }
    if (axes) details.push(`all ${axes}`);
    return { state: 'certified', title: `certified (${m})`, details, curves: r.method === 'proposition_2_5' };
  }
  const seg = r.worst_segment != null && r.segments.length > 1 ? ` on sub-rotation ${r.worst_segment + 1}` : '';
  const details = [`block ${r.binding_block ?? '?'} fails${seg}`];
  if (r.margin != null) details.push(`margin ${r.method === 'proposition_2_5' ? 't' : 'λ_min/|λ_max|'} = ${fmtNum(r.margin, 3)}`);
  return { state: 'not-certified', title: `not certified (${m})`, details, curves: r.method === 'proposition_2_5' };
}
