#include "io/text_format.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <tuple>
#include <vector>

#include "io/file_reader.hpp"

namespace pltrack::io {

std::optional<Micros> parse_decimal_seconds(std::string_view s) {
  std::size_t i = 0;
  Micros seconds = 0;
  std::size_t int_digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
    // 12 digits of seconds keep every value far inside int64 microseconds.
    if (++int_digits > 12) return std::nullopt;
    seconds = seconds * 10 + (s[i] - '0');
    ++i;
  }
  Micros micros = 0;
  std::size_t frac_digits = 0;
  bool round_up = false;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
      if (frac_digits < 6) {
        micros = micros * 10 + (s[i] - '0');
      } else if (frac_digits == 6) {
        // The remainder beyond 6 decimals is >= one half exactly when its
        // first digit is >= 5: halves round up.
        round_up = s[i] >= '5';
      }
      ++frac_digits;
      ++i;
    }
  }
  if (i != s.size() || int_digits + frac_digits == 0) return std::nullopt;
  for (std::size_t k = frac_digits; k < 6; ++k) micros *= 10;
  return seconds * 1'000'000 + micros + (round_up ? 1 : 0);
}

std::optional<PlainTextEvent> parse_plain_text_line(std::string_view line) {
  const char* c = line.data();
  const char* const end = c + line.size();
  const auto digit = [&] { return c < end && static_cast<unsigned>(*c - '0') < 10u; };
  const auto spaces = [&] {
    const char* s = c;
    while (c < end && (*c == ' ' || *c == '\t' || *c == '\r')) ++c;
    return c != s;
  };
  const auto number = [&](std::ptrdiff_t max_digits, std::int64_t& v) {
    const char* s = c;
    v = 0;
    while (digit()) {
      if (c - s == max_digits) return false;  // longer: the general parser's (no overflow here)
      v = v * 10 + (*c++ - '0');
    }
    return c != s;
  };
  PlainTextEvent e;
  std::int64_t seconds = 0, micros = 0;
  if (!number(12, seconds)) return std::nullopt;
  int frac_digits = 0;
  bool round_up = false;
  if (c < end && *c == '.') {
    for (++c; digit(); ++c, ++frac_digits) {
      if (frac_digits < 6) {
        micros = micros * 10 + (*c - '0');
      } else if (frac_digits == 6) {
        round_up = *c >= '5';  // as parse_decimal_seconds: halves up
      }
    }
  }
  if (!spaces() || !number(9, e.x) || !spaces() || !number(9, e.y) || !spaces()) return std::nullopt;
  if (c < end && (*c == '0' || *c == '1')) {
    e.p = *c++ == '1' ? 1 : 0;
  } else if (end - c >= 2 && c[0] == '-' && c[1] == '1') {
    e.p = 0;
    c += 2;
  } else {
    return std::nullopt;
  }
  spaces();
  if (c != end) return std::nullopt;
  for (int k = frac_digits; k < 6; ++k) micros *= 10;
  e.t = seconds * 1'000'000 + micros + (round_up ? 1 : 0);
  return e;
}

std::string format_seconds(Micros t) {
  char buf[40];
  const bool negative = t < 0;
  const Micros a = negative ? -t : t;
  const int n = std::snprintf(buf, sizeof buf, "%s%lld.%06lld", negative ? "-" : "", static_cast<long long>(a / 1'000'000),
                              static_cast<long long>(a % 1'000'000));
  return std::string(buf, static_cast<std::size_t>(n));
}

namespace {

constexpr std::size_t kChunk = 1 << 20;
constexpr std::size_t kMaxLine = 4096;

// A field quoted in an error message: at most 40 bytes, control bytes as '?'.
std::string clip(std::string_view f) {
  std::string out;
  for (char c : f.substr(0, 40)) out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  if (f.size() > 40) out += "...";
  return out;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

}  // namespace

TextLine parse_text_line(std::string_view line) {
  TextLine r;
  std::size_t i = 0;
  auto skip_space = [&] {
    while (i < line.size() && is_space(line[i])) ++i;
  };
  auto next_field = [&]() -> std::string_view {
    skip_space();
    const std::size_t s = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    return line.substr(s, i - s);
  };
  const auto error = [&](std::string message) {
    r.kind = TextLine::Error;
    r.error = std::move(message);
    return r;
  };
  skip_space();
  if (i == line.size() || line[i] == '#') {  // blank or comment
    r.kind = TextLine::Skip;
    return r;
  }
  const auto f_t = next_field();
  const auto f_x = next_field();
  const auto f_y = next_field();
  const auto f_p = next_field();
  skip_space();
  if (f_p.empty() || i != line.size()) return error("expected 4 fields \"t x y p\", got \"" + clip(line) + "\"");
  const auto t = parse_decimal_seconds(f_t);
  if (!t) return error("bad timestamp \"" + clip(f_t) + "\" (decimal seconds expected)");
  r.event.t = *t;
  for (const auto& [f, name, v] : {std::tuple{f_x, "x", &r.event.x}, std::tuple{f_y, "y", &r.event.y}}) {
    const bool digits_only = !f.empty() && f.find_first_not_of("0123456789") == std::string_view::npos;
    auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), *v);
    if (!digits_only || ec != std::errc() || ptr != f.data() + f.size()) {
      return error(std::string("bad ") + name + " coordinate \"" + clip(f) + "\"");
    }
  }
  if (f_p == "1") {
    r.event.p = 1;
  } else if (f_p == "0" || f_p == "-1") {
    r.event.p = 0;
  } else {
    return error("bad polarity \"" + clip(f_p) + "\" (0, 1 or -1 expected)");
  }
  r.kind = TextLine::Event;
  return r;
}

namespace {

class TextReader final : public FileReader {
 public:
  TextReader(const std::string& path, const ReaderOptions& options)
      : FileReader(path, options, Format::Text, options.sensor.value_or(SensorSize{})) {
    // Small files get a small buffer; a line never spans more than kMaxLine.
    buf_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(file_.size(), kChunk)) + kMaxLine + 1);
  }

  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    std::string_view line;
    // With events in hand, a live input that has nothing more now ends the batch.
    while (out.size() < max_events && next_line(line, out.empty())) {
      if (const auto e = parse_plain_text_line(line)) {
        if (validator_.accept(e->t, e->x, e->y, [&] { return "line " + std::to_string(line_no_); })) {
          out.push_back(Event{e->t, static_cast<std::uint16_t>(e->x), static_cast<std::uint16_t>(e->y), e->p});
        }
      } else {
        parse_line(line, out);  // anything unusual, errors included
      }
    }
    return !out.empty();
  }

 private:
  // Hands out the next line (without '\n'), refilling the buffer as needed;
  // false at the end, or, unless `wait`, when the input has no more now.
  bool next_line(std::string_view& line, bool wait) {
    for (;;) {
      const char* start = buf_.data() + begin_;
      const void* nl = std::memchr(start, '\n', end_ - begin_);
      if (nl) {
        const std::size_t len = static_cast<const char*>(nl) - start;
        if (len > kMaxLine) {
          validator_.fail("line " + std::to_string(line_no_ + 1), "line longer than " + std::to_string(kMaxLine) + " bytes");
        }
        line = std::string_view(start, len);
        begin_ += len + 1;
        ++line_no_;
        return true;
      }
      if (eof_) {
        if (begin_ == end_) return false;
        if (end_ - begin_ > kMaxLine) {
          validator_.fail("line " + std::to_string(line_no_ + 1), "line longer than " + std::to_string(kMaxLine) + " bytes");
        }
        line = std::string_view(start, end_ - begin_);  // last line without '\n'
        begin_ = end_;
        ++line_no_;
        return true;
      }
      if (end_ - begin_ > kMaxLine) {
        validator_.fail("line " + std::to_string(line_no_ + 1), "line longer than " + std::to_string(kMaxLine) + " bytes");
      }
      if (!wait && !file_.ready()) return false;
      std::memmove(buf_.data(), start, end_ - begin_);
      end_ -= begin_;
      begin_ = 0;
      const std::size_t got = file_.read_some(buf_.data() + end_, buf_.size() - end_);
      if (got == 0) eof_ = true;
      end_ += got;
    }
  }

  void parse_line(std::string_view line, EventBatch& out) {
    const TextLine r = parse_text_line(line);
    if (r.kind == TextLine::Skip) return;
    auto where = [&] { return "line " + std::to_string(line_no_); };
    if (r.kind == TextLine::Error) validator_.fail(where(), r.error);
    if (validator_.accept(r.event.t, r.event.x, r.event.y, where)) {
      out.push_back(Event{r.event.t, static_cast<std::uint16_t>(r.event.x), static_cast<std::uint16_t>(r.event.y), r.event.p});
    }
  }

  std::vector<char> buf_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  bool eof_ = false;
  std::uint64_t line_no_ = 0;
};

class TextWriter final : public EventWriter {
 public:
  explicit TextWriter(const std::string& path) : file_(path) {}
  void write(const EventBatch& b) override {
    std::string out;
    out.reserve(b.size() * 28);
    char buf[64];
    for (std::size_t i = 0; i < b.size(); ++i) {
      const std::string ts = format_seconds(b.t[i]);
      const int n = std::snprintf(buf, sizeof buf, " %u %u %u\n", b.x[i], b.y[i], b.p[i]);
      out += ts;
      out.append(buf, static_cast<std::size_t>(n));
    }
    file_.write(out);
  }
  void flush() override { file_.flush(); }
  void finish() override { file_.commit(); }

 private:
  AtomicOutputFile file_;
};

}  // namespace

std::unique_ptr<EventReader> open_text_reader(const std::string& path, const ReaderOptions& options) {
  return std::make_unique<TextReader>(path, options);
}

std::unique_ptr<EventWriter> open_text_writer(const std::string& path, SensorSize) {
  return std::make_unique<TextWriter>(path);
}

}  // namespace pltrack::io
