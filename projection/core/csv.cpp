#include "projection/core/csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "projection/core/error.h"
#include "projection/core/text.h"

namespace dome {
namespace {

void split(std::string_view line, std::vector<std::string_view>* cells) {
  cells->clear();
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells->push_back(trim(line.substr(start)));
      return;
    }
    cells->push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i ? "," : "") + names[i];
  return s;
}

}  // namespace

CsvFile CsvFile::read(const std::string& path, bool drop_cut_last_line) {
  return parse(read_text_file(path), path, drop_cut_last_line);
}

CsvFile CsvFile::parse(std::string text, const std::string& name, bool drop_cut_last_line) {
  CsvFile csv;
  csv.path_ = name;
  csv.buffer_ = std::make_unique<std::string>(std::move(text));
  const std::string_view all(*csv.buffer_);
  size_t pos = 0;
  int line_number = 0;
  bool have_header = false;
  std::vector<std::string_view> cells;
  while (pos < all.size()) {
    size_t end = all.find('\n', pos);
    const bool terminated = end != std::string_view::npos;
    if (!terminated) end = all.size();
    const std::string_view line = trim(all.substr(pos, end - pos));
    pos = end + 1;
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    split(line, &cells);
    if (!have_header) {
      for (const auto c : cells) {
        // A repeated name would make column() pick the first silently.
        for (const std::string& seen : csv.header_)
          if (seen == c) throw InputError(name, line_number, seen, "the column appears twice in the header");
        csv.header_.emplace_back(c);
      }
      csv.header_line_ = line_number;
      have_header = true;
      continue;
    }
    if (cells.size() != csv.header_.size()) {
      if (!terminated && drop_cut_last_line) break;
      throw InputError(name, line_number, "",
                       "expected " + std::to_string(csv.header_.size()) + " fields (" + join(csv.header_) +
                           "), got " + std::to_string(cells.size()));
    }
    csv.records_.push_back(CsvRecord{line_number, cells, terminated});
  }
  if (!have_header) throw InputError(name, 0, "", "the file is empty (expected a header line)");
  return csv;
}

void CsvFile::require_header(const std::vector<std::string>& names) const {
  for (const auto& n : names) {
    if (!has_column(n)) {
      throw InputError(path_, header_line_, n, "missing column (expected header: " + join(names) + ")");
    }
  }
  for (const auto& h : header_) {
    bool known = false;
    for (const auto& n : names) known = known || n == h;
    if (!known)
      throw InputError(path_, header_line_, h, "unexpected column (expected header: " + join(names) + ")");
  }
  if (header_ != names)
    throw InputError(path_, header_line_, "", "columns out of order (expected " + join(names) + ")");
}

bool CsvFile::has_column(const std::string& name) const {
  for (const auto& h : header_)
    if (h == name) return true;
  return false;
}

size_t CsvFile::column(const std::string& name) const {
  for (size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  throw InputError(path_, header_line_, name, "missing column");
}

double CsvFile::number(const CsvRecord& record, size_t column) const {
  double v = 0;
  if (!parse_finite_double(record.cells[column], &v)) {
    const std::string cell(record.cells[column]);
    throw InputError(
        path_, record.line, header_[column],
        cell.empty() ? "empty field, expected a number" : "expected a finite number, got '" + cell + "'");
  }
  return v;
}

std::string CsvFile::text(const CsvRecord& record, size_t column) const {
  return std::string(record.cells[column]);
}

CsvWriter::CsvWriter(std::string_view header) : text_(header) { text_ += '\n'; }

void CsvWriter::separate() {
  if (row_started_) text_ += ',';
  row_started_ = true;
}

CsvWriter& CsvWriter::number(double value) {
  separate();
  if (std::isnan(value)) {
    text_ += "nan";
  } else {
    append_number(&text_, value);
  }
  return *this;
}

CsvWriter& CsvWriter::integer(long long value) {
  separate();
  text_ += std::to_string(value);
  return *this;
}

CsvWriter& CsvWriter::text(std::string_view value) {
  separate();
  text_ += value;
  return *this;
}

CsvWriter& CsvWriter::end_row() {
  text_ += '\n';
  row_started_ = false;
  return *this;
}

}  // namespace dome
