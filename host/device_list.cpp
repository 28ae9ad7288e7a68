#include "host/device_list.hpp"

#include <sstream>
#include <stdexcept>

namespace pltrack::opencl {

std::vector<DeviceEntry> enumerate_devices() {
  std::vector<DeviceEntry> out;
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error&) {
    return out;  // no ICD or no platform
  }
  for (std::size_t p = 0; p < platforms.size(); ++p) {
    std::vector<cl::Device> devices;
    try {
      platforms[p].getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;  // a platform without devices
    }
    for (const cl::Device& d : devices) {
      DeviceEntry e;
      e.index = static_cast<int>(out.size());
      e.platform_index = static_cast<int>(p);
      e.platform = platforms[p];
      e.device = d;
      out.push_back(e);
    }
  }
  return out;
}

std::string trim_info(std::string s) {
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ' || s.back() == '\n')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return s.substr(i);
}

namespace {

std::string device_type_name(cl_device_type t) {
  if (t & CL_DEVICE_TYPE_GPU) return "GPU";
  if (t & CL_DEVICE_TYPE_CPU) return "CPU";
  if (t & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  return "other";
}

int default_device(const std::vector<DeviceEntry>& devices) {
  for (const DeviceEntry& e : devices) {
    if (e.device.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_GPU) return e.index;
  }
  return 0;
}

}  // namespace

int select_device(int requested, const std::string& origin, const std::vector<DeviceEntry>& devices) {
  if (devices.empty()) {
    throw std::runtime_error(
        "no OpenCL device found (install an OpenCL driver, e.g. pocl-opencl-icd for the CPU, or a GPU driver)");
  }
  if (requested < 0) return default_device(devices);
  if (requested >= static_cast<int>(devices.size())) {
    throw std::runtime_error(origin + " " + std::to_string(requested) + " is out of range: " +
                             std::to_string(devices.size()) + " OpenCL device(s) (pltrack devices lists them)");
  }
  return requested;
}

std::string describe_devices() {
  const std::vector<DeviceEntry> devices = enumerate_devices();
  std::ostringstream out;
  if (devices.empty()) {
    out << "no OpenCL platform or device found\n";
    return out.str();
  }
  const int def = default_device(devices);
  int last_platform = -1;
  for (const DeviceEntry& e : devices) {
    if (e.platform_index != last_platform) {
      last_platform = e.platform_index;
      out << "platform " << e.platform_index << ": " << trim_info(e.platform.getInfo<CL_PLATFORM_NAME>()) << " ("
          << trim_info(e.platform.getInfo<CL_PLATFORM_VERSION>()) << ")\n";
    }
    const cl::Device& d = e.device;
    out << "  device " << e.index << (e.index == def ? " [default]" : "") << ": " << trim_info(d.getInfo<CL_DEVICE_NAME>())
        << "\n    type " << device_type_name(d.getInfo<CL_DEVICE_TYPE>()) << ", "
        << trim_info(d.getInfo<CL_DEVICE_VERSION>()) << ", " << trim_info(d.getInfo<CL_DEVICE_OPENCL_C_VERSION>())
        << ", driver " << trim_info(d.getInfo<CL_DRIVER_VERSION>()) << "\n    " << d.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>()
        << " compute units, " << (d.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>() >> 20) << " MiB global memory, max work-group "
        << d.getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>() << "\n";
  }
  out << "select with --device N or PLTRACK_OPENCL_DEVICE=N\n";
  return out.str();
}

}  // namespace pltrack::opencl
