// Type declarations of src/gltf-transform/EXTGencodeCompression.js.
import { Document, Extension } from '@gltf-transform/core';
import type { Limits } from '../gencode.js';

export class EXTGencodeCompression extends Extension {
  static readonly EXTENSION_NAME: 'EXT_gencode_compression';
  readonly extensionName: 'EXT_gencode_compression';
  setLimits(limits: Partial<Limits>): this;
}
export function writeUncompressed(document: Document): Document;
