// The 3D view (lazy-loaded with three.js). Engine part: renderer, sizing with
// a capped device pixel ratio, the render loop, dispose(). Content part: the
// trajectory, the X quadrotor with a forward marker, the time-lapse ghosts.
// Frames: world N (n3 up) maps to three.js as (x, y, z) = (n1, n3, −n2).

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { CompactRun } from '../api/types';
import { column, evenTimes, indexAt } from '../plots/data';
import { quatToThree, toThree } from './coords';

export interface SceneColors {
  background: string;
  grid: string;
  path: string;
  body: string;
  forward: string;
  rotor: string;
}

function makeQuad(c: SceneColors, arm: number): THREE.Group {
  const g = new THREE.Group();
  const body = new THREE.MeshStandardMaterial({ color: c.body, roughness: 0.6 });
  const rotorMat = new THREE.MeshStandardMaterial({ color: c.rotor, transparent: true, opacity: 0.75, side: THREE.DoubleSide });
  const hub = new THREE.Mesh(new THREE.BoxGeometry(arm * 0.5, arm * 0.18, arm * 0.5), body);
  g.add(hub);
  // X configuration: arms at ±45° from the forward axis b1 (three.js +x).
  for (let i = 0; i < 4; i++) {
    const ang = Math.PI / 4 + (i * Math.PI) / 2;
    const dx = Math.cos(ang) * arm;
    const dz = -Math.sin(ang) * arm;
    const rod = new THREE.Mesh(new THREE.BoxGeometry(arm, arm * 0.06, arm * 0.06), body);
    rod.position.set(dx / 2, 0, dz / 2);
    rod.rotation.y = ang;
    g.add(rod);
    const rotor = new THREE.Mesh(new THREE.CylinderGeometry(arm * 0.42, arm * 0.42, arm * 0.02, 24), rotorMat);
    rotor.position.set(dx, arm * 0.08, dz);
    g.add(rotor);
  }
  const fwd = new THREE.Mesh(new THREE.ConeGeometry(arm * 0.12, arm * 0.45, 12), new THREE.MeshStandardMaterial({ color: c.forward }));
  fwd.rotation.z = -Math.PI / 2;
  fwd.position.set(arm * 0.5, 0, 0);
  g.add(fwd);
  return g;
}

export type CameraMode = 'orbit' | 'follow';

export class Scene3D {
  readonly canvas: HTMLCanvasElement;
  private renderer: THREE.WebGLRenderer;
  private scene = new THREE.Scene();
  private camera = new THREE.PerspectiveCamera(45, 1, 0.01, 500);
  private controls: OrbitControls;
  private quad: THREE.Group;
  private ghosts = new THREE.Group();
  private path: THREE.Line | null = null;
  private grid: THREE.GridHelper;
  private run: CompactRun | null = null;
  private colors: SceneColors;
  private ro: ResizeObserver;
  private raf = 0;
  private dirty = true;
  mode: CameraMode = 'orbit';
  /** Frames drawn (for the fps figure). */
  frames = 0;
  private readonly arm = 0.25;
  private lastTarget = new THREE.Vector3();
  private size: [number, number] = [0, 0];
  private framed = false;

  /** Multisampled (hardware WebGL) or not (software). */
  readonly antialias: boolean;

  constructor(parent: HTMLElement, colors: SceneColors, opts: { antialias: boolean } = { antialias: true }) {
    this.colors = colors;
    this.antialias = opts.antialias;
    this.renderer = new THREE.WebGLRenderer({ antialias: opts.antialias, preserveDrawingBuffer: false });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio));
    this.canvas = this.renderer.domElement;
    this.canvas.setAttribute('aria-label', '3D view of the trajectory and the vehicle');
    this.canvas.setAttribute('role', 'img');
    parent.append(this.canvas);
    this.scene.background = new THREE.Color(colors.background);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(3, 6, 2);
    this.scene.add(sun);
    this.grid = new THREE.GridHelper(10, 20, colors.grid, colors.grid);
    this.scene.add(this.grid);
    this.scene.add(new THREE.AxesHelper(0.5));
    this.quad = makeQuad(colors, this.arm);
    this.scene.add(this.quad, this.ghosts);
    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.addEventListener('change', () => (this.dirty = true));
    this.resetCamera();
    this.ro = new ResizeObserver(() => this.resize());
    this.ro.observe(parent);
    this.resize();
    const loop = () => {
      this.raf = requestAnimationFrame(loop);
      if (this.dirty) {
        this.controls.update();
        this.renderer.render(this.scene, this.camera);
        this.frames += 1;
        this.dirty = false;
      }
    };
    this.raf = requestAnimationFrame(loop);
  }

  /** Forces a frame every animation frame (used while playing and for the fps test). */
  invalidate(): void {
    this.dirty = true;
  }

  setRun(run: CompactRun): void {
    this.run = run;
    const t = column(run, 't_s');
    const [x, y, z] = ['pos_n1_m', 'pos_n2_m', 'pos_n3_m'].map((n) => column(run, n)) as [number[], number[], number[]];
    const pts = new Float32Array(t.length * 3);
    for (let i = 0; i < t.length; i++) pts.set(toThree(x[i]!, y[i]!, z[i]!), i * 3);
    // One line object for the life of the view; only its vertex buffer changes.
    if (!this.path) {
      this.path = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: this.colors.path }));
      this.path.frustumCulled = false;
      this.scene.add(this.path);
    }
    const geo = this.path.geometry;
    const attr = geo.getAttribute('position') as THREE.BufferAttribute | undefined;
    if (attr && attr.array.length === pts.length) {
      (attr.array as Float32Array).set(pts);
      attr.needsUpdate = true;
    } else {
      geo.setAttribute('position', new THREE.BufferAttribute(pts, 3));
    }
    geo.setDrawRange(0, t.length);
    if (!this.framed) {
      this.framed = true;
      this.resetCamera();
    }
    this.dirty = true;
  }

  /** Places the vehicle at time `time` (s). */
  setTime(time: number): void {
    if (!this.run) return;
    this.place(this.quad, time);
    if (this.mode === 'follow') {
      const p = this.quad.position;
      const d = p.clone().sub(this.lastTarget);
      this.camera.position.add(d);
      this.controls.target.copy(p);
      this.lastTarget.copy(p);
    }
    this.dirty = true;
  }

  /** Time-lapse composite: the vehicle drawn at `n` evenly spaced times in [t0, t1]. */
  setTimeLapse(on: boolean, n: number, t0: number, t1: number): void {
    for (const c of [...this.ghosts.children]) this.ghosts.remove(c);
    if (on && this.run) {
      for (const t of evenTimes(t0, t1, n)) {
        const g = makeQuad({ ...this.colors, body: this.colors.path }, this.arm);
        this.place(g, t);
        this.ghosts.add(g);
      }
    }
    this.quad.visible = !on;
    this.dirty = true;
  }

  setMode(mode: CameraMode): void {
    this.mode = mode;
    this.lastTarget.copy(this.quad.position);
    if (mode === 'follow') this.controls.target.copy(this.quad.position);
    this.dirty = true;
  }

  resetCamera(): void {
    const run = this.run;
    let center = new THREE.Vector3(0, 2, 0);
    let r = 1.5;
    const geo = this.path?.geometry;
    if (run && geo) {
      // Frame the whole trajectory.
      geo.computeBoundingSphere();
      const s = geo.boundingSphere;
      if (s && Number.isFinite(s.radius)) {
        center = s.center.clone();
        r = Math.max(1.2, s.radius);
      }
    }
    this.camera.position.set(center.x + r * 1.5, center.y + r * 0.5, center.z + r * 1.5);
    this.controls.target.copy(center);
    this.lastTarget.copy(this.quad.position);
    this.controls.update();
    this.dirty = true;
  }

  dispose(): void {
    cancelAnimationFrame(this.raf);
    this.ro.disconnect();
    this.controls.dispose();
    this.scene.traverse((o) => {
      const m = o as THREE.Mesh;
      m.geometry?.dispose();
      const mat = m.material as THREE.Material | THREE.Material[] | undefined;
      if (Array.isArray(mat)) mat.forEach((x) => x.dispose());
      else mat?.dispose();
    });
    this.renderer.dispose();
    this.canvas.remove();
  }

  private place(obj: THREE.Object3D, time: number): void {
    const run = this.run!;
    const t = column(run, 't_s');
    const i = indexAt(t, time);
    const c = (n: string) => column(run, n)[i] ?? 0;
    obj.position.set(...toThree(c('pos_n1_m'), c('pos_n2_m'), c('pos_n3_m')));
    const q = quatToThree(c('q0'), c('q1'), c('q2'), c('q3'));
    obj.quaternion.set(q[0], q[1], q[2], q[3]).normalize();
  }

  private resize(): void {
    const p = this.canvas.parentElement;
    if (!p) return;
    // The box's size is set by CSS (16:9, at most 420 px high); the canvas fills it.
    const w = Math.max(100, p.clientWidth);
    const hgt = Math.max(100, p.clientHeight);
    if (w === this.size[0] && hgt === this.size[1]) return;
    this.size = [w, hgt];
    this.renderer.setSize(w, hgt, true);
    this.camera.aspect = w / hgt;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }
}
