#include "tools/envcheck/fixture_check.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>
#include <vector>

#include "common/env/env_spec.h"
#include "common/env/gridworld.h"
#include "common/env/view.h"

namespace irvic::tools {
namespace {

using nlohmann::json;
using namespace irvic::env;

// The file does not follow the format.
struct FormatError {
  std::string message;
};
// The file is well formed but our env behaves differently.
struct Mismatch {
  std::string message;
};

// A JSON value and the path that reached it, so errors name the field.
class Field {
 public:
  Field(const json& value, std::string path) : value_(value), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  bool is_null() const { return value_.is_null(); }

  Field operator[](const std::string& key) const {
    if (!value_.is_object()) fail("expected an object");
    auto it = value_.find(key);
    if (it == value_.end()) throw FormatError{join(key) + ": missing"};
    return Field(*it, join(key));
  }
  Field operator[](size_t i) const {
    if (!value_.is_array()) fail("expected an array");
    if (i >= value_.size()) fail("expected at least " + std::to_string(i + 1) + " elements");
    return Field(value_[i], path_ + "[" + std::to_string(i) + "]");
  }
  size_t size() const {
    if (!value_.is_array()) fail("expected an array");
    return value_.size();
  }
  size_t size_exactly(size_t n) const {
    if (size() != n) fail("expected " + std::to_string(n) + " elements, found " + std::to_string(value_.size()));
    return n;
  }
  long long as_int() const {
    if (!value_.is_number_integer()) fail("expected an integer");
    return value_.get<long long>();
  }
  int as_int_in(long long low, long long high) const {
    const long long v = as_int();
    if (v < low || v > high) {
      fail("value " + std::to_string(v) + " outside [" + std::to_string(low) + ", " + std::to_string(high) + "]");
    }
    return static_cast<int>(v);
  }
  double as_double() const {
    if (!value_.is_number()) fail("expected a number");
    return value_.get<double>();
  }
  bool as_bool() const {
    if (!value_.is_boolean()) fail("expected true or false");
    return value_.get<bool>();
  }
  std::string as_string() const {
    if (!value_.is_string()) fail("expected a string");
    return value_.get<std::string>();
  }
  Vec2 as_pos(int width, int height) const {
    size_exactly(2);
    return {(*this)[0].as_int_in(0, width - 1), (*this)[1].as_int_in(0, height - 1)};
  }
  Cell as_cell() const {
    size_exactly(3);
    return Cell{static_cast<ObjectType>((*this)[0].as_int_in(0, kNumObjectTypes - 1)),
                static_cast<Colour>((*this)[1].as_int_in(0, kNumColours - 1)),
                static_cast<DoorState>((*this)[2].as_int_in(0, kNumDoorStates - 1))};
  }

  [[noreturn]] void fail(const std::string& what) const { throw FormatError{path_ + ": " + what}; }

 private:
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const json& value_;
  std::string path_;
};

std::string text(Vec2 p) { return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")"; }
std::string text(Cell c) {
  return "[" + std::to_string(static_cast<int>(c.type)) + "," + std::to_string(static_cast<int>(c.colour)) + "," +
         std::to_string(static_cast<int>(c.state)) + "]";
}

std::string text(long long v) { return std::to_string(v); }
std::string text(int v) { return std::to_string(v); }
std::string text(bool v) { return v ? "true" : "false"; }
std::string text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

template <typename T>
void expect_equal(const T& expected, const T& actual, const std::string& where) {
  if (!(expected == actual)) {
    std::ostringstream os;
    os << where << ": recorded " << text(expected) << ", ours " << text(actual);
    throw Mismatch{os.str()};
  }
}

EnvSpec spec_from(const Field& env) {
  EnvSpec spec;
  const std::string family = env["family"].as_string();
  const Field params = env["params"];
  if (family == "MultiRoom") {
    spec.family = Family::MultiRoom;
    spec.min_rooms = params["minNumRooms"].as_int_in(1, 100);
    spec.max_rooms = params["maxNumRooms"].as_int_in(1, 100);
    spec.max_room_size = params["maxRoomSize"].as_int_in(4, 1000);
    const int width = params["width"].as_int_in(6, 1000);
    const int height = params["height"].as_int_in(6, 1000);
    if (width != height) params["height"].fail("non-square MultiRoom grids are not supported");
    spec.grid_size = width;
  } else if (family == "FourRooms") {
    spec.family = Family::FourRooms;
  } else {
    env["family"].fail("unknown family '" + family + "' (expected MultiRoom or FourRooms)");
  }
  spec.view_size = env["agent_view_size"].as_int_in(3, kMaxViewSize);
  if (spec.view_size % 2 == 0) env["agent_view_size"].fail("must be odd");
  if (env["see_through_walls"].as_bool()) env["see_through_walls"].fail("only false is supported");
  spec.max_steps = env["max_steps"].as_int_in(1, 1 << 30);
  return spec;
}

Grid grid_from(const Field& grid) {
  const int width = grid["width"].as_int_in(1, 1000);
  const int height = grid["height"].as_int_in(1, 1000);
  const Field encoded = grid["encoded"];
  encoded.size_exactly(static_cast<size_t>(width));
  Grid g(width, height);
  for (int x = 0; x < width; ++x) {
    const Field column = encoded[static_cast<size_t>(x)];
    column.size_exactly(static_cast<size_t>(height));
    for (int y = 0; y < height; ++y) g.set({x, y}, column[static_cast<size_t>(y)].as_cell());
  }
  return g;
}

void compare_grids(const Grid& expected, const Grid& actual, const std::string& where) {
  expect_equal(expected.width(), actual.width(), where + ".width");
  expect_equal(expected.height(), actual.height(), where + ".height");
  for (int x = 0; x < expected.width(); ++x) {
    for (int y = 0; y < expected.height(); ++y) {
      expect_equal(expected.at({x, y}), actual.at({x, y}),
                   where + ".encoded[" + std::to_string(x) + "][" + std::to_string(y) + "]");
    }
  }
}

void compare_observation(const Field& obs, const GridWorld& world, int view_size) {
  Cell view[kMaxViewSize * kMaxViewSize];
  observe_view(world.grid(), world.agent_pos(), world.agent_dir(), view_size, view);
  const Field image = obs["image"];
  image.size_exactly(static_cast<size_t>(view_size));
  for (int vx = 0; vx < view_size; ++vx) {
    const Field column = image[static_cast<size_t>(vx)];
    column.size_exactly(static_cast<size_t>(view_size));
    for (int vy = 0; vy < view_size; ++vy) {
      expect_equal(column[static_cast<size_t>(vy)].as_cell(), view[vx * view_size + vy],
                   column.path() + "[" + std::to_string(vy) + "]");
    }
  }
  expect_equal(obs["direction"].as_int_in(0, 3), world.agent_dir(), obs.path() + ".direction");
}

std::vector<RecordedDraw> draws_from(const Field& draws) {
  std::vector<RecordedDraw> out(draws.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const Field d = draws[i];
    d.size_exactly(4);
    const auto low = static_cast<int>(d[0].as_int());
    const auto high = static_cast<int>(d[1].as_int());
    const auto value = static_cast<int>(d[2].as_int());
    if (value < low || value >= high) d.fail("value outside [low, high)");
    out[i] = RecordedDraw{low, high, value, static_cast<DrawSite>(d[3].as_int_in(0, 5))};
  }
  return out;
}

// Regenerates the episode's world from its recorded draws.
void check_generator(const Field& ep, const LayoutGenerator& generator, const Grid& recorded_grid, Vec2 start,
                     int start_dir, Vec2 goal) {
  ScriptedRandom script(draws_from(ep["rng_draws"]));
  Layout layout;
  try {
    layout = generator.generate(script);
  } catch (const ReplayMismatch& e) {
    throw Mismatch{ep.path() + ".rng_draws: " + e.what()};
  }
  const std::string where = ep.path();
  expect_equal(static_cast<long long>(ep["rng_draw_count"].as_int()), static_cast<long long>(script.consumed()),
               where + ".rng_draw_count (draws our generator made)");
  compare_grids(recorded_grid, layout.grid, where + ".grid");
  expect_equal(start, layout.agent_pos, where + ".agent_start.pos");
  expect_equal(start_dir, layout.agent_dir, where + ".agent_start.dir");
  expect_equal(goal, layout.goal_pos, where + ".goal_pos");

  const Field rooms = ep["rooms"];
  if (rooms.is_null()) {
    expect_equal(0, static_cast<int>(layout.rooms.size()), where + ".rooms (count)");
    return;
  }
  expect_equal(static_cast<int>(rooms.size()), static_cast<int>(layout.rooms.size()), where + ".rooms (count)");
  const int w = recorded_grid.width();
  const int h = recorded_grid.height();
  for (size_t i = 0; i < rooms.size(); ++i) {
    const Field r = rooms[i];
    const Room& ours = layout.rooms[i];
    expect_equal(r["top"].as_pos(w, h), ours.top, r.path() + ".top");
    const Field size = r["size"];
    size.size_exactly(2);
    expect_equal(Vec2{size[0].as_int_in(1, w), size[1].as_int_in(1, h)}, ours.size, r.path() + ".size");
    expect_equal(r["entry_door"].as_pos(w, h), ours.entry_door, r.path() + ".entry_door");
    const Field exit = r["exit_door"];
    const Vec2 recorded_exit = exit.is_null() ? kNoPosition : exit.as_pos(w, h);
    expect_equal(recorded_exit, ours.exit_door.value_or(kNoPosition), r.path() + ".exit_door");
  }
}

using GridChange = std::tuple<int, int, int, int, int>;

// Replays the recorded actions from the recorded world.
int check_dynamics(const Field& ep, const Grid& grid, Vec2 start, int start_dir, Vec2 goal, int max_steps,
                   int view_size) {
  Layout layout;
  layout.grid = grid;
  layout.agent_pos = start;
  layout.agent_dir = start_dir;
  layout.goal_pos = goal;
  GridWorld world;
  world.load(layout, max_steps);
  compare_observation(ep["initial_observation"], world, view_size);

  const Field steps = ep["steps"];
  const int w = grid.width();
  const int h = grid.height();
  for (size_t t = 0; t < steps.size(); ++t) {
    const Field s = steps[t];
    const int action = s["action"].as_int_in(0, kNumActions - 1);
    const Grid before = world.grid();
    const StepOutcome out = world.step(static_cast<Action>(action));
    expect_equal(s["agent_pos"].as_pos(w, h), world.agent_pos(), s.path() + ".agent_pos");
    expect_equal(s["agent_dir"].as_int_in(0, 3), world.agent_dir(), s.path() + ".agent_dir");
    expect_equal(static_cast<int>(s["step_count"].as_int()), world.step_count(), s.path() + ".step_count");
    expect_equal(s["reward"].as_double(), out.reward, s.path() + ".reward");
    expect_equal(s["terminated"].as_bool(), out.terminated, s.path() + ".terminated");
    expect_equal(s["truncated"].as_bool(), out.truncated, s.path() + ".truncated");

    std::vector<GridChange> recorded, ours;
    const Field changes = s["grid_changes"];
    for (size_t i = 0; i < changes.size(); ++i) {
      const Field c = changes[i];
      c.size_exactly(5);
      recorded.emplace_back(c[0].as_int_in(0, w - 1), c[1].as_int_in(0, h - 1), c[2].as_int_in(0, 10),
                            c[3].as_int_in(0, 5), c[4].as_int_in(0, 2));
    }
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const Cell now = world.grid().at({x, y});
        if (now != before.at({x, y})) {
          ours.emplace_back(x, y, static_cast<int>(now.type), static_cast<int>(now.colour),
                            static_cast<int>(now.state));
        }
      }
    }
    std::sort(recorded.begin(), recorded.end());
    if (recorded != ours) {
      throw Mismatch{s.path() + ".grid_changes: recorded " + std::to_string(recorded.size()) +
                     " changed cells, ours differ (" + std::to_string(ours.size()) + " changed)"};
    }
    compare_observation(s["observation"], world, view_size);
  }
  return static_cast<int>(steps.size());
}

void check_document(const json& doc, FixtureReport& report) {
  const Field root(doc, "");
  const std::string format = root["format"].as_string();
  if (format != "minigrid-conformance/1") {
    root["format"].fail("unknown format '" + format + "' (expected minigrid-conformance/1)");
  }
  const Field env = root["env"];
  EnvSpec spec = spec_from(env);
  const auto generator = make_generator(spec);

  const Field episodes = root["episodes"];
  if (episodes.size() == 0) episodes.fail("no episodes");
  for (size_t e = 0; e < episodes.size(); ++e) {
    const Field ep = episodes[e];
    const Grid grid = grid_from(ep["grid"]);
    const int w = grid.width();
    const int h = grid.height();
    if (w != generator->width() || h != generator->height()) {
      ep["grid"].fail("size " + std::to_string(w) + "x" + std::to_string(h) + " does not match the env");
    }
    const Field start = ep["agent_start"];
    const Vec2 start_pos = start["pos"].as_pos(w, h);
    const int start_dir = start["dir"].as_int_in(0, 3);
    const Vec2 goal = ep["goal_pos"].as_pos(w, h);
    const int max_steps = ep["max_steps"].as_int_in(1, 1 << 30);

    if (ep["rng_draws"].is_null()) {
      ++report.generator_unrecorded;
    } else {
      check_generator(ep, *generator, grid, start_pos, start_dir, goal);
      ++report.generator_replays;
    }
    report.steps += check_dynamics(ep, grid, start_pos, start_dir, goal, max_steps, spec.view_size);
    ++report.episodes;
  }
}

}  // namespace

FixtureReport check_fixture_file(const std::string& path) {
  FixtureReport report;
  report.path = path;
  try {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw FormatError{"cannot open the file"};
    std::ostringstream buffer;
    buffer << f.rdbuf();
    json doc;
    try {
      doc = json::parse(buffer.str());
    } catch (const json::parse_error& e) {
      throw FormatError{std::string("not valid JSON: ") + e.what()};
    }
    check_document(doc, report);
    report.passed = true;
  } catch (const FormatError& e) {
    report.failure = "malformed: " + e.message;
  } catch (const Mismatch& e) {
    report.failure = "mismatch: " + e.message;
  } catch (const std::exception& e) {
    report.failure = std::string("error: ") + e.what();
  }
  return report;
}

}  // namespace irvic::tools
