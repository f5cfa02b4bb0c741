// A three.js GLTFLoader plugin for EXT_gencode_compression (extension_spec/README.md), for the
// stock GLTFLoader (three r150+; no patched three.js):
//
//   import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
//   import { createDecoder } from 'gencode-web';
//   import { GLTFGencodeExtension } from 'gencode-web/three';
//   const decoder = await createDecoder({ module: 'core' }); // or a GencodeWorkerPool
//   const loader = new GLTFLoader().register((parser) => new GLTFGencodeExtension(parser, decoder));
//   const gltf = await loader.loadAsync('scene.glb');
//
// How it hooks in: GLTFLoader asks its plugins nothing per accessor, but it fetches every
// accessor through parser.getDependency('accessor', i), which looks in parser.cache first. In
// beforeRoot() (after the cache is cleared, before the scene is built) the plugin puts an entry
// for every accessor a compressed primitive codes: a lazy thenable that, when the loader first
// asks for it, reads the primitive's stream (one decode per primitive, whichever accessor is asked
// first), checks it against the primitive (the spec's "Decoding a primitive" checks) and resolves
// to a BufferAttribute of the accessor's own component type. So triangles, lines, points, every
// attribute, morph targets and skins all go through the loader's own code paths, and a fallback
// buffer is never fetched.
//
// With no decoder (null), an asset that only "uses" the extension loads its fallback data, and
// one that requires it fails with a message naming the extension.
import { BufferAttribute } from 'three';

import { keepInDomain, positionArray } from '../domain.js';

export const EXTENSION_NAME = 'EXT_gencode_compression';

const TYPE_SIZES = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const COMPONENT_ARRAYS = {
  5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array,
};
const INDEX_MAX = { 5121: 0xff, 5123: 0xffff, 5125: 0xffffffff };
const MODE_CELL_SIZE = { 0: 0, 1: 2, 4: 3 };

function lazy(start) {
  let promise = null;
  const get = () => (promise ||= start());
  return { then: (a, b) => get().then(a, b), catch: (b) => get().catch(b), finally: (f) => get().finally(f) };
}

export class GLTFGencodeExtension {
  /**
   * @param {object} parser  the GLTFParser (GLTFLoader.register's argument)
   * @param {object|null} decoder  a Decoder (createDecoder) or a GencodeWorkerPool: anything with
   *   decode(bytes, options) returning the result or a promise of it
   * @param {object} [options]
   * @param {object} [options.limits]  decoder limits for this asset (DEFAULT_LIMITS' keys)
   * @param {(stats: object) => void} [options.onDecode]  called after each primitive's decode with
   *   { mesh, primitive, streamBytes, vertices, cells, milliseconds }
   */
  constructor(parser, decoder, options = {}) {
    this.name = EXTENSION_NAME;
    this.parser = parser;
    this.decoder = decoder;
    this.options = options;
    /** Per decoded primitive: { mesh, primitive, streamBytes, vertices, cells, milliseconds }. */
    this.stats = [];
  }

  /** Shorthand: loader.register((parser) => new GLTFGencodeExtension(parser, decoder, options)). */
  static register(loader, decoder, options) {
    return loader.register((parser) => new GLTFGencodeExtension(parser, decoder, options));
  }

  beforeRoot() {
    const json = this.parser.json;
    const used = (json.extensionsUsed || []).includes(this.name);
    const required = (json.extensionsRequired || []).includes(this.name);
    if (!used && !required) return null;
    if (!this.decoder) {
      if (required) throw new Error(`THREE.GLTFLoader: ${this.name} is required and no GEncode decoder was given`);
      return null; // the fallback data loads as usual
    }
    (json.meshes || []).forEach((mesh, mi) => {
      (mesh.primitives || []).forEach((primitive, pi) => {
        const ext = primitive.extensions && primitive.extensions[this.name];
        if (!ext) return;
        const coded = this._codedAccessors(primitive, ext, mi, pi);
        const decoded = lazy(() => this._decodePrimitive(primitive, ext, coded, mi, pi));
        for (const c of coded) {
          this.parser.cache.add('accessor:' + c.accessor, lazy(() => decoded.then((arrays) => arrays.get(c.accessor))));
        }
      });
    });
    return null;
  }

  // The accessors a primitive's extension object codes: { accessor, id, semantic, target }, and
  // the indices (id -1). Checks the object against the primitive (spec: attributes, targets).
  _codedAccessors(primitive, ext, mi, pi) {
    const where = `${this.name}: mesh ${mi} primitive ${pi}:`;
    if (!Number.isInteger(ext.bufferView)) throw new Error(`${where} no integer bufferView`);
    if (!(this.parser.json.bufferViews || [])[ext.bufferView]) throw new Error(`${where} bad bufferView ${ext.bufferView}`);
    if (!ext.attributes || typeof ext.attributes !== 'object') throw new Error(`${where} no attributes object`);
    if (ext.attributes.POSITION !== 0) throw new Error(`${where} attributes must name POSITION with id 0`);
    const coded = [];
    const ids = new Set();
    const add = (map, extMap, target) => {
      for (const semantic of Object.keys(map)) {
        if (!(semantic in extMap)) throw new Error(`${where} the primitive's ${semantic} is not in the extension (every attribute is coded)`);
      }
      for (const [semantic, id] of Object.entries(extMap)) {
        if (!(semantic in map)) throw new Error(`${where} the extension names ${semantic}, the primitive has no such attribute`);
        if (!Number.isInteger(id) || id < 0 || (id === 0 && (target >= 0 || semantic !== 'POSITION')))
          throw new Error(`${where} bad attribute id ${id} for ${semantic}`);
        if (ids.has(id)) throw new Error(`${where} attribute id ${id} is named twice`);
        ids.add(id);
        coded.push({ accessor: map[semantic], id, semantic, target });
      }
    };
    add(primitive.attributes || {}, ext.attributes, -1);
    const targets = primitive.targets || [];
    if ((ext.targets || []).length !== targets.length) throw new Error(`${where} the extension's targets do not match the primitive's`);
    targets.forEach((t, k) => add(t, ext.targets[k] || {}, k));
    if (primitive.indices !== undefined) coded.push({ accessor: primitive.indices, id: -1, semantic: 'indices', target: -1 });
    return coded;
  }

  async _decodePrimitive(primitive, ext, coded, mi, pi) {
    const where = `${this.name}: mesh ${mi} primitive ${pi}:`;
    const json = this.parser.json;
    const view = await this.parser.getDependency('bufferView', ext.bufferView);
    const bytes = new Uint8Array(view);
    const t0 = typeof performance === 'object' ? performance.now() : Date.now();
    let mesh;
    try {
      // A core-module decoder loads the full module here when the stream needs it.
      if (this.decoder.prepare) await this.decoder.prepare(bytes);
      // One ArrayBuffer for all of a primitive's arrays (each its own view): one allocation, not one each.
      mesh = await this.decoder.decode(bytes, { limits: this.options.limits, sharedBuffer: true });
    } catch (e) {
      throw new Error(`${where} ${e && e.message}`);
    }
    const ms = (typeof performance === 'object' ? performance.now() : Date.now()) - t0;
    const { info } = mesh;
    const mode = primitive.mode === undefined ? 4 : primitive.mode;
    if (!(mode in MODE_CELL_SIZE)) throw new Error(`${where} mode ${mode} cannot be coded (POINTS, LINES or TRIANGLES)`);
    if (info.cellSize !== MODE_CELL_SIZE[mode])
      throw new Error(`${where} mode ${mode} does not match the stream's cells of ${info.cellSize} vertices`);
    if ((mode === 0) !== (primitive.indices === undefined))
      throw new Error(`${where} ${mode === 0 ? 'POINTS must have no indices' : 'LINES and TRIANGLES need an indices accessor'}`);
    if (info.dimension !== 3) throw new Error(`${where} the stream's dimension is ${info.dimension}, not 3`);
    const arrays = new Map();
    for (const c of coded) {
      const a = json.accessors[c.accessor];
      if (!a) throw new Error(`${where} ${c.semantic} names a missing accessor`);
      const itemSize = TYPE_SIZES[a.type];
      const normalized = a.normalized === true;
      if (c.id === -1) {
        const T = COMPONENT_ARRAYS[a.componentType];
        if (a.type !== 'SCALAR' || !(a.componentType in INDEX_MAX)) throw new Error(`${where} the indices accessor is not an unsigned integer SCALAR`);
        if (info.vertexCount > 0 && info.vertexCount - 1 > INDEX_MAX[a.componentType])
          throw new Error(`${where} the indices accessor's type cannot index ${info.vertexCount} vertices`);
        if (mesh.cells.length !== a.count)
          throw new Error(`${where} the stream holds ${mesh.cells.length} corner indices, the accessor ${a.count}`);
        arrays.set(c.accessor, new BufferAttribute(T === Uint32Array ? mesh.cells : T.from(mesh.cells), 1, false));
        continue;
      }
      if (a.count !== info.vertexCount)
        throw new Error(`${where} ${c.semantic}: the stream holds ${info.vertexCount} vertices, the accessor ${a.count}`);
      if (c.id === 0) {
        let positions = null;
        try {
          positions = a.type === 'VEC3' ? positionArray(mesh.positions, a.componentType) : null;
        } catch (e) {
          throw new Error(`${where} ${e.message}`);
        }
        if (!positions) throw new Error(`${where} POSITION must be a VEC3 of FLOAT or an 8- or 16-bit integer type`);
        arrays.set(c.accessor, new BufferAttribute(positions, 3, normalized));
        continue;
      }
      const d = mesh.attribute(c.id);
      if (!d) throw new Error(`${where} the stream has no attribute ${c.id} (${c.semantic})`);
      if (d.components !== itemSize || d.componentType !== a.componentType || d.normalized !== normalized)
        throw new Error(`${where} attribute ${c.semantic}: the stream holds ${d.components} components of type ${d.componentType}` +
          `${d.normalized ? ' normalized' : ''}, the accessor describes something else`);
      const values = c.target < 0 ? keepInDomain(c.semantic, itemSize, d.array) : d.array;
      arrays.set(c.accessor, new BufferAttribute(values, itemSize, normalized));
    }
    const stat = { mesh: mi, primitive: pi, streamBytes: bytes.length, vertices: info.vertexCount, cells: info.cellCount, milliseconds: ms };
    this.stats.push(stat);
    if (this.options.onDecode) this.options.onDecode(stat);
    return arrays;
  }
}
