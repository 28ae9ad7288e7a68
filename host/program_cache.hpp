// A disk cache of built OpenCL programs, one binary per device, driver,
// build options and program text: a rebuild of the kernels costs hundreds of
// milliseconds on PoCL, a cache hit a few. Best effort: a cache that cannot
// be read or written never fails a run.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "host/cl.hpp"

namespace pltrack::opencl {

class ProgramCache {
 public:
  // `dir` empty: no cache (every lookup misses, nothing is stored).
  explicit ProgramCache(std::filesystem::path dir) : dir_(std::move(dir)) {}
  bool available() const { return !dir_.empty(); }

  // The cache file for this program on this device.
  std::filesystem::path file_for(const cl::Platform& platform, const cl::Device& device, const std::string& build_options,
                                 const std::string& text) const;

  // The program built from the cached binary; nothing when the file is
  // missing or its binary is stale or foreign.
  std::optional<cl::Program> load(const cl::Context& context, const cl::Device& device,
                                  const std::filesystem::path& file, const std::string& build_options) const;

  // Stores the program's binary (atomically: written aside, then renamed).
  void store(const cl::Program& program, const std::filesystem::path& file) const;

 private:
  std::filesystem::path dir_;
};

}  // namespace pltrack::opencl
