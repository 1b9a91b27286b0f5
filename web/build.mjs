// Bundles the viewer (src/main.js with three.js, urdf-loader and uPlot) into one page template:
//   node build.mjs OUT_DIR
// writes OUT_DIR/viewer.html: src/page.html with the bundle gzip-compressed and base64-encoded inside it (the page
// unpacks it with the browser's DecompressionStream), and the placeholder __RMPKIT_DATA__ where rmpkit puts a run's
// data. Prints the sizes; the page needs nothing from the network.
import { build } from 'esbuild';
import { gzipSync } from 'node:zlib';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const outDir = process.argv[2];
if (!outDir) {
  console.error('usage: node build.mjs OUT_DIR');
  process.exit(2);
}

const result = await build({
  entryPoints: [join(here, 'src/main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['chrome100', 'firefox113', 'safari16.4'],
  write: false,
  legalComments: 'eof',
  logLevel: 'warning',
});
const bundle = result.outputFiles[0].contents;
const packed = gzipSync(bundle, { level: 9 }).toString('base64');
const css = readFileSync(join(here, 'src/viewer.css'), 'utf8');
const uplotCss = readFileSync(join(here, 'node_modules/uplot/dist/uPlot.min.css'), 'utf8');
const page = readFileSync(join(here, 'src/page.html'), 'utf8')
  .replace('__RMPKIT_STYLE__', () => uplotCss + '\n' + css)
  .replace('__RMPKIT_BUNDLE__', () => packed);
if (!page.includes('__RMPKIT_DATA__')) throw new Error('src/page.html lost its __RMPKIT_DATA__ placeholder');
mkdirSync(outDir, { recursive: true });
writeFileSync(join(outDir, 'viewer.html'), page);
const kib = (n) => (n / 1024).toFixed(0) + ' KiB';
console.log(`rmpkit viewer: script ${kib(bundle.length)} minified, ${kib(packed.length)} packed; ` +
            `page template ${kib(Buffer.byteLength(page))} (${join(outDir, 'viewer.html')})`);
