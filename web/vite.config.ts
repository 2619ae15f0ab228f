import { defineConfig } from 'vitest/config';

// The server (`aerobat serve --web-dir web/dist`) serves the bundle with SPA
// fallback; in `npm run dev` the API is proxied to AEROBAT_API (default :8080).
const api = process.env.AEROBAT_API ?? 'http://127.0.0.1:8080';

export default defineConfig({
  base: '/',
  build: {
    target: 'es2022',
    sourcemap: false,
    chunkSizeWarningLimit: 800,
  },
  server: {
    proxy: {
      '/api': { target: api, ws: true, changeOrigin: true },
      '/healthz': { target: api },
    },
  },
  test: {
    include: ['test/**/*.test.ts'],
    environment: 'node',
  },
});
