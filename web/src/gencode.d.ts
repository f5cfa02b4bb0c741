// Type declarations of src/gencode.js (the decoder module).

/** glTF componentType of each codec ComponentType (Float32, Int8, UInt8, Int16, UInt16, UInt32). */
export const GLTF_COMPONENT_TYPES: readonly number[];
/** Names of the codec's AttributeKind values: generic, normal, tangent, weights, integer. */
export const ATTRIBUTE_KINDS: readonly string[];

/** The decoder's limits for untrusted input (gencode::Limits). */
export interface Limits {
  maxVertices: number;
  maxDimension: number;
  maxVerticesPerByte: number;
  maxCells: number;
  maxCellsPerByte: number;
  maxAttributeBytes: number;
}
export const DEFAULT_LIMITS: Readonly<Limits>;

/** An error of the decoder: a stream it refuses, with the decoder's message. */
export class GencodeError extends Error {}

export type AttributeArray = Float32Array | Int8Array | Uint8Array | Int16Array | Uint16Array | Uint32Array;

export interface AttributeInfo {
  id: number;
  kind: number;
  kindName: string;
  components: number;
  /** The codec's ComponentType (0 Float32 .. 5 UInt32). */
  type: number;
  /** The glTF componentType (5120 .. 5126). */
  componentType: number;
  normalized: boolean;
  bits: number;
  outputBytes: number;
  section: number;
}

export interface StreamInfo {
  versionMajor: number;
  versionMinor: number;
  flags: number;
  vertexCount: number;
  dimension: number;
  bits: number;
  step: number;
  origin: number[];
  extent: number[];
  /** 0 for a point set, 2 for lines, 3 for triangles, ... */
  cellSize: number;
  cellCount: number;
  headerBytes: number;
  totalBytes: number;
  attributes: AttributeInfo[];
}

export interface DecodedAttribute extends AttributeInfo {
  /** vertexCount x components values of the attribute's component type; null when not wanted. */
  array: AttributeArray | null;
}

export interface DecodedMesh {
  info: StreamInfo;
  /** vertexCount x dimension, dequantised. */
  positions: Float32Array | null;
  gridCoords: Uint32Array | null;
  /** cellCount x cellSize vertex indices; null for a point set. */
  cells: Uint32Array | null;
  attributes: DecodedAttribute[];
  attribute(id: number): DecodedAttribute | null;
}

export interface DecodeOptions {
  limits?: Partial<Limits>;
  positions?: boolean;
  gridCoords?: boolean;
  cells?: boolean;
  /** true (all), false (none), or the attribute ids wanted. */
  attributes?: boolean | number[];
  /** The arrays as views of one fresh ArrayBuffer (one allocation per call): faster for small streams. */
  sharedBuffer?: boolean;
}

export type Bytes = ArrayBuffer | ArrayBufferView;
export type WasmSource = string | URL | Bytes | WebAssembly.Module;

export class Decoder {
  /** The format version this decoder implements, as [major, minor]. */
  readonly version: [number, number];
  readInfo(bytes: Bytes, limits?: Partial<Limits>): StreamInfo;
  decode(bytes: Bytes, options?: DecodeOptions): DecodedMesh;
  /** Whether this decoder runs the core module (no classic connectivity decoder). */
  readonly isCore: boolean;
  /** Core module: loads the full module (once) when `bytes` needs it. */
  prepare(bytes: Bytes): Promise<void>;
  /** prepare(bytes), then decode(bytes, options). */
  decodeAsync(bytes: Bytes, options?: DecodeOptions): Promise<DecodedMesh>;
}

export type ModuleName = 'full' | 'core';
export function createDecoder(options?: { module?: ModuleName; wasm?: WasmSource; fullWasm?: WasmSource; limits?: Partial<Limits> }): Promise<Decoder>;
export function compileDecoderModule(source?: WasmSource, which?: ModuleName): Promise<WebAssembly.Module>;
export function arrayTypeOfComponentType(componentType: number): new (buffer: ArrayBuffer) => AttributeArray;
