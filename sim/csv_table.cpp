#include "sim/csv_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "io/input_error.hpp"

namespace pltrack::sim {

namespace {

void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(line.substr(start));
      return;
    }
    out.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.remove_suffix(1);
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  return s;
}

}  // namespace

CsvTable::CsvTable(std::string path) : path_(std::move(path)), in_(path_) {
  if (!in_) throw io::InputError(path_ + ": cannot open file");
  if (!std::getline(in_, line_)) throw io::InputError(path_ + ": empty file (no CSV header)");
  line_no_ = 1;
  split(line_, fields_);
  for (const auto f : fields_) header_.emplace_back(trim(f));
}

bool CsvTable::has_column(std::string_view name) const {
  for (const auto& h : header_) {
    if (h == name) return true;
  }
  return false;
}

std::size_t CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  throw io::InputError(path_ + ":1: the header has no column \"" + std::string(name) + "\"");
}

bool CsvTable::next() {
  while (std::getline(in_, line_)) {
    ++line_no_;
    if (trim(line_).empty()) continue;
    split(line_, fields_);
    if (fields_.size() != header_.size()) {
      throw io::InputError(path_ + ":" + std::to_string(line_no_) + ": " + std::to_string(fields_.size()) +
                           " fields, the header has " + std::to_string(header_.size()));
    }
    return true;
  }
  return false;
}

void CsvTable::fail(std::size_t col, const std::string& what) const {
  throw io::InputError(path_ + ":" + std::to_string(line_no_) + ": column " + header_.at(col) + ": " + what);
}

std::string_view CsvTable::text(std::size_t col) const { return trim(fields_.at(col)); }

double CsvTable::number(std::size_t col) const {
  const std::string s(text(col));
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
    fail(col, "\"" + s + "\" is not a finite number");
  }
  return v;
}

std::int64_t CsvTable::integer(std::size_t col) const {
  const std::string s(text(col));
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) fail(col, "\"" + s + "\" is not an integer");
  return v;
}

}  // namespace pltrack::sim
