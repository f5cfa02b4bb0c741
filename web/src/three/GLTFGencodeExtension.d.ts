// Type declarations of src/three/GLTFGencodeExtension.js.
import type { Bytes, DecodedMesh, DecodeOptions, Limits } from '../gencode.js';

export const EXTENSION_NAME: 'EXT_gencode_compression';

export interface GencodeDecoderLike {
  decode(bytes: Bytes, options?: DecodeOptions): DecodedMesh | Promise<DecodedMesh>;
}

export interface PrimitiveStats {
  mesh: number;
  primitive: number;
  streamBytes: number;
  vertices: number;
  cells: number;
  milliseconds: number;
}

export class GLTFGencodeExtension {
  constructor(parser: unknown, decoder: GencodeDecoderLike | null,
    options?: { limits?: Partial<Limits>; onDecode?: (stats: PrimitiveStats) => void });
  readonly name: 'EXT_gencode_compression';
  readonly stats: PrimitiveStats[];
  static register(loader: { register(cb: (parser: unknown) => unknown): unknown }, decoder: GencodeDecoderLike | null,
    options?: { limits?: Partial<Limits>; onDecode?: (stats: PrimitiveStats) => void }): unknown;
  beforeRoot(): null;
}
