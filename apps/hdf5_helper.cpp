// pltrack-hdf5-reader FILE: the helper process of the HDF5 reader
// (io/hdf5_isolated.cpp). It decodes FILE's columns with libhdf5 and writes
// them to standard output for the reader; a malformed file that crashes
// libhdf5 ends this process only. Not meant to be run by hand.
#include <sys/resource.h>

#include <cstdio>

#include "io/hdf5_columns.hpp"

namespace {

// libhdf5 asks for absurd amounts of memory on some malformed files
// (metadata sizes read from the file): fail the allocation instead of taking
// the machine's memory. The reader needs a few MiB; ASan reserves terabytes
// of address space, so not under it.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
constexpr bool kSanitized = __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer);
#else
constexpr bool kSanitized = false;
#endif

void limit_memory() {
  if (kSanitized) return;
  constexpr rlim_t kLimit = rlim_t{4} << 30;
  rlimit r{};
  if (getrlimit(RLIMIT_AS, &r) == 0 && (r.rlim_max == RLIM_INFINITY || r.rlim_max > kLimit)) {
    r.rlim_cur = kLimit;
    setrlimit(RLIMIT_AS, &r);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FILE.h5 (the HDF5 reader's helper process; output for pltrack only)\n", argv[0]);
    return 2;
  }
  limit_memory();
  return pltrack::io::write_hdf5_columns(argv[1], 1);
}
