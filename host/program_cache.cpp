#include "host/program_cache.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "host/device_list.hpp"

namespace pltrack::opencl {
namespace {

std::uint64_t fnv1a(std::uint64_t h, const std::string& s) {
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  h ^= 0xff;  // separator
  h *= 1099511628211ull;
  return h;
}

}  // namespace

std::filesystem::path ProgramCache::file_for(const cl::Platform& platform, const cl::Device& device,
                                             const std::string& build_options, const std::string& text) const {
  if (dir_.empty()) return {};
  std::uint64_t h = 1469598103934665603ull;
  h = fnv1a(h, trim_info(platform.getInfo<CL_PLATFORM_NAME>()));
  h = fnv1a(h, trim_info(platform.getInfo<CL_PLATFORM_VERSION>()));
  h = fnv1a(h, trim_info(device.getInfo<CL_DEVICE_NAME>()));
  h = fnv1a(h, trim_info(device.getInfo<CL_DEVICE_VERSION>()));
  h = fnv1a(h, trim_info(device.getInfo<CL_DRIVER_VERSION>()));
  h = fnv1a(h, std::to_string(device.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>()));  // a sub-device gets its own entry
  h = fnv1a(h, build_options);
  h = fnv1a(h, text);
  char name[64];
  std::snprintf(name, sizeof name, "opencl-%016llx.bin", static_cast<unsigned long long>(h));
  return dir_ / name;
}

std::optional<cl::Program> ProgramCache::load(const cl::Context& context, const cl::Device& device,
                                              const std::filesystem::path& file,
                                              const std::string& build_options) const {
  if (file.empty()) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string bin = ss.str();
  if (bin.empty()) return std::nullopt;
  try {
    cl::Program::Binaries binaries{std::vector<unsigned char>(bin.begin(), bin.end())};
    cl::Program p(context, {device}, binaries);
    p.build({device}, build_options.c_str());
    return p;
  } catch (const cl::Error&) {
    return std::nullopt;  // stale or foreign binary: the caller builds from source
  }
}

void ProgramCache::store(const cl::Program& program, const std::filesystem::path& file) const {
  if (file.empty()) return;
  std::vector<std::vector<unsigned char>> bins;
  try {
    bins = program.getInfo<CL_PROGRAM_BINARIES>();
  } catch (const cl::Error&) {
    return;
  }
  if (bins.size() != 1 || bins[0].empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) return;
  const std::filesystem::path tmp = file.string() + "." + std::to_string(::getpid()) + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) return;
    out.write(reinterpret_cast<const char*>(bins[0].data()), static_cast<std::streamsize>(bins[0].size()));
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      return;
    }
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) std::filesystem::remove(tmp, ec);
}

}  // namespace pltrack::opencl
