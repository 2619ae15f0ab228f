// Host of the 3D view: time scrubber linked to the plots, playback (real
// time, slow motion), time-lapse composite, camera orbit/follow/reset.
// three.js is loaded on first use (a separate chunk).

import type { App } from '../app';
import type { Scene3D, SceneColors } from '../three/scene3d';
import { column } from '../plots/data';
import { h, nextId } from '../ui/dom';
import { OnScreen } from '../ui/visible';

function colors(dark: boolean): SceneColors {
  return dark
    ? { background: '#15171a', grid: '#3a3f46', path: '#E69F00', body: '#d9d9d9', forward: '#D55E00', rotor: '#56B4E9' }
    : { background: '#f4f5f7', grid: '#c4c8ce', path: '#E69F00', body: '#333333', forward: '#D55E00', rotor: '#0072B2' };
}

/** Maneuver window for the time-lapse: start of the maneuver to the end of DR-1. */
export function lapseWindow(phases: { phase: string; start_s: number; end_s: number }[]): [number, number] | null {
  const m = phases.filter((p) => p.phase === 'maneuver' || p.phase === 'dr1');
  if (m.length === 0) return null;
  return [Math.min(...m.map((p) => p.start_s)), Math.max(...m.map((p) => p.end_s))];
}

/** Renderer names of CPU WebGL implementations (Mesa, Google, Microsoft, Apple). */
const SOFTWARE_GL = /swiftshader|llvmpipe|softpipe|lavapipe|software|basic render|apple software/i;

export class View3D {
  readonly el: HTMLElement;
  private app: App;
  private box: HTMLElement;
  private scene: Scene3D | null = null;
  private loading: Promise<void> | null = null;
  private scrub: HTMLInputElement;
  private timeOut: HTMLOutputElement;
  private playing = false;
  private speed = 1;
  private t = 0;
  private last = 0;
  private lapse = false;
  private lapseN = 9;
  private note: HTMLElement;

  constructor(app: App) {
    this.app = app;
    this.box = h('div.three-box', { id: 'three-box' });
    const sid = nextId('scrub');
    this.scrub = h('input', { id: sid, type: 'range', min: 0, max: 1000, step: 1, value: 0 });
    this.timeOut = h('output', { for: sid, id: 'scrub-time' }, 't = 0.000 s');
    this.scrub.addEventListener('input', () => {
      const d = this.duration();
      this.t = (Number(this.scrub.value) / 1000) * d;
      this.apply(true);
    });
    const play = h('button', { type: 'button', id: 'play', 'aria-pressed': 'false' }, 'Play');
    play.addEventListener('click', () => {
      this.playing = !this.playing;
      play.textContent = this.playing ? 'Pause' : 'Play';
      play.setAttribute('aria-pressed', String(this.playing));
      if (this.playing) {
        if (this.t >= this.duration()) this.t = 0;
        this.last = performance.now();
        requestAnimationFrame(this.tick);
      }
    });
    const speedId = nextId('speed');
    const speed = h(
      'select',
      { id: speedId },
      [1, 0.5, 0.25, 0.1].map((s) => h('option', { value: s, selected: s === 1 }, s === 1 ? 'real time' : `${s}× (slow motion)`)),
    );
    speed.addEventListener('change', () => (this.speed = Number(speed.value)));
    const lapseId = nextId('lapse');
    const lapse = h('input', { id: lapseId, type: 'checkbox' });
    lapse.addEventListener('change', () => {
      this.lapse = lapse.checked;
      this.updateLapse();
    });
    const nId = nextId('lapsen');
    const nIn = h('input', { id: nId, type: 'number', min: 2, max: 40, value: this.lapseN, step: 1 });
    nIn.addEventListener('change', () => {
      this.lapseN = Math.max(2, Math.min(40, Math.round(nIn.valueAsNumber || 9)));
      this.updateLapse();
    });
    const camId = nextId('cam');
    const cam = h('select', { id: camId }, h('option', { value: 'orbit' }, 'orbit'), h('option', { value: 'follow' }, 'follow'));
    cam.addEventListener('change', () => this.scene?.setMode(cam.value as 'orbit' | 'follow'));
    this.note = h('p.hint', { id: 'three-note' });
    this.el = h(
      'section.view3d',
      { 'aria-label': '3D view' },
      h('h2', {}, '3D view ', h('small.sim-label', {}, 'simulated trajectory')),
      this.box,
      this.note,
      h(
        'div.row.controls3d',
        {},
        h('label', { for: sid }, 'time'),
        this.scrub,
        this.timeOut,
        play,
        h('label', { for: speedId }, 'speed'),
        speed,
        h('label.inline', { for: lapseId }, lapse, ' time-lapse'),
        h('label', { for: nId }, 'N'),
        nIn,
        h('label', { for: camId }, 'camera'),
        cam,
        h('button', { type: 'button', onclick: () => this.scene?.resetCamera() }, 'Reset camera'),
      ),
    );
    // New runs reach the scene at most once per frame, and only while the view is on screen.
    this.screen = new OnScreen(
      this.box,
      () => {
        if (this.stale) this.queueRun();
      },
      '0px',
    );
    app.ev.on('run', () => {
      this.stale = true;
      if (this.screen.visible) this.queueRun();
    });
    app.store.onGestureEnd(() => {
      if (this.stale && this.screen.visible) this.queueRun();
    });
    app.ev.on('scrub', (t) => {
      if (Math.abs(t - this.t) > 1e-9) {
        this.t = t;
        this.apply(false);
      }
    });
    app.ev.on('theme', () => {
      this.scene?.dispose();
      this.scene = null;
      this.loading = null;
      this.stale = true;
      this.queueRun();
    });
  }

  private screen: OnScreen;
  private stale = false;
  private queued = false;

  private lastRunAt = 0;

  private queueRun(): void {
    if (this.queued) return;
    this.queued = true;
    // While a control is dragged the (software-rendered) scene follows at 4 Hz;
    // the plots take every run.
    const wait = this.app.store.inGesture ? Math.max(0, this.lastRunAt + 250 - performance.now()) : 0;
    window.setTimeout(() => requestAnimationFrame(() => {
      this.queued = false;
      this.lastRunAt = performance.now();
      void this.ensure().then(() => {
        const run = this.app.run;
        if (!run || !this.stale) return;
        this.stale = false;
        this.scene?.setRun(run);
        this.updateLapse();
        this.apply(false);
      });
    }), wait);
  }

  /** The live Scene3D, once loaded (tests read its frame counter). */
  get engine(): Scene3D | null {
    return this.scene;
  }

  private ensure(): Promise<void> {
    if (this.scene) return Promise.resolve();
    this.loading ??= import('../three/scene3d')
      .then((m) => {
        const gl = this.hasWebGL();
        if (gl === 'none') {
          this.note.textContent = 'The 3D view needs WebGL, which this browser does not offer.';
          return;
        }
        // Multisampling costs a software rasteriser about half its frame
        // time (measured in docs/web.md): only with hardware WebGL.
        this.scene = new m.Scene3D(this.box, colors(this.app.dark), { antialias: gl === 'fast' });
      })
      .catch((e: unknown) => {
        this.note.textContent = `3D view unavailable: ${e instanceof Error ? e.message : String(e)}`;
      });
    return this.loading;
  }

  /**
   * 'fast' (hardware WebGL), 'software' (a software rasteriser: the context
   * reports a major performance caveat, or its renderer is one of the known
   * CPU implementations) or 'none'.
   */
  private hasWebGL(): 'fast' | 'software' | 'none' {
    const probe = (attrs?: WebGLContextAttributes): 'fast' | 'software' | 'none' => {
      const c = document.createElement('canvas');
      const gl = c.getContext('webgl2', attrs) ?? c.getContext('webgl', attrs);
      if (!gl) return 'none';
      // RENDERER names the implementation in most browsers; where it is the
      // generic "WebKit WebGL", the debug-info extension has the real name.
      let name = String(gl.getParameter(gl.RENDERER));
      if (/^webkit webgl$/i.test(name)) {
        const info = gl.getExtension('WEBGL_debug_renderer_info');
        if (info) name = String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL));
      }
      gl.getExtension('WEBGL_lose_context')?.loseContext();
      return SOFTWARE_GL.test(name) ? 'software' : 'fast';
    };
    try {
      const fast = probe({ failIfMajorPerformanceCaveat: true });
      if (fast !== 'none') return fast;
      return probe() === 'none' ? 'none' : 'software';
    } catch {
      return 'none';
    }
  }

  private duration(): number {
    const t = this.app.run ? column(this.app.run, 't_s') : [];
    return t.length ? t[t.length - 1]! : 1;
  }

  private updateLapse(): void {
    const run = this.app.run;
    const w = run ? lapseWindow(run.phases) : null;
    if (!this.scene || !w) return;
    this.scene.setTimeLapse(this.lapse, this.lapseN, w[0], w[1]);
  }

  private apply(publish: boolean): void {
    const d = this.duration();
    this.t = Math.min(d, Math.max(0, this.t));
    this.scrub.value = String(Math.round((this.t / d) * 1000));
    this.timeOut.textContent = `t = ${this.t.toFixed(3)} s`;
    this.scene?.setTime(this.t);
    if (publish) this.app.setScrub(this.t);
  }

  private tick = (now: number) => {
    if (!this.playing) return;
    const dt = Math.min(0.1, (now - this.last) / 1000);
    this.last = now;
    this.t += dt * this.speed;
    if (this.t >= this.duration()) {
      this.t = this.duration();
      this.playing = false;
      const b = this.el.querySelector('#play');
      if (b) {
        b.textContent = 'Play';
        b.setAttribute('aria-pressed', 'false');
      }
    }
    this.apply(true);
    if (this.playing) requestAnimationFrame(this.tick);
  };
}
