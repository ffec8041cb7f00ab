#include "common/env/ascii_map.h"

#include <fstream>
#include <sstream>
#include <vector>

#include "common/env/placement.h"

namespace irvic::env {
namespace {

[[noreturn]] void fail(const std::string& source, int line, int column, const std::string& what) {
  throw MapError(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what);
}

int direction_of(char c) {
  switch (c) {
    case '>': return 0;
    case 'v': return 1;
    case '<': return 2;
    case '^': return 3;
    default: return -1;
  }
}

}  // namespace

AsciiMap parse_ascii_map(const std::string& text, const std::string& source) {
  std::vector<std::string> rows;
  std::vector<int> line_numbers;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line[0] == ';') continue;
    if (line.empty() && rows.empty()) continue;  // blank lines before the map
    rows.push_back(line);
    line_numbers.push_back(line_number);
  }
  while (!rows.empty() && rows.back().empty()) {
    rows.pop_back();
    line_numbers.pop_back();
  }
  if (rows.empty()) throw MapError(source + ": the map is empty");
  const int width = static_cast<int>(rows[0].size());
  const int height = static_cast<int>(rows.size());
  if (width < 3 || height < 3) {
    fail(source, line_numbers[0], 1, "a map needs at least 3x3 cells, got " + std::to_string(width) + "x" +
                                         std::to_string(height));
  }

  AsciiMap map;
  map.grid = Grid(width, height);
  for (int y = 0; y < height; ++y) {
    const std::string& row = rows[y];
    const int ln = line_numbers[y];
    if (static_cast<int>(row.size()) != width) {
      fail(source, ln, static_cast<int>(std::min(row.size(), static_cast<size_t>(width))) + 1,
           "row has " + std::to_string(row.size()) + " cells, the first row has " + std::to_string(width));
    }
    for (int x = 0; x < width; ++x) {
      const char c = row[x];
      const bool border = x == 0 || y == 0 || x == width - 1 || y == height - 1;
      if (border && c != '#') fail(source, ln, x + 1, std::string("the border must be wall '#', found '") + c + "'");
      Cell cell = kEmptyCell;
      switch (c) {
        case '#': cell = kWallCell; break;
        case '.':
        case ' ': break;
        case 'G':
          if (map.goal_pos != kNoPosition) fail(source, ln, x + 1, "a second goal 'G' (only one is allowed)");
          cell = kGoalCell;
          map.goal_pos = {x, y};
          break;
        case 'D': cell = door_cell(Colour::Yellow, DoorState::Closed); break;
        case '_': cell = door_cell(Colour::Yellow, DoorState::Open); break;
        case 'L': cell = door_cell(Colour::Yellow, DoorState::Locked); break;
        default: {
          const int dir = direction_of(c);
          if (dir < 0) {
            fail(source, ln, x + 1,
                 std::string("unknown cell '") + c + "' (use # . G D _ L > v < ^, or a space for empty)");
          }
          if (map.agent_pos != kNoPosition) fail(source, ln, x + 1, "a second agent start (only one is allowed)");
          map.agent_pos = {x, y};
          map.agent_dir = dir;
        }
      }
      map.grid.set({x, y}, cell);
    }
  }
  if (map.agent_pos == kNoPosition) {
    bool any_free = false;
    for (const Cell& c : map.grid.cells()) any_free = any_free || c.type == ObjectType::Empty;
    if (!any_free) throw MapError(source + ": the map has no empty cell to spawn the agent on");
  }
  return map;
}

AsciiMap load_ascii_map(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw MapError(path + ": cannot open the map file");
  std::stringstream buffer;
  buffer << f.rdbuf();
  return parse_ascii_map(buffer.str(), path);
}

MapGenerator::MapGenerator(AsciiMap map, int max_steps) : map_(std::move(map)), max_steps_(max_steps) {
  if (max_steps < 1) throw std::invalid_argument("map max_steps must be positive");
}

Layout MapGenerator::generate(RandomSource& rng) const {
  Layout layout;
  layout.grid = map_.grid;
  layout.goal_pos = map_.goal_pos;
  if (map_.agent_pos != kNoPosition) {
    layout.agent_pos = map_.agent_pos;
    layout.agent_dir = map_.agent_dir;
  } else {
    place_agent(layout, {0, 0}, {layout.grid.width(), layout.grid.height()}, rng);
  }
  return layout;
}

}  // namespace irvic::env
