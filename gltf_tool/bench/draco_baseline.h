// Google Draco as a baseline for the benchmark: encode a point cloud or a triangle mesh (positions
// only) in-process with the same settings the `draco_encoder` CLI would use, time encoding and
// decoding, and check what comes back against the input.
//
// Draco headers are deliberately kept out of this header so that users of the bench do not pull
// them in; only the .cpp includes Draco.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace gencode::baseline {

struct DracoResult {
  bool ok = false;
  std::string error;
  size_t bytes = 0;            // size of the Draco stream
  double encode_ms = 0;        // median over `repeats` in-process runs (steady_clock)
  double decode_ms = 0;        // median, decoding the stream back into a draco::PointCloud / draco::Mesh
  double max_error_steps = 0;  // largest |decoded - input| over all coordinates, in units of the
                               // quantisation step (max bbox side / (2^bits - 1)); <= 0.5 + tiny
                               // unless float32 rounding of the input matters at very high `bits`
  size_t decoded_points = 0;   // number of points / vertices decoded
  size_t decoded_faces = 0;
};

// A 3-D point cloud (n points, xyz row-major float64, converted to float32 for Draco) coded with
// Draco's kd-tree point-cloud encoder (POINT_CLOUD_KD_TREE_ENCODING), position quantisation `bits`
// (1..30), compression level `cl` (0..10; Draco's speed = 10 - cl for both encoding and decoding
// speed), like `draco_encoder -point_cloud -qp bits -cl cl`. (At cl 0 the CLI would fall back to
// the sequential encoder; here the kd-tree is used at every level.)
//
// The decoded cloud must be a permutation of the quantised input (checked by matching grid cells),
// otherwise ok == false.
DracoResult draco_points(const double* xyz, size_t n, int bits, int cl, int repeats = 5);

// A triangle mesh (n vertices, triangle_count triangles as vertex-index triples) coded with Draco's
// mesh encoder at the same settings, positions only, like `draco_encoder -i mesh.obj -qp bits -cl cl`:
// Draco chooses edgebreaker for cl >= 1 and the sequential coder at cl 0. The mesh is handed to
// Draco the way its OBJ reader builds it, so vertices with identical float32 positions are welded
// and unreferenced vertices are dropped; edgebreaker may also split non-manifold vertices. Hence
// decoded_points can differ from n. decoded_faces == triangle_count, except that edgebreaker
// (cl >= 1) drops triangles with a repeated vertex (also ones that become so by welding); the
// sequential coder keeps them.
//
// The decoded positions are compared with the input vertices both ways (each decoded vertex to
// its nearest input vertex and each referenced input vertex to its nearest decoded one) and the
// decoded triangles must be the input triangles (same winding; triangles with a repeated vertex
// are ignored on both sides), otherwise ok == false.
DracoResult draco_mesh(const double* xyz, size_t n, const uint32_t* triangles, size_t triangle_count, int bits, int cl,
                       int repeats = 5);

}  // namespace gencode::baseline
