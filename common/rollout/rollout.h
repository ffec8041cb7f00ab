#pragma once
// One actor's rollout as plain arrays: T steps of M envs, the fields every
// method needs plus the method's own (declared as FieldSpecs). No torch, no
// protobuf: the wire codec and the learner's batcher read these specs.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace irvic::rollout {

enum class ElementType : uint8_t { F32, U8, I16, I32 };
size_t element_size(ElementType t);

// Where the env axis sits, and how many steps the leading axis has.
enum class Axis : uint8_t {
  Steps,         // [T][M][trailing...]
  StepsPlusOne,  // [T+1][M][trailing...]: observations, incl. the bootstrap one
  Envs,          // [M][trailing...]
};

// What a received field's values must satisfy (checked on arrival, so that
// bad input is dropped before it can index anything).
enum class ValueCheck : uint8_t {
  None,
  Finite,     // f32: no NaN or infinity, and within [min_value, max_value]
  Action,     // u8 < 7
  Flag,       // u8 0 or 1
  Direction,  // u8 < 4
  ViewCells,  // u8 triples (type < 11, colour < 6, state < 3)
  Index,      // i32 in [0, index_bound)
  Count,      // i32 in [1, index_bound): a number of things that cannot be 0
};

struct FieldSpec {
  std::string name;
  ElementType type;
  Axis axis;
  std::vector<int64_t> trailing;
  ValueCheck check = ValueCheck::None;
  int32_t index_bound = 0;  // ValueCheck::Index
  // ValueCheck::Finite: the range a correct actor's values lie in. A finite
  // but extreme value (a reward of 3e38) would make the update's loss
  // non-finite, so it is dropped on arrival like a NaN.
  float min_value = -std::numeric_limits<float>::max();
  float max_value = std::numeric_limits<float>::max();
};

// Field names shared by every method.
namespace field {
constexpr const char* kViews = "views";                     // u8 [T+1][M][V*V*3] MiniGrid view cells
constexpr const char* kDirections = "directions";           // u8 [T+1][M]
constexpr const char* kPositions = "positions";             // i16 [T+1][M][2] agent (x, y)
constexpr const char* kGoals = "goals";                     // i16 [T+1][M][2] goal (x, y), -1 when none
// The agent cell right after step t, before an ended episode is reset (so
// the last entry of an episode is its final state s_f).
constexpr const char* kEndPositions = "end_positions";      // i16 [T][M][2]
constexpr const char* kActions = "actions";                 // u8 [T][M]
constexpr const char* kRewards = "rewards";                 // f32 [T][M] extrinsic reward R_e
constexpr const char* kDones = "dones";                     // u8 [T][M] the episode ended with this step
constexpr const char* kBehaviourLogp = "behaviour_logp";    // f32 [T][M] log mu(a_t | .)
}  // namespace field

// The common fields for a given view size.
std::vector<FieldSpec> common_fields(int view_size);

std::vector<int64_t> full_shape(const FieldSpec& spec, int num_steps, int num_envs);

struct Field {
  FieldSpec spec;
  std::vector<uint8_t> bytes;  // row-major, full_shape(spec, T, M)

  template <typename T>
  T* as() { return reinterpret_cast<T*>(bytes.data()); }
  template <typename T>
  const T* as() const { return reinterpret_cast<const T*>(bytes.data()); }
};

struct EpisodeRecord {
  float episode_return = 0.0f;
  int32_t length = 0;
  bool success = false;
};

// Buffers are allocated once (constructor) and reused for every rollout.
class Rollout {
 public:
  Rollout(std::vector<FieldSpec> specs, int num_steps, int num_envs);

  int num_steps() const { return num_steps_; }
  int num_envs() const { return num_envs_; }
  std::vector<Field>& fields() { return fields_; }
  const std::vector<Field>& fields() const { return fields_; }
  Field& field(const std::string& name);
  const Field& field(const std::string& name) const;

  uint64_t param_version = 0;
  std::vector<EpisodeRecord> episodes;  // episodes that ended during this rollout

 private:
  int num_steps_;
  int num_envs_;
  std::vector<Field> fields_;
};

}  // namespace irvic::rollout
