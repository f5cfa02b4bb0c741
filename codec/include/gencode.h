// GEncode: geometry-driven compression of general meshes.
//
// Implements T. Lewiner, M. Craizer, H. Lopes, S. Pesco, L. Velho, E. Medeiros,
// "GEncode: Geometry-driven compression for general meshes" (PUC-Rio preprint MAT 02/06, 2006).
// The bitstream is specified in extension_spec/README.md ("Bitstream"); this header is the API
// documentation of the library.
//
// Stage 1: the vertex positions of a point set of any ambient dimension are quantised on a
// 2^bits grid and coded by a binary space partition (the paper's "synthesis" geometry coder,
// section 3). Stage 2: the cells of a pure simplicial complex (edges, triangles, tetrahedra,
// ... of any dimension up to the ambient one) are coded from the geometry by an advancing front
// (sections 4 and 5). Stage 3 (format 0.3): per-vertex attributes (normals, tangents, texture
// coordinates, colours, joints, weights, generic data) in decoded vertex order, predicted from
// the decoded positions and cells. Format 0.4 adds the connectivity prior 4 (the Delaunay apex).
//
// Thread safety: every function is reentrant; the library has no global mutable state. It
// starts no thread of its own: an encoder may be given an executor (EncodeOptions::parallel_for).
// Errors: functions return a Status; they never throw for bad input, never abort.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace gencode {

// Format version read by this library. A decoder reads every stream with the same major
// version and a minor version up to its own; see the spec's "Versioning" section. A stream is
// labelled with the lowest minor version that has every feature it uses: 0.4 for the classic
// method, 0.5 when it holds a mixed section (Method::Mixed), 0.6 when a grid is written in
// binary32 (EncodeOptions::binary32_grids), 0.7 when its mixed section codes residuals on the
// grid axes (EncodeOptions::axis_residuals), 0.8 when it takes their contexts on the previous
// residuals' magnitudes (EncodeOptions::magnitude_contexts), 0.9 when it codes leftover points
// from the surface's triangles (EncodeOptions::surface_points), so that streams without them
// still decode with older decoders.
constexpr uint32_t kVersionMajor = 0;
constexpr uint32_t kVersionMinor = 9;
constexpr uint32_t kVersionMinorClassic = 4;
constexpr uint32_t kVersionMinorMixed = 5;
constexpr uint32_t kVersionMinorAxisResiduals = 7;
constexpr uint32_t kVersionMinorMagnitudeContexts = 8;
constexpr uint32_t kVersionMinorSurfacePoints = 9;

constexpr uint32_t kMaxDimension = 16;  // ambient dimensions 1..16
constexpr uint32_t kMinBits = 1;        // quantisation bits per coordinate
constexpr uint32_t kMaxBits = 30;       // grid coordinates stay exact in uint32 and in float64

struct Status {
  bool ok = true;
  std::string message;  // empty when ok

  static Status success() { return {}; }
  static Status failure(std::string why) { return {false, std::move(why)}; }
  explicit operator bool() const { return ok; }
};

// Decoder limits for untrusted input. A stream that exceeds one is refused with a message
// before anything is allocated for it.
struct Limits {
  uint64_t max_vertices = uint64_t(1) << 27;
  uint32_t max_dimension = kMaxDimension;
  // A stream of B bytes may declare at most max_vertices_per_byte * B vertices. Only a point set
  // made almost entirely of coincident points compresses better than this.
  uint64_t max_vertices_per_byte = uint64_t(1) << 12;
  // The same for cells, against the connectivity section's size: a mesh that the geometry
  // predicts perfectly costs little more than nothing per cell.
  uint64_t max_cells = uint64_t(1) << 28;
  uint64_t max_cells_per_byte = uint64_t(1) << 12;
  // The decoded attributes' total size (the sum of AttributeInfo::output_bytes).
  uint64_t max_attribute_bytes = uint64_t(1) << 32;
};

// ---------------------------------------------------------------------------------------------
// Quantisation (same meaning as Draco's -qp N): origin = bounding-box minimum,
// step = largest side of the box / (2^bits - 1); grid coordinate q = round((x - origin) / step).
// Dequantisation, exact and identical everywhere (float64 operations, no contraction):
//   x = float32(origin[a] + double(q) * step)
struct Quantization {
  uint32_t dimension = 0;
  uint32_t bits = 0;
  std::vector<double> origin;    // dimension entries
  double step = 1.0;             // > 0 and finite
  std::vector<uint32_t> extent;  // per axis, the largest grid coordinate used (<= 2^bits - 1)
};

// The grid of a bounding box (lo and hi, `dimension` finite values each): origin = lo,
// step = largest side / (2^bits - 1), 1 when the box is a point. With `binary32` (format 0.6)
// the origin is moved down and the step up to the nearest binary32 values when that widens the
// step by at most 2^-16 of itself (a point box only when lo is binary32 already): such a grid's
// header fields take 4 bytes each instead of 8 (16 bytes fewer per 3-D stream), and the
// quantisation error stays the same to 5 decimal digits. Boxes far from the origin compared to
// their size keep the exact binary64 grid.
Quantization grid_of_box(const double* lo, const double* hi, uint32_t dimension, uint32_t bits, bool binary32 = true);

// Computes the grid of a point set (row-major, vertex_count * dimension values; grid_of_box of
// its bounding box) and its grid coordinates. Refuses NaN or infinite coordinates, naming the
// first bad vertex.
Status quantize(const double* coords, size_t vertex_count, uint32_t dimension, uint32_t bits, Quantization& grid,
                std::vector<uint32_t>& grid_coords, bool binary32 = true);

double dequantize(const Quantization& grid, uint32_t axis, uint32_t q);

// Grid coordinates of a point set on a grid given by the caller (origin, step and bits set;
// extent is computed). Used for one grid across many meshes (a glTF scene), so that positions
// shared by two meshes decode bit-identical. Refuses points that fall outside 0..2^bits - 1.
Status quantize_on_grid(const double* coords, size_t vertex_count, Quantization& grid,
                        std::vector<uint32_t>& grid_coords);

// ---------------------------------------------------------------------------------------------
// Encoding

// Connectivity: the prior that orders each front face's nearest candidates (the near list).
// Recorded in the stream (the numbers are the bitstream's).
enum class Prior : uint32_t {
  Distance = 0,      // distance to the face's barycentre
  Circumradius = 1,  // the signed circumradius, the Delaunay criterion, for cells of any
                     // dimension, over the 8 nearest
  AspectRatio = 2,   // best-shaped cell first (the paper's section 5)
  Volume = 3,        // largest cell first (the paper's section 5)
  Delaunay = 4,      // the default: as Circumradius, with the Delaunay apex, the exact
                     // empty-sphere vertex beyond the face, searched for farther out and put
                     // first, and the end marker told whether there is one: reconstructable
                     // meshes and volumes cost far less
};

// What the range of an apex outside the near list measures (format 0.4, recorded in the stream).
enum class RangeKind : uint32_t {
  Distance = 0,      // the default: the squared distance G = k^2 |w - barycentre(tau)|^2
  Circumradius = 1,  // the squared circumradius of the cell tau * w (as X = 4 k^2 R^2, which
                     // bounds G), so that a range is a shell of cells of similar size, ranked by
                     // G; degenerate cells (no circumradius) are named by their raw vertex index
};

struct ConnectivityOptions {
  Prior prior = Prior::Delaunay;
  RangeKind range_kind = RangeKind::Distance;
  // The precision of the quantised geometric range (fraction bits of its log2): 0 rough, 1
  // regular, 2 detailed.
  uint32_t range_precision = 0;
  // The ranges' width, finer than range_precision: 0 (the default) takes 2^(16 - range_precision);
  // else 1 .. 2^20, the step s of the range index in 2^-16 octaves of G (or X): shells of ratio
  // about 2^(s / 65536) in G, 2^(s / 131072) in distance (rough = 65536, regular = 32768,
  // detailed = 16384). range_step_for_base() converts a ratio in distance.
  uint32_t range_step = 0;
};

// How positions and cells are coded (format 0.5).
enum class Method : uint32_t {
  Auto = 0,     // the default: the smaller of the two streams, per mesh
  Classic = 1,  // the paper's design: every position by the kd-tree, then the cells from the
                // geometry: best for point sets, meshes a Delaunay-like reconstruction rebuilds,
                // volumes and higher dimensions
  Mixed = 2,    // positions and triangles by one advancing front: each new vertex predicted
                // across the front edge (parallelogram, in the gate triangle's frame), each
                // existing apex named among the front's neighbours; seams (vertices sharing a
                // position) coded as copies of one position. Triangle meshes in 3-D only;
                // anything else falls back to Classic
};

// Runs task(0) .. task(count - 1), in any order, at once or in turn, on any threads, and
// returns when every call has returned (rethrowing an exception one threw, if it lets them
// through). The codec gives it only tasks that write to their own slots, so results never depend
// on how it runs them; a task may call it again (nested parts).
using ParallelFor = std::function<void(size_t count, const std::function<void(size_t)>& task)>;

struct EncodeOptions {
  uint32_t bits = 12;
  // Below the level where a vertex becomes alone in its cell, how many levels are coded with
  // adaptive contexts (the rest are stored raw). 0..255. Each level saves a little (about 0.2%
  // for the first on scanned surfaces) and costs decoding time; 0, the default, decodes faster
  // than Draco's kd-tree coder.
  uint32_t context_levels = 0;
  ConnectivityOptions connectivity;
  // When grid_step > 0 the positions are quantised on this grid (grid_origin has dimension
  // entries, bits as above) instead of their own bounding box; see quantize_on_grid.
  std::vector<double> grid_origin;
  double grid_step = 0.0;
  Method method = Method::Auto;
  // Weld (off by default: every input vertex is kept, as glTF primitives need): vertices on the
  // same grid point whose attribute values are bit-identical are coded once, and, when there
  // are cells, vertices that no cell uses are dropped (as gltfpack and Draco do). Each kept
  // vertex decodes to the same values as without the weld; EncodeResult::vertex_map says which
  // decoded vertex each input vertex became.
  bool weld = false;
  // End the stream with a checksum section (CRC-32C of the stream, 6 bytes): a decoder that
  // knows it refuses a corrupted stream instead of decoding it to other content; older decoders
  // skip it (an ancillary section), so the version label stays as it was.
  bool checksum = true;
  // Grids with binary32 origin and step (format 0.6; see grid_of_box), for the positions and
  // for generic attributes: 16 bytes fewer per 3-D stream, 12 per texture coordinate set. Off
  // writes every grid in binary64 as format 0.5 did (the conformance generators use it to
  // rewrite their older fixtures).
  bool binary32_grids = true;
  // Let the mixed method code its new vertices' residuals on the grid axes instead of the gate
  // triangle's frame when that is smaller (format 0.7): height fields, CAD and modelled meshes,
  // whose lattice is axis-aligned, and most scanned ones. Off: streams for 0.5 and 0.6 decoders.
  bool axis_residuals = true;
  // Let the mixed method take each residual's context on the sizes of the residuals coded
  // before it for that vertex, when that is smaller (format 0.8): scanned surfaces, whose
  // prediction errors are large on all axes at once. Off: streams for 0.7 decoders (and, with
  // axis_residuals off too, for older ones).
  bool magnitude_contexts = true;
  // Let the mixed method code the points that no triangle uses (or only degenerate ones) from a
  // triangle near them, when they lie on the surface and that is smaller than the kd-tree
  // (format 0.9): scans whose bad triangles were removed keep their vertices on the surface.
  // With it, a mixed section whose points all go that way (or that has none: most meshes) leaves
  // out the kd-tree part, 7 bytes. Off: streams for 0.8 decoders (and, with the options above
  // off, for older ones).
  bool surface_points = true;
  // An executor for the encoder's independent parts: the two methods' first passes (Auto), the
  // attribute sections, and each attribute's prediction trials. Empty (the default): they run in
  // turn on the calling thread. The stream is the same byte for byte either way.
  ParallelFor parallel_for;
};

// The range step whose shells have the ratio `base` in distance (base^2 in G): round(2^17 log2
// base), or 0 when that is outside 1 .. 2^20 (base from about 1.000005 to 256).
uint32_t range_step_for_base(double base);

// ---------------------------------------------------------------------------------------------
// Attributes (format 0.3). Each attribute is one section of the stream, identified by an id the
// container format (the glTF extension's "attributes" map) refers to. Values are per vertex,
// coded in decoded vertex order and predicted from the decoded positions and cells; the vertex
// count never changes (vertices that share a position but differ in an attribute stay apart).

enum class AttributeKind : uint32_t {
  Generic = 0,  // float components, each quantised uniformly with `bits` bits over the
                // attribute's bounding box (largest side, like positions; error at most half a
                // step before the output conversion): texture coordinates, colours, custom data,
                // morph target deltas. A normalised 8- (16-) bit type coded with at least 8 (16)
                // bits uses the type's own lattice instead, and decodes losslessly.
  Normal = 1,   // 3 components, unit vectors: octahedral coordinates of `bits` bits each (the
                // angle error measures below 1.5 / (2^(bits-1) - 1) radians; a zero vector
                // decodes as +z)
  Tangent = 2,  // 4 components: xyz a unit vector coded like Normal, w = +1 or -1 exactly
  Weights = 3,  // components >= 0 summing to 1 per vertex (glTF WEIGHTS_n), `bits` bits each;
                // the decoded weights of a vertex sum to exactly 2^bits - 1 quanta (q / (2^bits
                // - 1) each), zero weights stay zero, an all-zero vertex stays all zero
  Integer = 4,  // integer components, lossless (JOINTS_n, _FEATURE_ID_n, integer custom data),
                // within the component type's range (Float32: -2^24 .. 2^24)
};

// The element type the decoder writes (the glTF accessor's componentType). For a normalised
// integer type the decoded float value v becomes floor(v * max + 0.5) clamped to [0, max]
// (signed: [-max, max], max = 2^(b-1) - 1); a lossy kind written to a non-normalised integer
// type is rounded the same way and clamped to the type's range; Integer attributes are written
// as they are. Normal, Tangent and Weights need Float32 or a normalised type.
enum class ComponentType : uint32_t { Float32 = 0, Int8 = 1, UInt8 = 2, Int16 = 3, UInt16 = 4, UInt32 = 5 };

size_t component_type_size(ComponentType type);

struct AttributeInput {
  uint32_t id = 0;  // unique within the stream
  AttributeKind kind = AttributeKind::Generic;
  uint32_t components = 1;  // 1..16; Normal 3, Tangent 4
  ComponentType type = ComponentType::Float32;
  bool normalized = false;
  uint32_t bits = 12;  // lossy kinds, 1..30 (Normal and Tangent 2..30); ignored for Integer
  // vertex_count * components values in INPUT vertex order. Normalised integer data is given
  // as its float meaning (v / max); Integer data as integers (exact in float64 up to 2^53).
  const double* values = nullptr;
};

struct MeshInput {
  const double* coords = nullptr;  // vertex_count * dimension, row-major
  size_t vertex_count = 0;
  uint32_t dimension = 3;
  uint32_t cell_size = 0;           // 0 (point set), 2 edges, 3 triangles, ... dimension + 1
  const uint32_t* cells = nullptr;  // cell_count * cell_size indices into the input vertices
  size_t cell_count = 0;
  std::vector<AttributeInput> attributes;
};

constexpr uint32_t kDroppedVertex = 0xFFFFFFFFu;

struct EncodeResult {
  std::vector<uint8_t> stream;
  // order[i] is the input index of the i-th decoded vertex. The decoded order is the kd-tree
  // order (deterministic); later stages and callers use it to carry per-vertex data along.
  // With the weld, the input index of the first input vertex that became it.
  std::vector<uint32_t> order;
  Method method = Method::Classic;      // the method used (never Auto)
  size_t geometry_bytes = 0;            // Mixed: the whole mixed section
  size_t connectivity_bytes = 0;        // Mixed: 0
  std::vector<size_t> attribute_bytes;  // per MeshInput::attributes entry, its section's size
  // With EncodeOptions::weld: per input vertex, the decoded vertex it became, or kDroppedVertex
  // when no cell used it. Empty without the weld (the decoded vertices are the input's, in
  // `order`).
  std::vector<uint32_t> vertex_map;
};

// Codes a mesh with its attributes (the general entry point; encode_points and encode_mesh are
// shorthands for it without attributes).
Status encode(const MeshInput& mesh, const EncodeOptions& options, EncodeResult& result);

// Codes a point set given as vertex_count * dimension row-major float64 coordinates.
Status encode_points(const double* coords, size_t vertex_count, uint32_t dimension, const EncodeOptions& options,
                     EncodeResult& result);

// Codes a pure simplicial complex: the points as above, and cell_count cells of cell_size
// vertices each (2 edges, 3 triangles, 4 tetrahedra, ... up to dimension + 1), as indices into
// the input vertices. Any topology; orientation (the parity of each cell's vertex order) is
// kept; cells with a repeated vertex are kept as they are. cell_count = 0 is a point set.
Status encode_mesh(const double* coords, size_t vertex_count, uint32_t dimension, uint32_t cell_size,
                   const uint32_t* cells, size_t cell_count, const EncodeOptions& options, EncodeResult& result);

// ---------------------------------------------------------------------------------------------
// Decoding

enum class SectionType : uint32_t {
  Geometry = 1,      // kd-tree coded vertex positions
  Connectivity = 2,  // advancing-front coded cells
  Attribute = 3,     // one per attribute (format 0.3)
  Mixed = 4,         // positions and triangles together (format 0.5), instead of 1 and 2
  // Ancillary (>= 64, skipped by decoders that do not know them):
  Checksum = 65,  // the CRC-32C of every stream byte before its value; last; checked when present
};

// An attribute's description, from its section's header.
struct AttributeInfo {
  uint32_t id = 0;
  AttributeKind kind = AttributeKind::Generic;
  uint32_t components = 0;
  ComponentType type = ComponentType::Float32;
  bool normalized = false;
  uint32_t bits = 0;
  uint32_t section = 0;       // index into StreamInfo::sections
  uint64_t output_bytes = 0;  // vertex_count * components * component_type_size(type)
};

struct SectionInfo {
  uint32_t type = 0;
  uint64_t offset = 0;  // from the start of the stream
  uint64_t size = 0;
};

struct StreamInfo {
  uint32_t version_major = 0;
  uint32_t version_minor = 0;
  uint32_t flags = 0;
  uint64_t vertex_count = 0;
  Quantization grid;
  Method method = Method::Classic;  // Mixed when the stream has a mixed section
  // From the connectivity (or mixed) section's header, when there is one: cell_count cells of
  // cell_size vertices (cell dimension + 1). 0 and 0 for a point set.
  uint32_t cell_size = 0;
  uint64_t cell_count = 0;
  // The mixed section's surface points (format 0.9: leftover points coded from its triangles).
  uint64_t surface_points = 0;
  std::vector<SectionInfo> sections;
  std::vector<AttributeInfo> attributes;  // in section order
  uint64_t header_bytes = 0;
  uint64_t total_bytes = 0;
  bool checksum = false;  // the stream ends with a checksum section, and it matched
};

// Reads and validates the header and the section table. Cheap: no section is decoded. A caller
// that decodes into its own buffers reads the output sizes from here first.
Status read_stream_info(const uint8_t* data, size_t size, StreamInfo& info, const Limits& limits = {});

// Decodes into caller buffers of info.vertex_count * dimension entries each; either pointer may
// be null when that output is not wanted. positions are dequantised as documented above.
Status decode_points(const uint8_t* data, size_t size, uint32_t* grid_coords, float* positions,
                     const Limits& limits = {});

// What decode() returns: the stream info, the vertices (grid coordinates and positions), the
// cells and the attributes.
struct DecodedMesh {
  StreamInfo info;
  std::vector<uint32_t> grid_coords;  // vertex_count * dimension
  std::vector<float> positions;       // vertex_count * dimension
  // The cells, when the stream has a connectivity section: cell_count() * cell_size indices
  // into the decoded vertices. Each is an input cell with its orientation (an even permutation
  // of its vertex order), in decoding order.
  uint32_t cell_size = 0;
  std::vector<uint32_t> cells;
  size_t cell_count() const { return cell_size ? cells.size() / cell_size : 0; }
  // One entry per StreamInfo::attributes entry: vertex_count * components values of the
  // attribute's component type, little-endian, in decoded vertex order.
  std::vector<std::vector<uint8_t>> attributes;
};

// Decoding into buffers the caller owns, for engines: read_stream_info first for the sizes,
// then point each wanted output at a buffer of that size (null = not wanted). Reentrant; the
// only memory it allocates is working memory bounded by the limits.
struct DecodeTargets {
  float* positions = nullptr;       // vertex_count * dimension
  uint32_t* grid_coords = nullptr;  // vertex_count * dimension
  uint32_t* cells = nullptr;        // cell_count * cell_size
  // attribute_outputs[i] receives StreamInfo::attributes[i] (output_bytes bytes); the vector
  // may be shorter than the attribute list, or hold nulls.
  std::vector<void*> attribute_outputs;
};
Status decode_into(const uint8_t* data, size_t size, const DecodeTargets& targets, const Limits& limits = {});
// The same for a caller that has just read `info` from these very bytes with read_stream_info
// (and the same limits), as an engine does for the sizes: the header and the section table are
// not parsed (nor the checksum computed) a second time.
Status decode_into(const uint8_t* data, const StreamInfo& info, const DecodeTargets& targets,
                   const Limits& limits = {});

// Convenience: reads the info, allocates and decodes every section.
Status decode(const uint8_t* data, size_t size, DecodedMesh& out, const Limits& limits = {});

// Whether two lists of cell_count cells of cell_size vertices hold the same cells with the same
// orientations, as multisets: each cell up to an even permutation of its vertices (cells with a
// repeated vertex, which have no orientation, compared as tuples). For checking round trips:
// map the decoded cells through EncodeResult::order first.
bool same_oriented_cells(const uint32_t* a, const uint32_t* b, size_t cell_count, uint32_t cell_size);

// The input's cells (index_count indices) as a round trip gives them back through order: each
// vertex replaced by the input vertex it was welded to (order[vertex_map[v]]; the cells
// themselves when the encode did not weld).
std::vector<uint32_t> cells_as_coded(const uint32_t* cells, size_t index_count, const EncodeResult& result);

}  // namespace gencode
