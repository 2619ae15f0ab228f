// The flapping-wing view's 3D scene (lazy chunk, shares three.js with
// scene3d.ts): the trajectory, the reference, and a two- or four-winged
// robot built from boxes and wing plates sized by the run's vehicle
// (wingspan, wing height), magnified by MODEL_SCALE so a 3 cm robot shows in
// a 10 cm flight. Frames as coords.ts: N (n3 up) → three.js (n1, n3, −n2).

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { indexAt } from '../plots/data';
import { quatToThree, toThree } from './coords';

/** How much larger than life the robot is drawn (the view states it). */
export const MODEL_SCALE = 2;

export interface FlapperColors {
  background: string;
  grid: string;
  path: string;
  reference: string;
  body: string;
  wing: string;
  forward: string;
}

export interface FlapperTrack {
  t_s: number[];
  /** Columns of N positions (n1, n2, n3), m. */
  pos: number[][];
  ref: number[][];
  /** Columns of q_world_from_body (scalar first). */
  quat: number[][];
  wings: number;
  wingspan_m: number;
  wing_height_m: number;
}

/** The robot at life size (the caller scales it): a body along b3, its wings above the centre of mass. */
export function makeFlapper(c: FlapperColors, wings: number, span: number, wingHeight: number): THREE.Group {
  const g = new THREE.Group();
  g.name = wings === 2 ? 'two-winged robot' : `${wings}-winged robot`;
  const bodyMat = new THREE.MeshStandardMaterial({ color: c.body, roughness: 0.6 });
  const wingMat = new THREE.MeshStandardMaterial({ color: c.wing, transparent: true, opacity: 0.55, side: THREE.DoubleSide });
  const h = Math.max(span * 0.45, wingHeight * 1.6);
  // Body: a slender box along b3 (three.js y) from the legs to the wing roots.
  const body = new THREE.Mesh(new THREE.BoxGeometry(span * 0.12, h, span * 0.12), bodyMat);
  body.position.y = h / 2 - wingHeight * 0.6;
  g.add(body);
  const wingLen = wings === 2 ? span * 0.45 : span * 0.32;
  const chord = wingLen * 0.4;
  const plate = new THREE.BoxGeometry(wingLen, span * 0.004, chord);
  plate.translate(wingLen / 2 + span * 0.05, 0, 0);
  // Two wings: left and right along b2 (three.js −z is n2); four: the X layout on the diagonals.
  const angles = wings === 2 ? [Math.PI / 2, -Math.PI / 2] : Array.from({ length: wings }, (_, i) => Math.PI / 4 + (i * 2 * Math.PI) / wings);
  for (const a of angles) {
    const w = new THREE.Mesh(plate, wingMat);
    w.name = 'wing';
    w.rotation.y = a;
    w.position.y = wingHeight;
    g.add(w);
  }
  // Forward marker along b1 (three.js +x).
  const fwd = new THREE.Mesh(new THREE.ConeGeometry(span * 0.04, span * 0.14, 10), new THREE.MeshStandardMaterial({ color: c.forward }));
  fwd.rotation.z = -Math.PI / 2;
  fwd.position.set(span * 0.12, wingHeight * 0.3, 0);
  g.add(fwd);
  return g;
}

export class FlapperScene {
  readonly canvas: HTMLCanvasElement;
  private renderer: THREE.WebGLRenderer;
  private scene = new THREE.Scene();
  private camera = new THREE.PerspectiveCamera(45, 1, 0.001, 50);
  private controls: OrbitControls;
  private robot: THREE.Group | null = null;
  private robotKey = '';
  private path: THREE.Line;
  private ref: THREE.Line;
  private track: FlapperTrack | null = null;
  private ro: ResizeObserver;
  private raf = 0;
  private dirty = true;
  private framed = false;
  private colors: FlapperColors;
  /** Frames drawn. */
  frames = 0;

  constructor(parent: HTMLElement, colors: FlapperColors, antialias: boolean) {
    this.colors = colors;
    this.renderer = new THREE.WebGLRenderer({ antialias, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio));
    this.canvas = this.renderer.domElement;
    this.canvas.setAttribute('role', 'img');
    this.canvas.setAttribute('aria-label', '3D view of the flapping-wing robot along its trajectory');
    parent.append(this.canvas);
    this.scene.background = new THREE.Color(colors.background);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(0.3, 0.6, 0.2);
    this.scene.add(sun);
    // 0.5 m square, 1 cm cells.
    this.scene.add(new THREE.GridHelper(0.5, 50, colors.grid, colors.grid));
    this.scene.add(new THREE.AxesHelper(0.02));
    this.path = this.line(colors.path);
    this.ref = this.line(colors.reference);
    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.addEventListener('change', () => (this.dirty = true));
    this.camera.position.set(0.25, 0.2, 0.3);
    this.controls.target.set(0, 0.08, 0);
    this.ro = new ResizeObserver(() => this.resize());
    this.ro.observe(parent);
    this.resize();
    const loop = () => {
      this.raf = requestAnimationFrame(loop);
      if (!this.dirty) return;
      this.controls.update();
      this.renderer.render(this.scene, this.camera);
      this.frames += 1;
      this.dirty = false;
    };
    this.raf = requestAnimationFrame(loop);
  }

  private line(color: string): THREE.Line {
    const l = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color }));
    l.frustumCulled = false;
    this.scene.add(l);
    return l;
  }

  private static points(cols: number[][], n: number): Float32Array {
    const pts = new Float32Array(n * 3);
    for (let i = 0; i < n; i++) pts.set(toThree(cols[0]?.[i] ?? 0, cols[1]?.[i] ?? 0, cols[2]?.[i] ?? 0), i * 3);
    return pts;
  }

  setTrack(track: FlapperTrack): void {
    this.track = track;
    const n = track.t_s.length;
    this.path.geometry.setAttribute('position', new THREE.BufferAttribute(FlapperScene.points(track.pos, n), 3));
    this.ref.geometry.setAttribute('position', new THREE.BufferAttribute(FlapperScene.points(track.ref, n), 3));
    const key = `${track.wings}/${track.wingspan_m}/${track.wing_height_m}`;
    if (key !== this.robotKey) {
      if (this.robot) this.scene.remove(this.robot);
      this.robot = makeFlapper(this.colors, track.wings, track.wingspan_m, track.wing_height_m);
      this.robot.scale.setScalar(MODEL_SCALE);
      this.scene.add(this.robot);
      this.robotKey = key;
    }
    if (!this.framed) {
      this.framed = true;
      this.frame();
    }
    this.dirty = true;
  }

  /** The robot drawn (its name and wing plates), for the tests. */
  get model(): { name: string; wings: number; scale: number } | null {
    if (!this.robot) return null;
    return { name: this.robot.name, wings: this.robot.children.filter((c) => c.name === 'wing').length, scale: this.robot.scale.x };
  }

  /** Points the camera at the trajectory's box. */
  frame(): void {
    if (!this.track) return;
    const box = new THREE.Box3();
    const n = this.track.t_s.length;
    const p = this.track.pos;
    for (let i = 0; i < n; i++) box.expandByPoint(new THREE.Vector3(...toThree(p[0]?.[i] ?? 0, p[1]?.[i] ?? 0, p[2]?.[i] ?? 0)));
    const c = box.getCenter(new THREE.Vector3());
    const r = Math.max(0.06, box.getSize(new THREE.Vector3()).length());
    this.controls.target.copy(c);
    this.camera.position.set(c.x + r * 1.2, c.y + r * 0.6, c.z + r * 1.9);
    this.dirty = true;
  }

  /** Places the robot at time `t` (s). */
  setTime(t: number): void {
    const tr = this.track;
    if (!tr || !this.robot) return;
    const i = indexAt(tr.t_s, t);
    this.robot.position.set(...toThree(tr.pos[0]?.[i] ?? 0, tr.pos[1]?.[i] ?? 0, tr.pos[2]?.[i] ?? 0));
    const q = quatToThree(tr.quat[0]?.[i] ?? 1, tr.quat[1]?.[i] ?? 0, tr.quat[2]?.[i] ?? 0, tr.quat[3]?.[i] ?? 0);
    this.robot.quaternion.set(...q).normalize();
    this.dirty = true;
  }

  private resize(): void {
    const parent = this.canvas.parentElement;
    const w = Math.max(200, parent?.clientWidth ?? 400);
    const hgt = Math.round(w * 0.6);
    this.renderer.setSize(w, hgt, true);
    this.camera.aspect = w / hgt;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  dispose(): void {
    cancelAnimationFrame(this.raf);
    this.ro.disconnect();
    this.controls.dispose();
    this.renderer.dispose();
    this.canvas.remove();
  }
}
