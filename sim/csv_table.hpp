// Reading the project's small CSV files (tracks, ground truth): a header
// row names the columns; bad input raises io::InputError naming the file,
// the line and the column.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace pltrack::sim {

class CsvTable {
 public:
  // Opens the file and reads the header. Throws io::InputError.
  explicit CsvTable(std::string path);
  // Index of a column; throws io::InputError if the header lacks it.
  std::size_t column(std::string_view name) const;
  bool has_column(std::string_view name) const;
  // Reads the next data row (blank lines are skipped); false at the end.
  bool next();
  double number(std::size_t col) const;
  std::int64_t integer(std::size_t col) const;
  std::string_view text(std::size_t col) const;
  std::uint64_t line_number() const { return line_no_; }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(std::size_t col, const std::string& what) const;
  std::string path_;
  std::ifstream in_;
  std::vector<std::string> header_;
  std::string line_;
  std::vector<std::string_view> fields_;
  std::uint64_t line_no_ = 0;
};

}  // namespace pltrack::sim
