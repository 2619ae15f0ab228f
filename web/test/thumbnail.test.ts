import { describe, expect, it } from 'vitest';
import { thumbnailUrl } from '../src/views/presets';

describe('preset thumbnails', () => {
  it('asks the server for a 320x180 oblique PNG of the preset', () => {
    expect(thumbnailUrl('triple-flip')).toBe('/api/presets/triple-flip/thumbnail.png?size=320x180&camera=oblique');
    expect(thumbnailUrl('k3J9xq2bT1aZ', '640x360', 'top')).toBe('/api/presets/k3J9xq2bT1aZ/thumbnail.png?size=640x360&camera=top');
  });
  it('escapes the id', () => {
    expect(thumbnailUrl('a/b?c')).toBe('/api/presets/a%2Fb%3Fc/thumbnail.png?size=320x180&camera=oblique');
  });
});
