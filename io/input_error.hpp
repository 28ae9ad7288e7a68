#pragma once

#include <stdexcept>
#include <string>

namespace pltrack::io {

// Every problem with an input file: the message names the file and the
// position (line or byte offset), so a user can find the bad spot.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pltrack::io
