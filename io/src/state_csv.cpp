#include "flocktrack/io/state_csv.hpp"

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <memory>
#include <sstream>

#include "flocktrack/io/read_file.hpp"

namespace flocktrack::io {
namespace {

// Every comma separates two cells: "a,b," is three cells, the last empty
// (getline would drop it, and a row with a trailing comma would read).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    cells.push_back(std::move(cell));
    if (comma == std::string::npos) return cells;
    start = comma + 1;
  }
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

// Errors name the file, line and column but never echo the file's contents: a
// scenario names its replay CSV, and its errors must not show a file's lines.
double parse_number(const std::string& cell, const std::string& where) {
  // strtod, not stod: stod throws on underflow, so a subnormal value that
  // write_state_csv printed would not read back.
  char* end = nullptr;
  const double v = cell.empty() ? 0.0 : std::strtod(cell.c_str(), &end);
  const std::size_t used = cell.empty() ? 0 : static_cast<std::size_t>(end - cell.c_str());
  if (used != cell.size() || cell.empty()) throw CsvError(where + ": not a number");
  if (!std::isfinite(v)) throw CsvError(where + ": value must be finite");
  return v;
}

// Where `header` first departs from `expected`, without its contents.
std::string header_mismatch(const std::vector<std::string>& header, const std::vector<std::string>& expected) {
  for (std::size_t c = 0; c < expected.size(); ++c)
    if (c >= header.size() || header[c] != expected[c])
      return "column " + std::to_string(c + 1) + " is not '" + expected[c] + "'";
  return "it has " + std::to_string(header.size()) + " columns, not " + std::to_string(expected.size());
}

// Reads the header and rows of a numeric CSV whose header must equal `expected`.
std::vector<std::vector<double>> read_numeric(const std::filesystem::path& path, const std::string& what,
                                              const std::vector<std::string>& expected) {
  std::istringstream in;
  try {
    in.str(read_file_capped(path, kMaxCsvBytes, what));
  } catch (const InputFileError& e) {
    throw CsvError(e.what());
  }
  std::string line;
  if (!std::getline(in, line)) throw CsvError("'" + path.string() + "' is empty");
  const auto header = split(line);
  if (header != expected)
    throw CsvError("'" + path.string() + "': header must be '" + joined(expected) + "'; " +
                   header_mismatch(header, expected));
  std::vector<std::vector<double>> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    const auto cells = split(line);
    const std::string where = path.string() + " line " + std::to_string(number);
    if (cells.size() != expected.size())
      throw CsvError(where + ": expected " + std::to_string(expected.size()) + " columns, got " +
                     std::to_string(cells.size()));
    std::vector<double> row;
    for (std::size_t c = 0; c < cells.size(); ++c)
      row.push_back(parse_number(cells[c], where + ", column " + expected[c]));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

std::vector<AgentState> read_state_csv(const std::filesystem::path& path, int dimensions) {
  std::vector<std::string> header = {"id", "qx", "qy"};
  if (dimensions == 3) header.push_back("qz");
  header.insert(header.end(), {"px", "py"});
  if (dimensions == 3) header.push_back("pz");
  const auto rows = read_numeric(path, "state CSV", header);
  if (rows.empty()) throw CsvError("'" + path.string() + "' has no agents");
  std::vector<AgentState> agents(rows.size());
  std::vector<char> seen(rows.size(), 0);
  for (const auto& row : rows) {
    const double idv = row[0];
    if (idv != std::floor(idv) || idv < 0 || idv >= static_cast<double>(rows.size()))
      throw CsvError("'" + path.string() + "': ids must be 0.." + std::to_string(rows.size() - 1) + ", got " +
                     std::to_string(idv));
    const int id = static_cast<int>(idv);
    if (seen[id]) throw CsvError("'" + path.string() + "': id " + std::to_string(id) + " appears twice");
    seen[id] = 1;
    AgentState& a = agents[id];
    a.id = id;
    for (int d = 0; d < dimensions; ++d) {
      a.q[d] = row[1 + d];
      a.p[d] = row[1 + dimensions + d];
    }
  }
  return agents;
}

void write_state_csv(const std::filesystem::path& path, std::span<const AgentState> agents, int dimensions) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw CsvError("cannot write '" + path.string() + "'");
  std::fputs(dimensions == 3 ? "id,qx,qy,qz,px,py,pz\n" : "id,qx,qy,px,py\n", f.get());
  for (const AgentState& a : agents) {
    std::fprintf(f.get(), "%d", a.id);
    for (int d = 0; d < dimensions; ++d) std::fprintf(f.get(), ",%.17g", a.q[d]);
    for (int d = 0; d < dimensions; ++d) std::fprintf(f.get(), ",%.17g", a.p[d]);
    std::fputc('\n', f.get());
  }
}

std::vector<target::Waypoint> read_target_csv(const std::filesystem::path& path, int dimensions) {
  std::vector<std::string> header = {"t", "qx", "qy"};
  if (dimensions == 3) header.push_back("qz");
  std::vector<target::Waypoint> points;
  for (const auto& row : read_numeric(path, "target CSV", header)) {
    target::Waypoint w;
    w.t = row[0];
    for (int d = 0; d < dimensions; ++d) w.q[d] = row[1 + d];
    points.push_back(w);
  }
  return points;
}

}  // namespace flocktrack::io
