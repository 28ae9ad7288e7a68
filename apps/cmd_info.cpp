// pltrack info: the figures of an event file, as one JSON object.
#include <cstdio>

#include "apps/commands.hpp"
#include "apps/common.hpp"
#include "io/info.hpp"

namespace pltrack::cli {

int cmd_info(Args& args) {
  const io::ReaderOptions options = take_reader_options(args);
  const std::string path = args.positionals(1, 1)[0];
  std::printf("%s\n", io::info_json(path, options).c_str());
  return 0;
}

}  // namespace pltrack::cli
