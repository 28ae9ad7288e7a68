// The OpenCL devices of this machine, numbered across platforms in the
// order the ICD loader reports them (platform order, then device order):
// what --device N selects.
#pragma once

#include <string>
#include <vector>

#include "host/cl.hpp"

namespace pltrack::opencl {

struct DeviceEntry {
  int index = 0;
  int platform_index = 0;
  cl::Platform platform;
  cl::Device device;
};

std::vector<DeviceEntry> enumerate_devices();

// The device a run uses: `requested` (>= 0, from `origin`, e.g. "--device")
// or, for -1, the first GPU, else device 0. Throws std::runtime_error when
// there is no device or the index is out of range.
int select_device(int requested, const std::string& origin, const std::vector<DeviceEntry>& devices);

// A human-readable list of platforms and devices (pltrack devices); marks the
// device that the default selection would pick.
std::string describe_devices();

// An OpenCL info string without the trailing NULs and blanks some drivers add.
std::string trim_info(std::string s);

}  // namespace pltrack::opencl
