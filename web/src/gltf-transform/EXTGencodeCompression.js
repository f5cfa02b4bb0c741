// A glTF-Transform (@gltf-transform/core 4) extension for EXT_gencode_compression: reading.
// Shaped like glTF-Transform's own KHRDracoMeshCompression: the decoder is an I/O dependency,
// and each compressed primitive's stream is decoded in preread, into the accessors the
// primitive codes (attributes, morph targets, indices), in their own component types.
//
//   import { NodeIO } from '@gltf-transform/core';
//   import { createDecoder } from 'gencode-web';
//   import { EXTGencodeCompression } from 'gencode-web/gltf-transform';
//   const io = new NodeIO().registerExtensions([EXTGencodeCompression])
//     .registerDependencies({ 'gencode.decoder': await createDecoder() });
//   const document = await io.read('scene.glb');        // plain accessors from here on
//
// Once read, the document holds ordinary accessors. Writing it back compressed needs an encoder
// this package does not have yet: before writing, remove the extension with
// `document.getRoot().listExtensionsUsed().find((e) => e.extensionName === EXTGencodeCompression.EXTENSION_NAME)?.dispose()`
// (or writeUncompressed below), and the asset is written as plain glTF 2.0.
import { BufferUtils, Extension, GLB_BUFFER, PropertyType } from '@gltf-transform/core';

import { keepInDomain, positionArray } from '../domain.js';

const NAME = 'EXT_gencode_compression';
const TYPE_SIZES = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const INDEX_ARRAYS = { 5121: Uint8Array, 5123: Uint16Array, 5125: Uint32Array };
const MODE_CELL_SIZE = { 0: 0, 1: 2, 4: 3 };

export class EXTGencodeCompression extends Extension {
  static EXTENSION_NAME = NAME;
  extensionName = NAME;
  prereadTypes = [PropertyType.PRIMITIVE];
  prewriteTypes = [];
  readDependencies = ['gencode.decoder'];
  writeDependencies = [];

  _decoder = null;
  _limits = undefined;

  /** 'gencode.decoder': a Decoder from createDecoder() (decoding is synchronous here). */
  install(key, dependency) {
    if (key === 'gencode.decoder') this._decoder = dependency;
    return this;
  }

  /** Limits for untrusted input (DEFAULT_LIMITS' keys), for the streams this extension reads. */
  setLimits(limits) {
    this._limits = limits;
    return this;
  }

  preread(context) {
    const json = context.jsonDoc.json;
    const logger = this.document.getLogger();
    if (!this._decoder) {
      if ((json.extensionsRequired || []).includes(NAME))
        throw new Error(`[${NAME}] Please install extension dependency, "gencode.decoder".`);
      logger.warn(`[${NAME}] No "gencode.decoder" installed: reading the fallback data.`);
      return this;
    }
    const decoded = new Map(); // bufferView -> decoded mesh (primitives may share a stream)
    (json.meshes || []).forEach((meshDef, mi) => {
      (meshDef.primitives || []).forEach((primDef, pi) => {
        const ext = primDef.extensions && primDef.extensions[NAME];
        if (!ext) return;
        const where = `[${NAME}] mesh ${mi} primitive ${pi}:`;
        if (!Number.isInteger(ext.bufferView) || !json.bufferViews || !json.bufferViews[ext.bufferView])
          throw new Error(`${where} bad bufferView`);
        if (!ext.attributes || ext.attributes.POSITION !== 0) throw new Error(`${where} attributes must name POSITION with id 0`);
        let mesh = decoded.get(ext.bufferView);
        if (!mesh) {
          const viewDef = json.bufferViews[ext.bufferView];
          const bufferDef = json.buffers[viewDef.buffer];
          const resource = bufferDef.uri ? context.jsonDoc.resources[bufferDef.uri] : context.jsonDoc.resources[GLB_BUFFER];
          if (!resource) throw new Error(`${where} the stream's buffer is missing`);
          const bytes = BufferUtils.toView(resource, viewDef.byteOffset || 0, viewDef.byteLength);
          try {
            mesh = this._decoder.decode(bytes, { limits: this._limits });
          } catch (e) {
            throw new Error(`${where} ${e && e.message}`);
          }
          if (mesh && typeof mesh.then === 'function')
            throw new Error(`${where} "gencode.decoder" must decode synchronously (a Decoder, not a worker pool)`);
          decoded.set(ext.bufferView, mesh);
          logger.debug(`${where} decoded ${bytes.byteLength} bytes.`);
        }
        const { info } = mesh;
        const mode = primDef.mode === undefined ? 4 : primDef.mode;
        if (!(mode in MODE_CELL_SIZE) || info.cellSize !== MODE_CELL_SIZE[mode])
          throw new Error(`${where} mode ${mode} does not match the stream's cells of ${info.cellSize} vertices`);
        if (info.dimension !== 3) throw new Error(`${where} the stream's dimension is ${info.dimension}, not 3`);
        const setAttribute = (semantic, accessorIndex, id, inTarget = false) => {
          const def = json.accessors[accessorIndex];
          if (!def) throw new Error(`${where} ${semantic} names a missing accessor`);
          if (def.count !== info.vertexCount)
            throw new Error(`${where} ${semantic}: the stream holds ${info.vertexCount} vertices, the accessor ${def.count}`);
          let array;
          if (id === 0) {
            try {
              array = semantic === 'POSITION' && def.type === 'VEC3' ? positionArray(mesh.positions, def.componentType) : null;
            } catch (e) {
              throw new Error(`${where} ${e.message}`);
            }
            if (!array) throw new Error(`${where} id 0 is POSITION, a VEC3 of FLOAT or an 8- or 16-bit integer type`);
          } else {
            const a = mesh.attribute(id);
            if (!a) throw new Error(`${where} the stream has no attribute ${id} (${semantic})`);
            if (a.components !== TYPE_SIZES[def.type] || a.componentType !== def.componentType || a.normalized !== (def.normalized === true))
              throw new Error(`${where} attribute ${semantic}: the stream's layout differs from the accessor's`);
            array = inTarget ? a.array : keepInDomain(semantic, a.components, a.array);
          }
          context.accessors[accessorIndex].setArray(array).setNormalized(def.normalized === true);
        };
        for (const semantic of Object.keys(primDef.attributes || {}))
          if (!(semantic in ext.attributes)) throw new Error(`${where} the primitive's ${semantic} is not in the extension`);
        for (const [semantic, id] of Object.entries(ext.attributes)) {
          if (!(semantic in primDef.attributes)) throw new Error(`${where} the extension names ${semantic}, the primitive has no such attribute`);
          setAttribute(semantic, primDef.attributes[semantic], id);
        }
        const targets = primDef.targets || [];
        if ((ext.targets || []).length !== targets.length) throw new Error(`${where} the extension's targets do not match the primitive's`);
        targets.forEach((target, t) => {
          for (const [semantic, id] of Object.entries(ext.targets[t] || {})) {
            if (!(semantic in target) || id === 0) throw new Error(`${where} morph target ${t}: bad entry ${semantic}`);
            setAttribute(`target ${t} ${semantic}`, target[semantic], id, true);
          }
        });
        if (primDef.indices !== undefined) {
          const def = json.accessors[primDef.indices];
          const T = def && INDEX_ARRAYS[def.componentType];
          if (!T || def.type !== 'SCALAR') throw new Error(`${where} the indices accessor is not an unsigned integer SCALAR`);
          if (!mesh.cells || mesh.cells.length !== def.count)
            throw new Error(`${where} the stream holds ${mesh.cells ? mesh.cells.length : 0} corner indices, the accessor ${def.count}`);
          if (info.vertexCount > 0 && info.vertexCount - 1 > 2 ** (8 * T.BYTES_PER_ELEMENT) - 1)
            throw new Error(`${where} the indices accessor's type cannot index ${info.vertexCount} vertices`);
          context.accessors[primDef.indices].setArray(T === Uint32Array ? mesh.cells : T.from(mesh.cells));
        } else if (mode !== 0) {
          throw new Error(`${where} LINES and TRIANGLES need an indices accessor`);
        }
      });
    });
    return this;
  }

  read() {
    return this;
  }

  write() {
    return this;
  }
}

/** Removes the extension from a document that was read with it, so that it writes as plain glTF. */
export function writeUncompressed(document) {
  for (const e of document.getRoot().listExtensionsUsed()) if (e.extensionName === NAME) e.dispose();
  return document;
}
