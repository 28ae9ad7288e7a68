// The GPU check that needs no GPU: clang's OpenCL front end compiles the
// kernels, assembled exactly as the host assembles them (the embedded
// sources, shared_types.h first), for an NVIDIA (nvptx64, the target of
// PoCL's CUDA driver on a Jetson TX2) and an AMD GPU, and the output has no
// 64-bit float operation: the kernels stay OpenCL C 1.2, float only.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <fstream>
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

// Occurrences of `word` not continued by a letter, digit or '_' (a type or an
// instruction suffix, not part of a longer name). No std::regex: GCC 12 warns
// inside it under ASan.
std::size_t count_word(const std::string& text, const std::string& word, bool at_line_start = false) {
  std::size_t n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const std::size_t end = at + word.size();
    const bool cont = end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_');
    const bool before_ok = !std::isalnum(static_cast<unsigned char>(word[0])) || at == 0 ||
                           !(std::isalnum(static_cast<unsigned char>(text[at - 1])) || text[at - 1] == '_');
    const bool start_ok = !at_line_start || at == 0 || text[at - 1] == '\n';
    n += !cont && before_ok && start_ok;
  }
  return n;
}

// __kernel void, with any blanks between.
std::size_t count_kernels(const std::string& text) {
  std::size_t n = 0;
  for (std::size_t at = text.find("__kernel"); at != std::string::npos; at = text.find("__kernel", at + 1)) {
    std::size_t k = at + 8;
    while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
    n += text.compare(k, 4, "void") == 0;
  }
  return n;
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
  const std::size_t kernels = count_kernels(program);
  ASSERT_GT(kernels, 10u);
  for (const Target& t : {Target{"nvptx64-nvidia-cuda", "", ".f64"}, Target{"amdgcn-amd-amdhsa", "gfx900", "_f64"}}) {
    SCOPED_TRACE(t.triple);
    const std::string base = clang + " -x cl -cl-std=CL1.2 -target " + t.triple + (*t.cpu ? std::string(" -mcpu=") + t.cpu : "") +
                             " -nogpulib -O2 -S '" + src + "'";
    const std::string ir = d.file(std::string(t.triple) + ".ll"), as = d.file(std::string(t.triple) + ".s");
    const std::string err = d.file("clang.err");
    ASSERT_EQ(std::system((base + " -emit-llvm -o '" + ir + "' 2>'" + err + "'").c_str()), 0) << read_text(err);
    ASSERT_EQ(std::system((base + " -o '" + as + "' 2>'" + err + "'").c_str()), 0) << read_text(err);
    const std::string llvm = read_text(ir), assembly = read_text(as);
    EXPECT_EQ(count_word(llvm, "define", true), kernels) << "every kernel, and nothing else, as a function";
    EXPECT_EQ(count_word(llvm, "double"), 0u) << "a double in the LLVM IR";
    EXPECT_EQ(count_word(assembly, t.f64_in_asm), 0u) << "a 64-bit float instruction";
  }
}

}  // namespace
}  // namespace pltrack
