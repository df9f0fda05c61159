#include "sas_helpers.h"

#include <fstream>
#include <sstream>

#include "tests/support/test_support.h"

namespace mars::test {

std::optional<std::map<std::pair<std::string, std::string>, ReferenceRow>> reference_rows() {
  auto bench = benchmarks_dir();
  if (!bench) return std::nullopt;
  const auto path = bench->parent_path() / "reference" / "fd-lama-first.tsv";
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::map<std::pair<std::string, std::string>, ReferenceRow> rows;
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) cells.push_back(cell);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    ReferenceRow r;
    r.translate_time_s = std::stod(row["translate_time_s"]);
    r.sas_variables = std::stoi(row["sas_variables"]);
    r.sas_operators = std::stoi(row["sas_operators"]);
    rows[{row["domain"], row["problem"]}] = r;
  }
  return rows;
}

}  // namespace mars::test
