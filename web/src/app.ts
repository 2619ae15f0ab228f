// Application state shared by the views: the config store, the live socket,
// the latest and previous runs, pinned runs and the catalogue.

import type { ApiErrorBody, CompactRun, ControllerInfo, LibraryPreset, RunConfig, SettingsCatalog, VehicleInfo } from './api/types';
import { ConfigStore } from './state/store';
import { LiveClient, type LiveStatus } from './api/live';
import { ChartGroup } from './plots/chart';
import { jsonEqual } from './state/patch';
import { postCertify, type CertifyReport } from './api/certify';
import { CertifyClient, initialFromRun, type BoundsFrom } from './state/certify';
import type { FlapperVehicleInfo } from './api/flapping';

type Handler<T> = (v: T) => void;

export class Emitter<E extends Record<string, unknown>> {
  private map = new Map<keyof E, Set<Handler<never>>>();
  on<K extends keyof E>(k: K, fn: Handler<E[K]>): () => void {
    let s = this.map.get(k);
    if (!s) this.map.set(k, (s = new Set()));
    s.add(fn);
    return () => s.delete(fn);
  }
  emit<K extends keyof E>(k: K, v: E[K]): void {
    for (const fn of this.map.get(k) ?? []) (fn as Handler<E[K]>)(v);
  }
}

export interface Pin {
  key: number;
  label: string;
  config: RunConfig;
  run: CompactRun;
  /** Saved preset id, once shared. */
  presetId?: string;
}

export interface AppEvents extends Record<string, unknown> {
  run: CompactRun;
  error: ApiErrorBody | null;
  status: { status: LiveStatus; detail: string };
  busy: boolean;
  pins: Pin[];
  scrub: number;
  /** GET /api/controllers and GET /api/settings answered (for a new vehicle). */
  catalog: ControllerInfo[];
  theme: boolean;
  notice: string;
  loaded: { presetId: string | null };
  /** The latest certificate (bounds, POST /api/certify). */
  cert: CertifyReport;
  certError: ApiErrorBody | null;
  certBusy: boolean;
}

export function vehicleId(c: RunConfig): string {
  if (typeof c.vehicle === 'string') return c.vehicle;
  const id = c.vehicle.id;
  return typeof id === 'string' ? id : 'crazyflie2';
}

export class App {
  readonly ev = new Emitter<AppEvents>();
  readonly store: ConfigStore;
  readonly group = new ChartGroup('aerobat');
  live!: LiveClient;
  run: CompactRun | null = null;
  prev: CompactRun | null = null;
  runConfig: RunConfig | null = null;
  pins: Pin[] = [];
  private pinKey = 1;
  controllers: ControllerInfo[] = [];
  /** GET /api/settings for the configuration's vehicle (null until it has answered). */
  settings: SettingsCatalog | null = null;
  vehicles: VehicleInfo[] = [];
  /** The flapping-wing robots of GET /api/flapping (the vehicle field offers them; they open the flapping-wing view). */
  flappers: FlapperVehicleInfo[] = [];
  library: LibraryPreset[] = [];
  /** The saved preset the editor was loaded from (for fork and the permalink). */
  preset: { id: string; revision: number; title: string; description: string } | null = null;
  dark: boolean;
  lastElapsedMs = NaN;
  lastRoundTripMs = NaN;
  /** The certificate of the latest configuration, when it has arrived. */
  cert: CertifyReport | null = null;
  /** Request number of `cert` and the time from the edit to its answer, ms. */
  certSeq = 0;
  /** Where the drawn bounds start (the badge's picker). */
  boundsFrom: BoundsFrom = { mode: 'peak' };
  certMs = NaN;
  certClient: CertifyClient | null = null;

  constructor(initial: RunConfig, dark: boolean) {
    this.store = new ConfigStore(initial);
    this.dark = dark;
  }

  startLive(): void {
    const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
    this.live = new LiveClient(`${proto}//${location.host}/api/live`, {
      result: (run, info) => {
        // A re-run of the same configuration (full resolution after a drag)
        // keeps the ghost of the last *different* configuration.
        if (this.run && !(this.runConfig && jsonEqual(this.runConfig, info.config))) {
          this.prev = this.run;
        }
        this.run = run;
        this.runConfig = info.config;
        this.lastElapsedMs = info.elapsedMs;
        this.lastRoundTripMs = info.roundTripMs;
        this.ev.emit('error', null);
        this.ev.emit('run', run);
      },
      error: (err) => this.ev.emit('error', err),
      status: (status, detail) => this.ev.emit('status', { status, detail }),
      busy: (b) => this.ev.emit('busy', b),
    });
    this.live.request(this.store.config);
  }

  /** Asks for the certificate of every configuration (latest wins), with the bounds' initial conditions from the latest run. */
  startCertify(): void {
    const client = new CertifyClient((b, signal) => postCertify(b, signal), {
      result: (r, info) => {
        this.cert = r;
        this.certSeq = info.seq;
        this.certMs = info.ms;
        this.ev.emit('cert', r);
      },
      error: (e, seq) => {
        this.cert = null;
        this.certSeq = seq;
        this.ev.emit('certError', e.body);
      },
      busy: (b) => this.ev.emit('certBusy', b),
    });
    this.certClient = client;
    this.ev.on('run', () => this.refreshBounds());
    this.ev.on('scrub', (t) => {
      if (this.boundsFrom.mode !== 'cursor') return;
      this.boundsFrom = { mode: 'cursor', t_s: t };
      this.refreshBounds();
    });
    this.store.subscribe((c) => client.request(c));
    this.refreshBounds();
    client.request(this.store.config);
  }

  /** Moves the start of the drawn bounds; asks for them again if it changes. */
  setBoundsFrom(from: BoundsFrom): void {
    this.boundsFrom = from;
    this.refreshBounds();
  }

  /** The bounds' initial conditions from the latest run (and the configuration it flew). */
  private refreshBounds(): void {
    const run = this.run;
    const start = initialFromRun(run);
    const init = this.boundsFrom.mode === 'start' ? start : initialFromRun(run, this.boundsFrom);
    this.certClient?.setInitial(init, run && this.runConfig ? { config: this.runConfig, start } : null);
  }

  pin(run: CompactRun, config: RunConfig, label: string, presetId?: string): Pin {
    const p: Pin = { key: this.pinKey++, label, config, run, ...(presetId ? { presetId } : {}) };
    this.pins = [...this.pins, p];
    this.ev.emit('pins', this.pins);
    return p;
  }

  unpin(key: number): void {
    this.pins = this.pins.filter((p) => p.key !== key);
    this.ev.emit('pins', this.pins);
  }

  setScrub(t: number): void {
    this.group.setScrub(t);
    this.ev.emit('scrub', t);
  }
}
