// Boot: read the route, fetch the catalogue, build the views, open the live socket.

import 'uplot/dist/uPlot.min.css';
import './style.css';
import { App, vehicleId } from './app';
import { api, toApiError } from './api/http';
import type { ApiErrorBody, RunConfig } from './api/types';
import { parseRoute } from './state/codec';
import { clearFieldErrors, configPath, showFieldError } from './ui/fields';
import { fill, h, nextId } from './ui/dom';
import { ResultsView } from './views/results';
import { GainsPanel } from './views/gains';
import { ManeuverPanel } from './views/maneuver';
import { PresetsPanel } from './views/presets';
import { ComparePanel } from './views/compare';
import { InternalsView } from './views/internals';
import { View3D } from './views/view3d';
import { SweepPanel } from './views/sweep';
import { RegionPanel } from './views/region';
import { ReproducePanel } from './views/reproduce';
import { delayedBusy } from './ui/busy';
import { bootFlapping } from './views/flapping';
import { flappingApi } from './api/flapping';

declare global {
  interface Window {
    /** Handles for the e2e tests (read-only use). */
    aerobat?: { app: App; results: ResultsView; maneuver: ManeuverPanel; view3d: View3D; internals: InternalsView; sweep: SweepPanel; region: RegionPanel };
  }
}

function prefersDark(): boolean {
  const saved = localStorage.getItem('aerobat-theme');
  if (saved) return saved === 'dark';
  return window.matchMedia?.('(prefers-color-scheme: dark)').matches ?? false;
}

function fatal(root: HTMLElement, msg: string): void {
  root.replaceChildren(h('div.fatal', { role: 'alert' }, h('h1', {}, 'Aerobat'), h('p', {}, msg)));
}

async function boot(): Promise<void> {
  const root = document.getElementById('app')!;
  root.replaceChildren(h('p.loading', { role: 'status' }, 'Loading the preset library…'));
  const route = parseRoute(location.pathname);
  if (route.kind === 'flapping') {
    await bootFlapping(root, route, prefersDark());
    document.documentElement.dataset.theme = prefersDark() ? 'dark' : 'light';
    return;
  }
  let library, vehicles, flapping;
  try {
    // The flapping-wing robots join the vehicle field's choices (it opens their view); without them the editor still works.
    [library, vehicles, flapping] = await Promise.all([api.library(), api.vehicles(), flappingApi.catalogue().catch(() => null)]);
  } catch (e) {
    fatal(root, `The server did not answer: ${toApiError(e).message}`);
    return;
  }
  let initial: RunConfig | undefined = library.find((p) => p.id === 'triple-flip')?.config ?? library[0]?.config;
  let preset: App['preset'] = null;
  let bootError = '';
  try {
    if (route.kind === 'preset') {
      const p = await api.getPreset(route.id);
      initial = p.config;
      preset = { id: p.id, revision: p.revision, title: p.title, description: p.description };
    } else if (route.kind === 'library') {
      initial = library.find((p) => p.id === route.id)?.config ?? initial;
    } else if (route.kind === 'compare' && route.ids[0]) {
      initial = (await api.getPreset(route.ids[0])).config;
    }
  } catch (e) {
    bootError = `Could not open ${location.pathname}: ${toApiError(e).message}`;
  }
  if (!initial) {
    fatal(root, 'The preset library is empty.');
    return;
  }
  // `/?vehicle=<id>` (the flapping-wing view's vehicle picker): the default preset on that quadrotor.
  const askedVehicle = new URLSearchParams(location.search).get('vehicle');
  if (route.kind === 'home' && askedVehicle && vehicles.some((v) => v.id === askedVehicle)) initial = { ...initial, vehicle: askedVehicle };
  const app = new App(initial, prefersDark());
  app.library = library;
  app.vehicles = vehicles;
  app.flappers = flapping?.vehicles ?? [];
  app.preset = preset;
  document.documentElement.dataset.theme = app.dark ? 'dark' : 'light';

  const results = new ResultsView(app);
  const gains = new GainsPanel(app);
  const maneuver = new ManeuverPanel(app);
  const presets = new PresetsPanel(app);
  const compare = new ComparePanel(app);
  const internals = new InternalsView(app);
  const view3d = new View3D(app);
  const sweep = new SweepPanel(app);
  const region = new RegionPanel(app);
  const reproduce = new ReproducePanel(app);
  window.aerobat = { app, results, maneuver, view3d, internals, sweep, region };

  // ---- header: status, undo/redo, theme ----
  const status = h('span.status', { id: 'live-status', role: 'status', 'aria-live': 'polite' }, 'connecting…');
  const busy = h('span.busy', { id: 'busy', 'aria-hidden': 'true' });
  const rate = h('span.rate', { id: 'rate' });
  const undo = h('button', { type: 'button', id: 'undo', 'aria-keyshortcuts': 'Control+Z' }, 'Undo');
  const redo = h('button', { type: 'button', id: 'redo', 'aria-keyshortcuts': 'Control+Shift+Z' }, 'Redo');
  undo.addEventListener('click', () => app.store.undo());
  redo.addEventListener('click', () => app.store.redo());
  const syncUndo = () => {
    undo.disabled = !app.store.canUndo;
    redo.disabled = !app.store.canRedo;
    undo.title = app.store.undoLabel ? `Undo ${app.store.undoLabel}` : 'Nothing to undo';
    redo.title = app.store.redoLabel ? `Redo ${app.store.redoLabel}` : 'Nothing to redo';
  };
  const theme = h('button', { type: 'button', id: 'theme', 'aria-label': 'Switch between dark and light theme' }, app.dark ? 'Light theme' : 'Dark theme');
  theme.addEventListener('click', () => {
    app.dark = !app.dark;
    localStorage.setItem('aerobat-theme', app.dark ? 'dark' : 'light');
    document.documentElement.dataset.theme = app.dark ? 'dark' : 'light';
    theme.textContent = app.dark ? 'Light theme' : 'Dark theme';
    app.ev.emit('theme', app.dark);
  });
  window.addEventListener('keydown', (e) => {
    const t = e.target as HTMLElement;
    if (t.tagName === 'TEXTAREA' || (t.tagName === 'INPUT' && (t as HTMLInputElement).type === 'text')) return;
    if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === 'z') {
      e.preventDefault();
      if (e.shiftKey) app.store.redo();
      else app.store.undo();
    } else if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === 'y') {
      e.preventDefault();
      app.store.redo();
    }
  });

  // ---- the error banner: server errors in place, with the field ----
  const errBanner = h('div.error-banner', { id: 'run-error', role: 'alert', hidden: true });
  const showError = (err: ApiErrorBody | null) => {
    clearFieldErrors();
    if (!err) {
      errBanner.hidden = true;
      return;
    }
    const placed = err.field ? showFieldError(err.field, err.message) : false;
    errBanner.hidden = false;
    fill(errBanner,
      h('strong', {}, 'The server refused this configuration'),
      err.field ? h('span', {}, ' — field ', h('code', {}, configPath(err.field))) : null,
      `: ${err.message}`,
      placed ? h('span.hint', {}, ' (shown next to the field)') : null,
    );
  };
  app.ev.on('error', showError);
  app.ev.on('status', ({ status: s, detail }) => {
    status.textContent = s === 'open' ? 'live' : detail;
    status.className = `status ${s}`;
  });
  // `data-busy` follows the socket at once; the text shows only for a run
  // slower than BUSY_DELAY_MS (a flashing indicator per 5 ms run would cost
  // a repaint of the page per edit and tell the user nothing).
  app.ev.on('busy', delayedBusy(busy, (on) => (busy.textContent = on ? 'simulating…' : '')));
  app.ev.on('run', () => {
    rate.textContent = `${app.live.rate()} runs/s · ${app.lastElapsedMs.toFixed(1)} ms sim · ${app.lastRoundTripMs.toFixed(0)} ms round trip`;
  });

  // ---- JSON editor (every field, including those without a form) ----
  const jsonId = nextId('json');
  const json = h('textarea.json', { id: jsonId, rows: 18, spellcheck: 'false' });
  const jsonMsg = h('output.err', { role: 'alert' });
  const fillJson = () => (json.value = JSON.stringify(app.store.config, null, 2));
  const applyJson = h('button', { type: 'button' }, 'Apply JSON');
  applyJson.addEventListener('click', () => {
    try {
      app.store.set(JSON.parse(json.value) as RunConfig, { label: 'JSON edit' });
      jsonMsg.textContent = '';
    } catch (e) {
      jsonMsg.textContent = `not valid JSON: ${e instanceof Error ? e.message : String(e)}`;
    }
  });

  // ---- tabs ----
  const tabs: { id: string; label: string; el: HTMLElement }[] = [
    { id: 'gains', label: 'Controller & plant', el: gains.el },
    { id: 'maneuver', label: 'Maneuver', el: maneuver.el },
    { id: 'presets', label: 'Presets', el: presets.el },
    { id: 'sweep', label: 'Sweep', el: sweep.el },
    { id: 'region', label: 'Region', el: region.el },
    { id: 'reproduce', label: 'Reproduction', el: reproduce.el },
    {
      id: 'json',
      label: 'JSON',
      el: h('section.panel', { 'aria-label': 'Configuration as JSON' }, h('label', { for: jsonId }, 'Run configuration (RunConfig)'), json, h('div.row', {}, applyJson), jsonMsg),
    },
  ];
  const tablist = h('div.tabs', { role: 'tablist', 'aria-label': 'Editor' });
  const panels = h('div.tab-panels');
  const select = (id: string) => {
    for (const t of tabs) {
      const on = t.id === id;
      const b = tablist.querySelector<HTMLButtonElement>(`#tab-${t.id}`)!;
      b.setAttribute('aria-selected', String(on));
      b.tabIndex = on ? 0 : -1;
      t.el.hidden = !on;
    }
    if (id === 'json') fillJson();
    if (id === 'gains') gains.show();
    if (id === 'maneuver') maneuver.show();
    if (id === 'region') void region.show();
  };
  tabs.forEach((t, i) => {
    const b = h('button', { type: 'button', role: 'tab', id: `tab-${t.id}`, 'aria-controls': `panel-${t.id}` }, t.label);
    b.addEventListener('click', () => select(t.id));
    b.addEventListener('keydown', (e) => {
      const d = e.key === 'ArrowRight' ? 1 : e.key === 'ArrowLeft' ? -1 : 0;
      if (!d) return;
      const next = tabs[(i + d + tabs.length) % tabs.length]!;
      select(next.id);
      tablist.querySelector<HTMLButtonElement>(`#tab-${next.id}`)?.focus();
    });
    tablist.append(b);
    t.el.id ||= `panel-${t.id}`;
    t.el.setAttribute('role', 'tabpanel');
    t.el.setAttribute('aria-labelledby', `tab-${t.id}`);
    panels.append(t.el);
  });

  fill(
    root,
    h(
      'header.top',
      {},
      h('h1', {}, 'Aerobat'),
      h('span.tagline', {}, 'aerobatic quadrotor flight controllers — every number here is a simulation unless labelled a bound'),
      h('div.spacer'),
      status,
      busy,
      rate,
      undo,
      redo,
      theme,
    ),
    bootError ? h('div.error-banner', { role: 'alert' }, bootError) : null,
    h(
      'main.layout',
      {},
      h('aside.editor', { 'aria-label': 'Editor' }, tablist, panels),
      h('div.output', {}, errBanner, region.plotsEl, sweep.plotsEl, h('div.overview', {}, results.metricsSection, view3d.el), results.el, internals.el, compare.el),
    ),
  );
  select('gains');

  // ---- wiring ----
  let catalogFor = '';
  const loadCatalog = async (vid: string) => {
    if (vid === catalogFor) return;
    catalogFor = vid;
    try {
      [app.controllers, app.settings] = await Promise.all([api.controllers(vid), api.settings(vid)]);
      app.ev.emit('catalog', app.controllers);
    } catch (e) {
      showError(toApiError(e).body);
    }
  };
  // The certificate first: its request leaves before the live run's, so the
  // badge usually updates before the (heavier) plots.
  app.startCertify();
  // While a control is dragged, runs come at 600 samples (about 240 kB instead
  // of 800 kB a message); the gesture's end asks again at full resolution.
  app.store.onGestureEnd(() => app.live.request(app.store.config));
  app.store.subscribe((c) => {
    syncUndo();
    app.live.request(c, app.store.inGesture ? 600 : app.live.maxPoints);
    void loadCatalog(vehicleId(c));
    if (!tabs.find((t) => t.id === 'json')!.el.hidden) fillJson();
  });
  app.group.onScrub = (t) => app.setScrub(t);
  gains.render();
  maneuver.render();
  presets.render();
  compare.render();
  reproduce.render();
  void sweep.render();
  syncUndo();
  void loadCatalog(vehicleId(app.store.config));
  app.startLive();
  if (route.kind === 'compare') await compare.open(route.ids);
}

void boot();
