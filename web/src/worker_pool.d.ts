// Type declarations of src/worker_pool.js.
import type { Bytes, DecodedMesh, DecodeOptions, Limits, WasmSource } from './gencode.js';

export class GencodeWorkerPool {
  static create(options?: { workers?: number; module?: 'full' | 'core'; wasm?: WasmSource; fullWasm?: string | URL; limits?: Partial<Limits>; workerURL?: string | URL }): Promise<GencodeWorkerPool>;
  readonly size: number;
  decode(bytes: Bytes, options?: DecodeOptions): Promise<DecodedMesh>;
  terminate(): void;
}
