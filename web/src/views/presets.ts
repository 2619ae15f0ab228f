// Presets and sharing: the library, saved presets, save → permalink, fork,
// import/export JSON, diff against the current settings before loading.

import type { App } from '../app';
import type { PresetFile, RunConfig } from '../api/types';
import { api, toApiError } from '../api/http';
import { diffConfigs, showValue } from '../state/diff';
import { clone } from '../state/patch';
import { permalink } from '../state/codec';
import { download, fill, h, nextId } from '../ui/dom';

/** Parses an exported preset file or a bare RunConfig. */
export function parsePresetFile(text: string): PresetFile {
  const v = JSON.parse(text) as Partial<PresetFile> & Partial<RunConfig>;
  if (v && typeof v === 'object' && v.aerobat_preset === 1 && v.config) {
    return {
      aerobat_preset: 1,
      title: String(v.title ?? ''),
      description: String(v.description ?? ''),
      config: v.config,
      forked_from: v.forked_from ?? null,
    };
  }
  if (v && typeof v === 'object' && v.maneuver && v.vehicle) {
    const c = v as RunConfig;
    return { aerobat_preset: 1, title: c.title ?? '', description: c.description ?? '', config: c, forked_from: null };
  }
  throw new Error('not an Aerobat preset file (expected {"aerobat_preset": 1, "config": …} or a RunConfig)');
}

/** URL of a preset's thumbnail (`GET /api/presets/{id}/thumbnail.png`; shipped or stored id). */
export function thumbnailUrl(id: string, size = '320x180', camera = 'oblique'): string {
  const q = new URLSearchParams({ size, camera });
  return `/api/presets/${encodeURIComponent(id)}/thumbnail.png?${q.toString()}`;
}

/**
 * A lazily loaded thumbnail of a preset's simulated trajectory. When the
 * server cannot render (503: no GPU driver; 404) the image is hidden, so no
 * broken-image icon is left and the list works as before.
 */
export function thumbnail(id: string, title: string): HTMLImageElement {
  const img = h('img.thumb', {
    src: thumbnailUrl(id),
    loading: 'lazy',
    decoding: 'async',
    width: 160,
    height: 90,
    alt: `Simulated trajectory of ${title}`,
    'data-thumbnail': id,
  });
  img.addEventListener('error', () => {
    img.hidden = true;
  });
  return img;
}

export function exportFile(app: App): PresetFile {
  const c = app.store.config;
  return {
    aerobat_preset: 1,
    title: app.preset?.title ?? c.title ?? '',
    description: app.preset?.description ?? c.description ?? '',
    config: clone(c),
    forked_from: app.preset ? { id: app.preset.id, revision: app.preset.revision } : null,
  };
}

/** Shows the diff of `next` against the current settings; resolves true to load. */
export function confirmLoad(app: App, title: string, next: RunConfig): Promise<boolean> {
  const d = diffConfigs(app.store.config, next);
  const dlg = h('dialog.diff', { 'aria-labelledby': 'diff-title' });
  const rows = d.map((e) =>
    h('tr', {}, h('th', { scope: 'row' }, h('code', {}, e.path)), h('td', {}, showValue(e.before)), h('td', {}, showValue(e.after))),
  );
  return new Promise((resolve) => {
    const done = (v: boolean) => {
      dlg.close();
      dlg.remove();
      resolve(v);
    };
    dlg.append(
      h('h2#diff-title', {}, `Load “${title}”?`),
      d.length === 0
        ? h('p', {}, 'Same settings as now.')
        : h(
            'div.diff-scroll',
            {},
            h(
              'table.diff-table',
              {},
              h('caption', {}, `${d.length} setting${d.length === 1 ? '' : 's'} change`),
              h('thead', {}, h('tr', {}, h('th', {}, 'setting'), h('th', {}, 'now'), h('th', {}, 'after loading'))),
              h('tbody', {}, rows),
            ),
          ),
      h(
        'div.row',
        {},
        h('button.primary', { type: 'button', id: 'diff-load', onclick: () => done(true) }, 'Load'),
        h('button', { type: 'button', onclick: () => done(false) }, 'Cancel'),
      ),
    );
    dlg.addEventListener('cancel', () => done(false));
    document.body.append(dlg);
    dlg.showModal();
  });
}

export class PresetsPanel {
  readonly el: HTMLElement;
  private app: App;
  private msg: HTMLElement;
  private savedList: HTMLElement;

  constructor(app: App) {
    this.app = app;
    this.msg = h('div.notice', { id: 'preset-msg', role: 'status' });
    this.savedList = h('ul.preset-list', { id: 'saved-list' });
    this.el = h('section.panel', { 'aria-label': 'Presets', id: 'presets-panel' });
    app.ev.on('loaded', () => this.render());
  }

  render(): void {
    const app = this.app;
    const lib = h(
      'ul.preset-list',
      { id: 'library-list' },
      app.library.map((p) =>
        h(
          'li',
          {},
          thumbnail(p.id, p.title),
          h('button.link', { type: 'button', 'data-library': p.id, onclick: () => void this.loadConfig(p.title, p.config, null) }, p.title),
          h('p.desc', {}, p.description),
        ),
      ),
    );
    const titleId = nextId('title');
    const descId = nextId('desc');
    const title = h('input', { id: titleId, type: 'text', value: app.preset?.title ?? app.store.config.title ?? '', required: true });
    const desc = h('textarea', { id: descId, rows: 2 }, app.preset?.description ?? app.store.config.description ?? '');
    const fileId = nextId('file');
    const file = h('input', { id: fileId, type: 'file', accept: 'application/json,.json', 'data-testid': 'import-file' });
    file.addEventListener('change', () => void this.importFile(file));
    const searchId = nextId('q');
    const search = h('input', { id: searchId, type: 'search', placeholder: 'search saved presets' });
    search.addEventListener('change', () => void this.search(search.value));
    this.el.replaceChildren(
      h(
        'fieldset',
        {},
        h('legend', {}, 'Save and share'),
        app.preset ? h('p.hint', {}, 'Loaded from ', h('a', { href: `/p/${app.preset.id}`, id: 'current-permalink' }, `/p/${app.preset.id}`), ` (revision ${app.preset.revision})`) : null,
        h('div.field', {}, h('label', { for: titleId }, 'title'), title),
        h('div.field', {}, h('label', { for: descId }, 'description'), desc),
        h(
          'div.row',
          {},
          h('button.primary', { type: 'button', id: 'save-preset', onclick: () => void this.save(title.value, desc.value) }, 'Save → permalink'),
          h(
            'button',
            {
              type: 'button',
              id: 'save-revision',
              disabled: !app.preset || !localStorage.getItem(`aerobat-token-${app.preset.id}`),
              title: 'Only the browser that saved a preset holds its owner token',
              onclick: () => void this.saveRevision(title.value, desc.value),
            },
            'Save as new revision',
          ),
          h('button', { type: 'button', id: 'fork-preset', disabled: !app.preset, onclick: () => void this.fork(title.value) }, 'Fork'),
          h('button', { type: 'button', id: 'export-preset', onclick: () => this.export() }, 'Export JSON'),
          h('label.button', { for: fileId }, 'Import JSON…'),
          file,
        ),
        this.msg,
      ),
      h('fieldset', {}, h('legend', {}, 'Library (the seed’s maneuvers)'), lib),
      h('fieldset', {}, h('legend', {}, 'Saved presets'), h('div.field', {}, h('label', { for: searchId }, 'search'), search), this.savedList),
    );
    void this.search('');
  }

  async loadConfig(title: string, config: RunConfig, preset: App['preset']): Promise<void> {
    if (!(await confirmLoad(this.app, title, config))) return;
    this.app.preset = preset;
    this.app.store.set(config, { label: `load ${title}` });
    this.app.ev.emit('loaded', { presetId: preset?.id ?? null });
    history.replaceState(null, '', preset ? `/p/${preset.id}` : '/');
  }

  private say(text: string, link?: string): void {
    this.msg.replaceChildren(text, link ? h('a', { href: link, id: 'permalink' }, link) : '');
  }

  private async save(title: string, description: string): Promise<void> {
    if (!title.trim()) {
      this.say('A title is needed to save.');
      return;
    }
    this.say('Saving…');
    try {
      const p = await api.savePreset(title.trim(), description, this.app.store.config);
      if (p.owner_token) localStorage.setItem(`aerobat-token-${p.id}`, p.owner_token);
      this.app.preset = { id: p.id, revision: p.revision, title: p.title, description: p.description };
      history.replaceState(null, '', `/p/${p.id}`);
      this.render();
      this.say('Saved. Permalink: ', permalink(location.origin, { kind: 'preset', id: p.id }));
    } catch (e) {
      this.say(`Could not save: ${toApiError(e).message}`);
    }
  }

  private async saveRevision(title: string, description: string): Promise<void> {
    const cur = this.app.preset;
    const token = cur ? localStorage.getItem(`aerobat-token-${cur.id}`) : null;
    if (!cur || !token) return;
    try {
      const p = await api.updatePreset(cur.id, token, cur.revision, title.trim() || cur.title, description, this.app.store.config);
      this.app.preset = { id: p.id, revision: p.revision, title: p.title, description: p.description };
      this.render();
      this.say(`Saved revision ${p.revision}. Permalink: `, permalink(location.origin, { kind: 'preset', id: p.id }));
    } catch (e) {
      this.say(`Could not save the revision: ${toApiError(e).message}`);
    }
  }

  private async fork(title: string): Promise<void> {
    const cur = this.app.preset;
    if (!cur) return;
    try {
      const p = await api.forkPreset(cur.id, title ? `${title} (fork)` : undefined);
      if (p.owner_token) localStorage.setItem(`aerobat-token-${p.id}`, p.owner_token);
      this.app.preset = { id: p.id, revision: p.revision, title: p.title, description: p.description };
      history.replaceState(null, '', `/p/${p.id}`);
      this.render();
      this.say('Forked. Permalink: ', permalink(location.origin, { kind: 'preset', id: p.id }));
    } catch (e) {
      this.say(`Could not fork: ${toApiError(e).message}`);
    }
  }

  private export(): void {
    const f = exportFile(this.app);
    const name = (f.title || f.config.maneuver.name || 'aerobat-preset').replace(/[^A-Za-z0-9_-]+/g, '-').toLowerCase();
    download(`${name}.json`, JSON.stringify(f, null, 2));
    this.say('Exported.');
  }

  private async importFile(input: HTMLInputElement): Promise<void> {
    const f = input.files?.[0];
    input.value = '';
    if (!f) return;
    try {
      const parsed = parsePresetFile(await f.text());
      await this.loadConfig(parsed.title || f.name, parsed.config, null);
      this.say(`Imported ${f.name}.`);
    } catch (e) {
      this.say(`Could not import ${f.name}: ${e instanceof Error ? e.message : String(e)}`);
    }
  }

  private async search(q: string): Promise<void> {
    try {
      const res = await api.listPresets(q);
      fill(
        this.savedList,
        ...res.items.map((p) =>
          h(
            'li',
            {},
            thumbnail(p.id, p.title || p.id),
            h('button.link', { type: 'button', onclick: () => void this.openSaved(p.id) }, p.title || p.id),
            ' ',
            h('a', { href: `/p/${p.id}` }, `/p/${p.id}`),
          ),
        ),
        res.total === 0 ? h('li.hint', {}, 'none yet') : null,
      );
    } catch (e) {
      this.savedList.replaceChildren(h('li.hint', {}, `list unavailable: ${toApiError(e).message}`));
    }
  }

  private async openSaved(id: string): Promise<void> {
    try {
      const p = await api.getPreset(id);
      await this.loadConfig(p.title, p.config, { id: p.id, revision: p.revision, title: p.title, description: p.description });
    } catch (e) {
      this.say(`Could not open ${id}: ${toApiError(e).message}`);
    }
  }
}
