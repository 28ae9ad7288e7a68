// What every file reader shares: the open file, the validator (sensor size,
// drop counts, error messages that name the file and position) and the
// format it reports. A format's reader derives from this and implements
// only next_batch() and its header parsing.
#pragma once

#include <string>

#include "io/file.hpp"
#include "io/reader.hpp"
#include "io/validator.hpp"

namespace pltrack::io {

class FileReader : public EventReader {
 public:
  SensorSize sensor() const final { return validator_.sensor(); }
  Format format() const final { return format_; }
  const ReadCounts& counts() const final { return validator_.counts(); }
  bool live() const final { return file_.is_stream(); }

 protected:
  // `sensor`: the size until the header says otherwise (set_sensor).
  // Errors name file_.path(): "stdin" for standard input.
  FileReader(const std::string& path, const ReaderOptions& options, Format format, SensorSize sensor)
      : file_(path), validator_(file_.path(), sensor, options.drop_invalid), format_(format) {}

  InputFile file_;
  EventValidator validator_;

 private:
  Format format_;
};

}  // namespace pltrack::io
