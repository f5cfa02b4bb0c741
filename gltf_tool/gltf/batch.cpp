#include "batch.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>

#include "atomic_file.h"
#include "task_pool.h"

namespace gltf_commands {

namespace fs = std::filesystem;

bool is_batch(const std::vector<std::string>& paths) {
  if (paths.size() != 2) return paths.size() > 2;
  std::error_code ec;
  return fs::is_directory(paths[0], ec) || fs::is_directory(paths[1], ec) || paths[1].back() == '/';
}

bool batch_files(const std::vector<std::string>& paths, std::vector<BatchFile>& files, std::string& error) {
  files.clear();
  if (paths.size() < 2) return error = "a batch takes inputs and an output folder", false;
  const fs::path out = paths.back();
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    return error = out.string() + " is not a folder (the last argument of a batch is the output folder)", false;
  for (size_t i = 0; i + 1 < paths.size(); ++i) {
    const fs::path in = paths[i];
    if (fs::is_directory(in, ec)) {
      std::vector<fs::path> found;
      for (fs::recursive_directory_iterator it(in, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec) && is_gltf_path(it->path().string())) found.push_back(it->path());
      if (ec) return error = in.string() + ": cannot list it: " + ec.message(), false;
      std::sort(found.begin(), found.end());
      for (const fs::path& f : found) {
        const fs::path below = fs::relative(f, in, ec);
        files.push_back({f.string(), (out / below).string(), below.string()});
      }
    } else if (is_gltf_path(in.string())) {
      files.push_back({in.string(), (out / in.filename()).string(), in.filename().string()});
    } else {
      return error = in.string() + " is neither a folder nor a .gltf or .glb file", false;
    }
  }
  if (files.empty()) return error = "no .gltf or .glb file among the inputs", false;
  std::map<std::string, std::string> output_of;
  for (const BatchFile& f : files) {
    const std::string key = fs::weakly_canonical(fs::absolute(f.out), ec).string();
    auto [it, fresh] = output_of.emplace(key, f.in);
    if (!fresh) return error = f.in + " and " + it->second + " would both be written to " + f.out, false;
  }
  return true;
}

namespace {

struct FileResult {
  bool ok = false;
  std::string error;
  gltf_transcoder::Report report;
  double seconds = 0;
};

// A progress bar on a terminal: files done of all.
void show_progress(size_t done, size_t total, size_t failed) {
  const int width = 30, filled = int(width * done / total);
  std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu files", filled, "##############################", width - filled, "", done,
               total);
  if (failed) std::fprintf(stderr, ", %zu failed", failed);
  if (done == total) std::fprintf(stderr, "\r%*s\r", width + 40, "");
  std::fflush(stderr);
}

double ratio(size_t out, size_t in) { return in ? double(out) / double(in) : 0.0; }

void print_table(const std::vector<BatchFile>& files, const std::vector<FileResult>& results, double wall) {
  size_t width = 4;
  for (const BatchFile& f : files) width = std::max(width, f.name.size());
  std::printf("%-*s %12s %12s %8s %9s\n", int(width), "file", "bytes in", "bytes out", "ratio", "seconds");
  size_t in = 0, out = 0, failed = 0;
  double seconds = 0;
  for (size_t i = 0; i < files.size(); ++i) {
    const FileResult& r = results[i];
    seconds += r.seconds;
    if (!r.ok) {
      ++failed;
      std::printf("%-*s %12s %12s %8s %9.2f  failed\n", int(width), files[i].name.c_str(), "-", "-", "-", r.seconds);
      continue;
    }
    in += r.report.input_bytes, out += r.report.output_bytes;
    std::printf("%-*s %12zu %12zu %7.3fx %9.2f\n", int(width), files[i].name.c_str(), r.report.input_bytes,
                r.report.output_bytes, ratio(r.report.output_bytes, r.report.input_bytes), r.seconds);
  }
  std::printf("%-*s %12zu %12zu %7.3fx %9.2f  (%zu files, %zu failed; %.2f s wall)\n", int(width), "total", in, out,
              ratio(out, in), seconds, files.size(), failed, wall);
}

bool write_batch_report(const std::string& path, const std::vector<BatchFile>& files,
                        const std::vector<FileResult>& results, std::string& error) {
  nlohmann::ordered_json j;
  j["files"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < files.size(); ++i) {
    nlohmann::ordered_json e;
    e["input"] = files[i].in;
    e["output"] = files[i].out;
    e["seconds"] = results[i].seconds;
    if (results[i].ok) e["report"] = report_json(results[i].report);
    else e["error"] = results[i].error;
    j["files"].push_back(e);
  }
  const std::string text = j.dump(2) + "\n";
  return gencode::io::write_file_atomically(path, text.data(), text.size(), error);
}

}  // namespace

bool run_batch(const std::vector<BatchFile>& files, bool decompressing, const gltf_transcoder::CompressOptions& options,
               unsigned threads, const Output& output) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  gltf_transcoder::TaskPool pool(threads);
  gltf_transcoder::CompressOptions file_options = options;
  file_options.pool = &pool;
  std::vector<FileResult> results(files.size());
  const bool bar = !output.quiet && isatty(2);
  std::mutex mutex;  // the progress bar, the messages
  size_t done = 0, failed = 0;
  // The largest files first, so that the last to finish is a small one (results keep the
  // files' order: only the order of the work changes).
  std::vector<size_t> by_size(files.size());
  std::vector<size_t> bytes(files.size());
  for (size_t i = 0; i < files.size(); ++i) by_size[i] = i, bytes[i] = gltf_transcoder::asset_bytes(files[i].in);
  std::stable_sort(by_size.begin(), by_size.end(), [&](size_t a, size_t b) { return bytes[a] > bytes[b]; });
  if (bar) show_progress(0, files.size(), 0);
  pool.run(files.size(), [&](size_t k) {
    const size_t i = by_size[k];
    const auto begin = clock::now();
    FileResult& r = results[i];
    r.ok = decompressing ? decompress_file(files[i].in, files[i].out, r.report, r.error, true)
                         : compress_file(files[i].in, files[i].out, file_options, r.report, r.error, {}, true);
    r.seconds = std::chrono::duration<double>(clock::now() - begin).count();
    std::lock_guard<std::mutex> lock(mutex);
    ++done, failed += !r.ok;
    if (bar) std::fprintf(stderr, "\r%*s\r", 80, "");
    if (!r.ok) std::fprintf(stderr, "gencode: error: %s\n", r.error.c_str());
    if (!output.quiet)
      for (const std::string& w : r.report.warnings)
        std::fprintf(stderr, "gencode: warning: %s: %s\n", files[i].in.c_str(), w.c_str());
    if (bar) show_progress(done, files.size(), failed);
  });
  const double wall = std::chrono::duration<double>(clock::now() - start).count();
  if (!output.quiet) print_table(files, results, wall);
  bool ok = failed == 0;
  std::string error;
  if (!output.report_path.empty() && !write_batch_report(output.report_path, files, results, error)) {
    std::fprintf(stderr, "gencode: error: %s\n", error.c_str());
    ok = false;
  }
  return ok;
}

}  // namespace gltf_commands
