// Batch transcoding: `gencode compress IN... OUT_FOLDER` and `gencode compress IN_FOLDER
// OUT_FOLDER` (decompress likewise), the files on a pool of threads (-j N), each file's
// primitives on the same pool; a progress bar on a terminal, a summary table at the end, every
// file tried, and a failed one leaves no output.
#pragma once

#include <string>
#include <vector>

#include "gltf_commands.h"
#include "gltf_transcoder.h"

namespace gltf_commands {

struct BatchFile {
  std::string in, out;
  std::string name;  // as the table shows it: the path below the input folder, or the file's name
};

// Whether IN... OUT is a batch: more than one input, a folder among them, or OUT a folder (an
// existing one, or a path ending in '/').
bool is_batch(const std::vector<std::string>& paths);

// The files of a batch: each input folder searched for .gltf and .glb files (sorted), its
// outputs at the same paths below OUT; an input file goes to OUT/its name. False with the
// reason when an input is neither, when two inputs would write the same output, or when there
// is nothing to do.
bool batch_files(const std::vector<std::string>& paths, std::vector<BatchFile>& files, std::string& error);

// Transcodes every file (compress, or decompress with `decompressing`), `threads` at a time;
// prints the table unless quiet, writes the report when asked. False when any file failed, each
// failure's reason printed as it happens.
bool run_batch(const std::vector<BatchFile>& files, bool decompressing, const gltf_transcoder::CompressOptions& options,
               unsigned threads, const Output& output);

}  // namespace gltf_commands
