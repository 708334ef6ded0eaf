#pragma once
// A CSV file's columns declared once: name, unit, meaning and how a row fills the cell. The
// writer makes the header and the lines from the list, `msdm schema FILE` prints it for
// docs/outputs.md (tested against the doc).

#include <fmt/format.h>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace msdm::reports {

template <class Row> struct CsvColumn {
  std::string_view name, unit, meaning;
  std::function<std::string(const Row&)> cell;
};

template <class Row> std::string csv_header(const std::vector<CsvColumn<Row>>& cols) {
  std::string h;
  for (const CsvColumn<Row>& c : cols)
    h.append(h.empty() ? "" : ",").append(c.name);
  return h + "\n";
}

template <class Row> std::string csv_line(const std::vector<CsvColumn<Row>>& cols, const Row& r) {
  std::string s;
  for (std::size_t k = 0; k < cols.size(); ++k)
    s.append(k == 0 ? "" : ",").append(cols[k].cell(r));
  return s + "\n";
}

template <class Row> std::string csv_markdown(const std::vector<CsvColumn<Row>>& cols) {
  std::string md = "| column | unit | meaning |\n|---|---|---|\n";
  for (const CsvColumn<Row>& c : cols)
    md += fmt::format("| `{}` | {} | {} |\n", c.name, c.unit.empty() ? "-" : c.unit, c.meaning);
  return md;
}

} // namespace msdm::reports
