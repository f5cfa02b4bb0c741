// The glTF binding's last decoding step (extension_spec/README.md, "Decoding"): float values put
// back in the domain glTF gives their semantic, as the native `gencode decompress` does, so that
// every decoder returns the same bytes. Quantisation can leave a colour at 1.00003 or a normal
// slightly off unit length, which validators and some loaders refuse. COLOR_n and WEIGHTS_n are
// clamped to 0..1; NORMAL (3 components) and TANGENT (4) get their x, y, z divided by their
// length, computed in binary64 as (x*x + y*y) + z*z and rounded to float32 (a tangent's w is
// kept). Morph targets (displacements) and integer or normalized arrays are left as they are.
export function keepInDomain(semantic, components, array) {
  if (!(array instanceof Float32Array)) return array;
  if (semantic.startsWith('COLOR_') || semantic.startsWith('WEIGHTS_')) {
    for (let i = 0; i < array.length; ++i) array[i] = Math.min(1, Math.max(0, array[i]));
  } else if ((semantic === 'NORMAL' && components === 3) || (semantic === 'TANGENT' && components === 4)) {
    for (let i = 0; i + components <= array.length; i += components) {
      const x = array[i], y = array[i + 1], z = array[i + 2];
      const length = Math.sqrt(x * x + y * y + z * z);
      if (length > 0) {
        array[i] = x / length;
        array[i + 1] = y / length;
        array[i + 2] = z / length;
      }
    }
  }
  return array;
}

// POSITION as its accessor stores it (extension_spec/README.md, "Accessors"): FLOAT, or for
// positions kept on a KHR_mesh_quantization grid (`gencode compress --keep-quantization`) an 8- or
// 16-bit integer type, each decoded position then a whole number in the type's range (else the
// stream is refused, as the native binding does). Returns null for any other component type.
const POSITION_TYPES = {
  5120: [Int8Array, -128, 127],
  5121: [Uint8Array, 0, 255],
  5122: [Int16Array, -32768, 32767],
  5123: [Uint16Array, 0, 65535],
};
export function positionArray(positions, componentType) {
  if (componentType === 5126) return positions;
  const t = POSITION_TYPES[componentType];
  if (!t) return null;
  const [T, lo, hi] = t;
  for (let i = 0; i < positions.length; ++i) {
    const v = positions[i];
    if (!Number.isInteger(v) || v < lo || v > hi)
      throw new Error(`decoded position ${v} is not a whole number in the range of the POSITION accessor's type`);
  }
  return T.from(positions);
}
