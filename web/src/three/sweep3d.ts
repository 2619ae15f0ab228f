// 3D point cloud of a sweep (lazy-loaded with three.js, like scene3d.ts), as
// the seed's Figs. 3.1–3.2: x = ρ3/ρ2, z = ρ1/ρ2, height = ρ. Two series:
// ρ_bound (3.2), a bound, and ρ_sim (2.75), a simulation, on one height
// scale so they compare. Render on demand; dispose() frees everything.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { extent, unit, type SweepPoint } from '../state/sweep';

export interface Sweep3DColors {
  background: string;
  grid: string;
  bound: string;
  sim: string;
}

export class Sweep3D {
  readonly canvas: HTMLCanvasElement;
  private renderer: THREE.WebGLRenderer;
  private scene = new THREE.Scene();
  private camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
  private controls: OrbitControls;
  private clouds = new THREE.Group();
  private colors: Sweep3DColors;
  private ro: ResizeObserver;
  private raf = 0;
  private dirty = true;
  private size: [number, number] = [0, 0];
  /** Frames drawn (for the e2e check that the plot draws). */
  frames = 0;
  /** Points in the clouds now: [ρ_bound, ρ_sim]. */
  counts: [number, number] = [0, 0];

  constructor(parent: HTMLElement, colors: Sweep3DColors) {
    this.colors = colors;
    this.renderer = new THREE.WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio));
    this.canvas = this.renderer.domElement;
    this.canvas.setAttribute('role', 'img');
    this.canvas.setAttribute('aria-label', '3D point cloud: ρ_bound (bound) and ρ_sim (simulation) against ρ3/ρ2 and ρ1/ρ2');
    parent.append(this.canvas);
    this.scene.background = new THREE.Color(colors.background);
    const grid = new THREE.GridHelper(1, 10, colors.grid, colors.grid);
    grid.position.set(0.5, 0, 0.5);
    this.scene.add(grid);
    // the unit box's vertical edges, so heights read against something
    const edges = new THREE.LineSegments(
      new THREE.EdgesGeometry(new THREE.BoxGeometry(1, 1, 1)),
      new THREE.LineBasicMaterial({ color: colors.grid }),
    );
    edges.position.set(0.5, 0.5, 0.5);
    this.scene.add(edges, this.clouds);
    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.addEventListener('change', () => (this.dirty = true));
    this.camera.position.set(2.1, 1.5, 2.2);
    this.controls.target.set(0.5, 0.4, 0.5);
    this.controls.update();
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

  /** Replaces the clouds with these points. */
  setPoints(points: SweepPoint[]): void {
    for (const c of [...this.clouds.children]) {
      const p = c as THREE.Points;
      p.geometry.dispose();
      (p.material as THREE.Material).dispose();
      this.clouds.remove(c);
    }
    const xs = extent(points.map((p) => p.rho3_over_rho2_per_s));
    const zs = extent(points.map((p) => p.rho1_over_rho2));
    const hs = extent(points.flatMap((p) => [p.rho_bound_rad ?? null, p.rho_sim_rad ?? null]));
    this.counts = [0, 0];
    if (!xs || !zs || !hs) {
      this.dirty = true;
      return;
    }
    const series: ['rho_bound_rad' | 'rho_sim_rad', string, number][] = [
      ['rho_bound_rad', this.colors.bound, 0],
      ['rho_sim_rad', this.colors.sim, 1],
    ];
    for (const [key, color, k] of series) {
      const pos: number[] = [];
      for (const p of points) {
        const v = p[key];
        if (v == null || !Number.isFinite(v)) continue;
        pos.push(unit(p.rho3_over_rho2_per_s, xs), unit(v, hs), unit(p.rho1_over_rho2, zs));
      }
      this.counts[k] = pos.length / 3;
      if (pos.length === 0) continue;
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(pos), 3));
      const mat = new THREE.PointsMaterial({ color, size: 4, sizeAttenuation: false });
      this.clouds.add(new THREE.Points(geo, mat));
    }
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

  private resize(): void {
    const p = this.canvas.parentElement;
    if (!p) return;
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
