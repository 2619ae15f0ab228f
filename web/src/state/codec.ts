// What the address bar says: `/` (the default preset), `/p/<id>` (a saved
// preset), `/l/<library-id>`, `/compare/<id>,<id>,...` (pinned runs);
// `/flapping` (the flapping-wing view), `/flapping/<preset-id>` (a shipped
// flapping-wing preset), `/flapping/robot/<robot-id>` (a robot's first preset).

export type Route =
  | { kind: 'home' }
  | { kind: 'preset'; id: string }
  | { kind: 'library'; id: string }
  | { kind: 'compare'; ids: string[] }
  | { kind: 'flapping' }
  | { kind: 'flapping'; preset: string }
  | { kind: 'flapping'; robot: string };

const ID = /^[A-Za-z0-9_-]{1,64}$/;

export function parseRoute(pathname: string): Route {
  const parts = pathname.split('/').filter(Boolean).map(decodeURIComponent);
  if (parts[0] === 'p' && parts[1] && ID.test(parts[1])) return { kind: 'preset', id: parts[1] };
  if (parts[0] === 'l' && parts[1] && ID.test(parts[1])) return { kind: 'library', id: parts[1] };
  if (parts[0] === 'flapping') {
    if (parts[1] === 'robot' && parts[2] && ID.test(parts[2])) return { kind: 'flapping', robot: parts[2] };
    if (parts[1] && parts[1] !== 'robot' && ID.test(parts[1])) return { kind: 'flapping', preset: parts[1] };
    return { kind: 'flapping' };
  }
  if (parts[0] === 'compare' && parts[1]) {
    const ids = parts[1].split(',').filter((x) => ID.test(x));
    if (ids.length > 0) return { kind: 'compare', ids };
  }
  return { kind: 'home' };
}

export function routePath(r: Route): string {
  switch (r.kind) {
    case 'home':
      return '/';
    case 'preset':
      return `/p/${encodeURIComponent(r.id)}`;
    case 'library':
      return `/l/${encodeURIComponent(r.id)}`;
    case 'compare':
      return `/compare/${r.ids.map(encodeURIComponent).join(',')}`;
    case 'flapping':
      if ('preset' in r) return `/flapping/${encodeURIComponent(r.preset)}`;
      if ('robot' in r) return `/flapping/robot/${encodeURIComponent(r.robot)}`;
      return '/flapping';
  }
}

/** Absolute link for sharing. */
export function permalink(origin: string, r: Route): string {
  return origin.replace(/\/$/, '') + routePath(r);
}
