// The one place that includes the OpenCL C++ bindings, with the settings
// every host file must share: OpenCL 1.2 API, exceptions for errors.
#pragma once

#ifndef CL_HPP_TARGET_OPENCL_VERSION
#define CL_HPP_TARGET_OPENCL_VERSION 120
#endif
#ifndef CL_HPP_MINIMUM_OPENCL_VERSION
#define CL_HPP_MINIMUM_OPENCL_VERSION 120
#endif
#ifndef CL_HPP_ENABLE_EXCEPTIONS
#define CL_HPP_ENABLE_EXCEPTIONS
#endif
#include <CL/opencl.hpp>

#include <string>

namespace pltrack::opencl {

// "CL_OUT_OF_RESOURCES (-5)" for an OpenCL status code.
std::string status_name(cl_int status);

// A readable message for a failed OpenCL call: "<context>: <call> failed with CL_... (-n)".
std::string describe(const cl::Error& e, const std::string& context);

}  // namespace pltrack::opencl
