#include "io/prophesee_header.hpp"

#include <charconv>
#include <vector>

#include "io/input_error.hpp"

namespace pltrack::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool parse_int(std::string_view s, int& out) {
  s = trim(s);
  if (s.empty()) return false;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 60)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out;
}

}  // namespace

std::optional<SensorSize> prophesee_plugin_sensor(std::string_view plugin) {
  auto has = [&](std::string_view s) { return plugin.find(s) != std::string_view::npos; };
  if (has("gen4") || has("imx636") || has("imx646")) return SensorSize{1280, 720};  // Gen4 / Gen4.1 / IMX636
  if (has("genx320") || has("gx320")) return SensorSize{320, 320};
  if (has("gen3")) return SensorSize{640, 480};  // Gen3 / Gen3.1 VGA
  return std::nullopt;
}

PropheseeHeader parse_prophesee_header(std::string_view head, bool complete, const std::string& path) {
  PropheseeHeader h;
  std::optional<SensorSize> geometry, format_size, camera_size;
  std::size_t pos = 0;
  auto fail = [&](std::size_t at, const std::string& what) -> void {
    throw InputError(path + ": byte " + std::to_string(at) + ": " + what);
  };
  while (pos < head.size() && head[pos] == '%') {
    const std::size_t eol = head.find('\n', pos);
    if (eol == std::string_view::npos) {
      if (!complete) {
        if (head.size() >= kPropheseeMaxHeaderBytes) {
          fail(pos, "Prophesee header longer than " + std::to_string(kPropheseeMaxHeaderBytes) + " bytes");
        }
        break;  // detection on a short prefix: the rest is unknown
      }
    }
    const std::size_t line_end = eol == std::string_view::npos ? head.size() : eol;
    const std::string_view line = trim(head.substr(pos + 1, line_end - pos - 1));
    const std::size_t line_pos = pos;
    pos = eol == std::string_view::npos ? head.size() : eol + 1;

    const std::size_t sp = line.find_first_of(" \t");
    const std::string_view key = line.substr(0, sp);
    const std::string_view value = sp == std::string_view::npos ? std::string_view{} : trim(line.substr(sp + 1));
    if (key == "end") break;
    if (key == "evt") {
      h.encoding = std::string(value);
      if (value == "2.0") {
        h.format = Format::Evt2;
      } else if (value == "3.0") {
        h.format = Format::Evt3;
      } else {
        fail(line_pos, "unsupported Prophesee encoding \"evt " + printable(value) + "\" (EVT 2.0 and 3.0 are read)");
      }
    } else if (key == "format") {
      const std::size_t semi = value.find(';');
      const std::string_view name = trim(value.substr(0, semi));
      h.encoding = std::string(name);
      if (name == "EVT2") {
        h.format = Format::Evt2;
      } else if (name == "EVT3") {
        h.format = Format::Evt3;
      } else {
        fail(line_pos, "unsupported Prophesee encoding \"" + printable(name) + "\" (EVT2 and EVT3 are read)");
      }
      int w = -1, hh = -1;
      std::string_view rest = semi == std::string_view::npos ? std::string_view{} : value.substr(semi + 1);
      while (!rest.empty()) {
        const std::size_t next = rest.find(';');
        const std::string_view kv = rest.substr(0, next);
        rest = next == std::string_view::npos ? std::string_view{} : rest.substr(next + 1);
        const std::size_t eq = kv.find('=');
        if (eq == std::string_view::npos) continue;
        const std::string_view k = trim(kv.substr(0, eq));
        int v = 0;
        if (k == "width" || k == "height") {
          if (!parse_int(kv.substr(eq + 1), v)) fail(line_pos, "bad " + std::string(k) + " in the format line");
          (k == "width" ? w : hh) = v;
        }
      }
      if (w != -1 || hh != -1) format_size = SensorSize{w, hh};
    } else if (key == "geometry") {
      const std::size_t x = value.find('x');
      SensorSize s{-1, -1};
      if (x == std::string_view::npos || !parse_int(value.substr(0, x), s.width) ||
          !parse_int(value.substr(x + 1), s.height)) {
        fail(line_pos, "bad geometry \"" + printable(value) + "\" (WxH expected)");
      }
      geometry = s;
    } else if (key == "plugin_name") {
      if (!camera_size) camera_size = prophesee_plugin_sensor(value);
    } else if (key == "sensor_generation") {
      if (value == "4.1" || value == "4.0" || value == "4") camera_size = SensorSize{1280, 720};
      if (value == "3.1" || value == "3.0" || value == "3") camera_size = SensorSize{640, 480};
    }
  }
  h.data_offset = pos;
  h.sensor = geometry ? geometry : format_size ? format_size : camera_size;
  if (h.sensor && (h.sensor->width < 1 || h.sensor->height < 1 || h.sensor->width > kPropheseeMaxSize ||
                   h.sensor->height > kPropheseeMaxSize)) {
    fail(0, "header sensor size " + std::to_string(h.sensor->width) + "x" + std::to_string(h.sensor->height) +
                " outside 1..2048 (EVT 2.0 / 3.0 limit)");
  }
  return h;
}

SensorSize prophesee_sensor_size(const PropheseeHeader& h, const ReaderOptions& options, const std::string& path) {
  if (options.sensor) return *options.sensor;
  if (h.sensor) return *h.sensor;
  throw InputError(path + ": byte 0: the Prophesee header gives no sensor size (no geometry, format width/height "
                   "or known plugin_name): pass --sensor WxH");
}

PropheseeHeader read_prophesee_header(InputFile& file) {
  std::string head(kPropheseeMaxHeaderBytes, '\0');
  file.seek(0);
  const std::size_t n = file.read(head.data(), head.size());
  head.resize(n);
  PropheseeHeader h = parse_prophesee_header(head, n < kPropheseeMaxHeaderBytes || file.offset() >= file.size(),
                                             file.path());
  if (!h.format) throw InputError(file.path() + ": byte 0: Prophesee RAW header without an EVT 2.0 / 3.0 version line");
  file.seek(h.data_offset);
  return h;
}

}  // namespace pltrack::io
