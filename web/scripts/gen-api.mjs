// Generates web/src/api/generated/openapi.ts from the server's OpenAPI 3
// document (`aerobat openapi`), or with --check fails when the committed file
// differs from what the current server would generate.
// The binary is ../target/release/aerobat, or $AEROBAT_BIN.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import openapiTS, { astToString } from 'openapi-typescript';

const web = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const target = join(web, 'src/api/generated/openapi.ts');
const bin = process.env.AEROBAT_BIN ?? resolve(web, '../target/release/aerobat');
const check = process.argv.includes('--check');

const HEADER =
  '// GENERATED FILE, do not edit. `npm run gen:api` writes it with openapi-typescript\n' +
  '// from the OpenAPI document of `aerobat openapi` (server/app); `npm run check:api`\n' +
  '// (part of ./dev test) fails when it is stale.\n';

if (!existsSync(bin)) {
  console.error(`gen-api: no server binary at ${bin}; build it (cargo build --release --workspace) or set AEROBAT_BIN`);
  process.exit(2);
}
const tmp = mkdtempSync(join(tmpdir(), 'aerobat-openapi-'));
let text;
try {
  const doc = join(tmp, 'openapi.json');
  execFileSync(bin, ['openapi', '--out', doc], { stdio: ['ignore', 'ignore', 'inherit'] });
  const ast = await openapiTS(pathToFileURL(doc), { alphabetize: true, arrayLength: true });
  text = HEADER + astToString(ast);
} finally {
  rmSync(tmp, { recursive: true, force: true });
}

if (check) {
  const committed = existsSync(target) ? readFileSync(target, 'utf8') : '';
  if (committed !== text) {
    console.error(
      'check:api: web/src/api/generated/openapi.ts is stale: the server\'s OpenAPI document has changed.\n' +
        'Run `npm run gen:api` in web/ (after building the server) and commit the result.',
    );
    process.exit(1);
  }
  console.warn('check:api: web/src/api/generated/openapi.ts matches the server');
} else {
  writeFileSync(target, text);
  console.warn(`gen:api: wrote ${target}`);
}
