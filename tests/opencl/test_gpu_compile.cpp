// The GPU check that needs no GPU: clang's OpenCL front end compiles the
// kernels, assembled exactly as the host assembles them (the embedded
// sources, shared_types.h first), for an NVIDIA (nvptx64, the target of
// PoCL's CUDA driver on a Jetson TX2) and an AMD GPU, and the output has no
// 64-bit float operation: the kernels stay OpenCL C 1.2, float only.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "host/kernel_sources.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count(const std::string& text, const std::regex& re) {
  return static_cast<std::size_t>(std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

struct Target {
  const char* triple;
  const char* cpu;           // "" for none
  const char* f64_in_asm;    // a 64-bit float instruction in its assembly
};

TEST(GpuCompile, KernelsCompileForNvidiaAndAmdWithoutDoubles) {
  const std::string clang = PLTRACK_CLANG;
  ASSERT_FALSE(clang.empty()) << "clang-14 was not found at configure time (scripts/install-deps.sh installs it)";
  test::TempDir d;
  const std::string program = opencl::program_text(opencl::kernel_sources(""));
  const std::string src = d.file("program.cl");
  std::ofstream(src) << program;
  const std::size_t kernels = count(program, std::regex(R"(__kernel\s+void)"));
  ASSERT_GT(kernels, 10u);
  for (const Target& t : {Target{"nvptx64-nvidia-cuda", "", R"(\.f64\b)"},
                          Target{"amdgcn-amd-amdhsa", "gfx900", R"(_f64\b)"}}) {
    SCOPED_TRACE(t.triple);
    const std::string base = clang + " -x cl -cl-std=CL1.2 -target " + t.triple + (*t.cpu ? std::string(" -mcpu=") + t.cpu : "") +
                             " -nogpulib -O2 -S '" + src + "'";
    const std::string ir = d.file(std::string(t.triple) + ".ll"), as = d.file(std::string(t.triple) + ".s");
    const std::string err = d.file("clang.err");
    ASSERT_EQ(std::system((base + " -emit-llvm -o '" + ir + "' 2>'" + err + "'").c_str()), 0) << read_text(err);
    ASSERT_EQ(std::system((base + " -o '" + as + "' 2>'" + err + "'").c_str()), 0) << read_text(err);
    const std::string llvm = read_text(ir), assembly = read_text(as);
    EXPECT_EQ(count(llvm, std::regex(R"(^define .*)", std::regex::multiline)), kernels) << "every kernel, and nothing else, as a function";
    EXPECT_EQ(count(llvm, std::regex(R"(\bdouble\b)")), 0u) << "a double in the LLVM IR";
    EXPECT_EQ(count(assembly, std::regex(t.f64_in_asm)), 0u) << "a 64-bit float instruction";
  }
}

}  // namespace
}  // namespace pltrack
