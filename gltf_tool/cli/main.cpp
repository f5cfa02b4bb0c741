// gencode: the command-line front end of the GEncode codec. The commands on mesh files and raw
// streams are in stream_commands.cpp, the glTF ones in ../gltf/gltf_commands.cpp, the options
// of all of them in options.cpp.
#include <cstdio>
#include <string>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <tiny_gltf.h>

#include <memory>
#include <new>

#include "batch.h"
#include "dump.h"
#include "exit_status.h"
#include "gencode.h"
#include "gltf_commands.h"
#include "options.h"
#include "stream_commands.h"
#include "task_pool.h"

namespace {

const char* kUsage =
    "usage:\n"
    "  gencode compress IN OUT [options]   glTF (.gltf or .glb) to EXT_gencode_compression\n"
    "  gencode compress IN... OUT_FOLDER/ [options]   a batch: IN files or folders (searched for .gltf\n"
    "      and .glb, their layout kept below OUT_FOLDER); a summary table at the end, exit 1 if any failed\n"
    "      -j N, --jobs N   N threads: the files of a batch, the primitives of each, the parts of one\n"
    "                 primitive's encode (default 1); the outputs are the same byte for byte whatever N\n"
    "      --position-bits N (-qp, default 14)  --normal-bits N (-qn, 10)  --texcoord-bits N (-qt, 12)\n"
    "      --color-bits N (-qc, 8)  --tangent-bits N (-qtg, 10)  --weight-bits N (-qw, 8)\n"
    "      --generic-bits N (-qg, 12)  --method M  --weld  --prior P  --range K  --range-precision R\n"
    "                   (as for encode)\n"
    "      --per-primitive-grid  one position grid per primitive instead of one for the asset\n"
    "      --fallback   keep an uncompressed copy, so loaders without the extension still work\n"
    "      --no-checksum   no integrity check (6 bytes less per primitive): by default each stream\n"
    "                   ends with a CRC-32C of its bytes, and a decoder refuses a corrupted stream\n"
    "      --binary64-grids   streams as format 0.5 wrote them, for decoders older than 0.6: grids in\n"
    "                   binary64 (16 bytes more per primitive; by default origin and step are binary32\n"
    "                   values), no axis residuals, magnitude contexts or surface points\n"
    "      --no-axis-residuals   streams for 0.6 decoders: the mixed method's residuals always in the\n"
    "                   gate triangle's frame (by default on the grid axes where that is smaller, 0.7),\n"
    "                   and no magnitude contexts or surface points\n"
    "      --no-magnitude-contexts   streams for 0.7 decoders: the residuals' contexts on the normal's\n"
    "                   size alone (by default also on the previous residuals' sizes where that is\n"
    "                   smaller, 0.8), and no surface points\n"
    "      --no-surface-points   streams for 0.8 decoders: every vertex no triangle uses coded by\n"
    "                   the kd-tree (by default from a triangle near it when it lies on the surface\n"
    "                   and that is smaller, 0.9)\n"
    "      --keep-quantization   input on an integer grid (KHR_mesh_quantization: 8/16-bit positions,\n"
    "                 normalised integer attributes) coded losslessly at its own bits, decompressed to\n"
    "                 its own component types (default: quantized positions requantised at -qp, as FLOAT)\n"
    "      --report out.json  --quiet\n"
    "      Draco-, meshopt- and GEncode-compressed input is decoded first (GEncode: coded again at\n"
    "      these settings). An output larger than its input is reported with its primitives and why.\n"
    "  gencode decompress IN OUT [--report out.json] [--quiet]   back to plain glTF 2.0\n"
    "  gencode decompress IN... OUT_FOLDER/ [-j N]   a batch, as for compress\n"
    "  gencode info FILE.glb|FILE.gltf [--json]   per primitive: vertices, cells, section bytes\n"
    "  gencode dump FILE.glb|FILE.gltf   the canonical text dump of the decoded asset (conformance/)\n"
    "  gencode encode IN OUT.gnc [--bits N] [--method M] [--weld] [--prior P] [--range K] [--range-precision R]\n"
    "                 [--context-levels K] [--no-checksum] [--binary64-grids] [--no-axis-residuals]\n"
    "                 [--no-magnitude-contexts] [--no-surface-points] [--verify] [--quiet]\n"
    "      IN: .obj .off (also nOFF) .ply (ascii, binary) .node/.ele .mesh\n"
    "      --bits N   quantisation bits per coordinate, 1..30 (default 12); the same meaning as\n"
    "                 Draco's -qp N: step = largest side of the bounding box / (2^N - 1)\n"
    "      --method M auto (default: the smaller stream), classic (every position by the kd-tree,\n"
    "                 then the cells from the geometry) or mixed (triangle meshes: positions and\n"
    "                 triangles by one advancing front)\n"
    "      --weld     code vertices on the same grid point with identical attributes once, and\n"
    "                 drop vertices no cell uses (the vertex count then changes; off by default)\n"
    "      --prior P  delaunay (default: the Delaunay criterion, with an exact search for the\n"
    "                 empty-sphere apex), circumradius (the same order over the 8 nearest only),\n"
    "                 distance, aspect (best-shaped cell first) or volume (largest cell first):\n"
    "                 how each front face's candidate apexes are ordered\n"
    "      --range K  distance (default) or circumradius: what names an apex outside the near\n"
    "                 list: the shell of its distance to the face, or of its cell's circumradius\n"
    "      --range-precision R  rough (default), regular or detailed (also 0, 1, 2): shells of\n"
    "                 ratio 1.414, 1.189, 1.091 in distance; or any ratio above 1 (e.g. 1.5, 2.0),\n"
    "                 taken to the nearest step of 2^-17 octaves (the step used is printed)\n"
    "      --context-levels K   0..255 (default 0): code K levels below each isolated vertex\n"
    "                 with adaptive contexts: slightly smaller streams, slower decoding\n"
    "      --no-checksum  --binary64-grids  --no-axis-residuals  --no-magnitude-contexts\n"
    "                 --no-surface-points   as for compress\n"
    "      --verify   decode the stream at once and check it against the input (positions\n"
    "                 within half a step, the same oriented cells); reports the round trip\n"
    "  gencode decode IN.gnc OUT [--quiet]\n"
    "      OUT by extension: .ply .obj .off .node\n"
    "  gencode info IN.gnc [--json]\n"
    "  gencode dump IN.gnc   the canonical text dump of the decoded stream (conformance/)\n"
    "  gencode --help | --version\n"
    "Vertices are coded by the kd-tree geometry coder, cells (edges, triangles, tetrahedra, ...\n"
    "of any dimension) by the advancing-front connectivity coder; polygons are triangulated.\n";

int usage_with_help(const std::string& why) {
  std::fprintf(stderr, "gencode: %s\n%s", why.c_str(), kUsage);
  return 2;
}

// A command runs once and exits, its stages freeing large arrays that the next one allocates
// again (the decoder's face table, then the writer's buffers). glibc hands large blocks back to
// the kernel on free, and every page of a new block costs a fault when first written, which is
// dear on virtual machines; large blocks come from the heap instead, which keeps freed memory
// for reuse (the measurements are in codec/notes/measuring.md).
void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: blocks beyond 32 MiB are still mapped
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

bool command_of(const std::string& name, cli::Command& command) {
  using cli::Command;
  for (Command c :
       {Command::Encode, Command::Decode, Command::Info, Command::Dump, Command::Compress, Command::Decompress})
    if (name == cli::command_name(c)) return command = c, true;
  return false;
}

// compress, decompress, and info / dump on a .gltf or .glb.
int run_gltf(cli::Command command, const cli::Options& options) {
  using cli::Command;
  const bool two = command == Command::Compress || command == Command::Decompress;
  const std::string name = cli::command_name(command);
  if (two && gltf_commands::is_batch(options.positional)) {
    std::vector<gltf_commands::BatchFile> files;
    std::string error;
    if (!gltf_commands::batch_files(options.positional, files, error)) return cli::usage_error(name + ": " + error);
    if (!options.note.empty() && !options.quiet) std::fprintf(stderr, "gencode: %s\n", options.note.c_str());
    const gltf_commands::Output output{options.quiet, options.report_path};
    return gltf_commands::run_batch(files, command == Command::Decompress, options.compress, options.jobs, output) ? 0
                                                                                                                   : 1;
  }
  const size_t want = two ? 2 : 1;
  if (options.positional.size() != want)
    return cli::usage_error(name + (two ? " takes IN and OUT (.gltf or .glb)" : " takes one glTF file"));
  const std::string& in = options.positional[0];
  if (!gltf_commands::is_gltf_path(in) || (two && !gltf_commands::is_gltf_path(options.positional[1])))
    return cli::usage_error(name + " reads and writes .gltf or .glb files");
  if (!options.note.empty() && !options.quiet) std::fprintf(stderr, "gencode: %s\n", options.note.c_str());
  const gltf_commands::Output output{options.quiet, options.report_path};
  std::string error;
  bool ok = false;
  if (command == Command::Compress) {
    // -j N: the primitives of the asset on N threads.
    std::unique_ptr<gltf_transcoder::TaskPool> pool;
    gltf_transcoder::CompressOptions compress = options.compress;
    if (options.jobs > 1) pool = std::make_unique<gltf_transcoder::TaskPool>(options.jobs), compress.pool = pool.get();
    ok = gltf_commands::compress(in, options.positional[1], compress, output, error);
  } else if (command == Command::Decompress) {
    ok = gltf_commands::decompress(in, options.positional[1], output, error);
  } else if (command == Command::Info) {
    ok = gltf_commands::info(in, options.json, error);
  } else {
    tinygltf::Model model;
    ok = gltf_commands::decoded_model(in, model, error);
    if (ok) cli::dump_gltf(model);
  }
  return ok ? 0 : cli::fail(error);
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory();
  if (argc < 2) return usage_with_help("no command given");
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    std::printf("gencode %u.%u: geometry-driven mesh compression (Lewiner et al.)\n%s", gencode::kVersionMajor,
                gencode::kVersionMinor, kUsage);
    return 0;
  }
  if (name == "--version") {
    std::printf("gencode stream format %u.%u\n", gencode::kVersionMajor, gencode::kVersionMinor);
    return 0;
  }
  cli::Command command;
  if (!command_of(name, command)) return usage_with_help("unknown command '" + name + "'");
  cli::Options options;
  std::string error;
  if (!cli::parse_options(argc, argv, 2, command, options, error)) return cli::usage_error(error);
  using cli::Command;
  const bool gltf = command == Command::Compress || command == Command::Decompress ||
                    ((command == Command::Info || command == Command::Dump) && options.positional.size() == 1 &&
                     gltf_commands::is_gltf_path(options.positional[0]));
  // Inputs are untrusted: one that asks for more memory than there is gets a message and exit
  // status 1, not an abort (the glTF commands already fail the file itself, so a batch goes on).
  try {
    if (gltf) return run_gltf(command, options);
    switch (command) {
      case Command::Encode: return cli::run_encode(options);
      case Command::Decode: return cli::run_decode(options);
      case Command::Dump: return cli::run_dump(options);
      default: return cli::run_info(options);
    }
  } catch (const std::bad_alloc&) {
    return cli::fail("out of memory");
  }
}
