#include "host/kernel_sources.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "host/embedded_kernels.hpp"

namespace pltrack::opencl {

std::vector<KernelSource> kernel_sources(const std::string& dir) {
  std::vector<KernelSource> out;
  for (std::size_t i = 0; i < kEmbeddedKernelCount; ++i) {
    KernelSource s;
    s.name = kEmbeddedKernels[i].name;
    if (dir.empty()) {
      s.text = kEmbeddedKernels[i].text;
    } else {
      const std::filesystem::path p = std::filesystem::path(dir) / s.name;
      std::ifstream in(p, std::ios::binary);
      std::ostringstream ss;
      ss << in.rdbuf();
      s.text = ss.str();
      if (!in || s.text.empty()) throw std::runtime_error("cannot read kernel source " + p.string());
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::string program_text(const std::vector<KernelSource>& sources) {
  std::string text;
  for (const KernelSource& s : sources) text += "/* ---- " + s.name + " ---- */\n" + s.text + "\n";
  return text;
}

}  // namespace pltrack::opencl
