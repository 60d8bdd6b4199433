#pragma once
// CSV input with errors that name the file, the line and the column.
// Format: a header line of column names, then one record per line; commas
// separate fields; blank lines and lines starting with '#' are skipped; CRLF
// line ends are accepted. No quoting (none of our formats needs it).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace dome {

struct CsvRecord {
  int line = 0;                         // 1-based line number in the file
  std::vector<std::string_view> cells;  // views into CsvFile's buffer
  bool terminated = true;               // false for a last line with no line end (a writer cut short)
};

class CsvFile {
 public:
  // Reads the whole file. Throws InputError if it cannot be read, is empty,
  // or a record has a different number of fields from the header (with
  // `drop_cut_last_line`, an unterminated last line of the wrong length is
  // dropped instead: what a killed writer leaves).
  static CsvFile read(const std::string& path, bool drop_cut_last_line = false);
  // Parses text already in memory (`name` is used in error messages).
  static CsvFile parse(std::string text, const std::string& name, bool drop_cut_last_line = false);

  CsvFile(CsvFile&&) = default;
  CsvFile& operator=(CsvFile&&) = default;

  const std::string& path() const { return path_; }
  const std::vector<std::string>& header() const { return header_; }
  int header_line() const { return header_line_; }
  const std::vector<CsvRecord>& records() const { return records_; }

  // Throws unless the header is exactly `names`, in this order: a missing,
  // extra or misspelt column is an error naming it.
  void require_header(const std::vector<std::string>& names) const;
  // Index of a column; throws if absent.
  size_t column(const std::string& name) const;
  bool has_column(const std::string& name) const;

  // The cell as a finite number; throws naming line and column for text,
  // empty cells, NaN or infinity.
  double number(const CsvRecord& record, size_t column) const;
  // The cell as text (trimmed).
  std::string text(const CsvRecord& record, size_t column) const;

 private:
  CsvFile() = default;
  std::string path_;
  std::unique_ptr<std::string> buffer_;  // heap-held: records view into it across moves
  std::vector<std::string> header_;
  int header_line_ = 0;
  std::vector<CsvRecord> records_;
};

// Builds CSV text in the same format: a header, then rows whose cells are
// separated by commas; numbers in their shortest round-trip form.
//   CsvWriter csv("x_px,y_px,visible");
//   csv.number(x).number(y).integer(1).end_row();
class CsvWriter {
 public:
  explicit CsvWriter(std::string_view header);
  CsvWriter& number(double value);  // NaN as "nan"
  CsvWriter& integer(long long value);
  CsvWriter& text(std::string_view value);  // as given: the caller keeps commas and line ends out
  CsvWriter& empty() { return text(""); }
  CsvWriter& end_row();
  void reserve(size_t bytes) { text_.reserve(bytes); }
  const std::string& str() const { return text_; }

 private:
  void separate();
  std::string text_;
  bool row_started_ = false;
};

}  // namespace dome
