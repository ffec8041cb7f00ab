#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "common/wire/checkpoint_codec.h"
#include "common/wire/envelope.h"
#include "common/wire/parameters_codec.h"
#include "common/wire/rollout_codec.h"

using namespace irvic;

namespace {

std::vector<rollout::FieldSpec> specs() {
  auto s = rollout::common_fields(3);
  s.push_back({"h0", rollout::ElementType::F32, rollout::Axis::Envs, {4}, rollout::ValueCheck::Finite});
  s.push_back({"options_sampled", rollout::ElementType::I32, rollout::Axis::Envs, {}, rollout::ValueCheck::Count, 5});
  return s;
}

rollout::Rollout sample_rollout() {
  rollout::Rollout r(specs(), 2, 3);
  for (auto& f : r.fields()) {
    for (size_t i = 0; i < f.bytes.size(); ++i) f.bytes[i] = static_cast<uint8_t>(i % 2);
  }
  // Valid values everywhere: floats, views and actions.
  for (float* p = r.field(rollout::field::kRewards).as<float>(); p < r.field(rollout::field::kRewards).as<float>() + 6; ++p)
    *p = 0.5f;
  std::memset(r.field(rollout::field::kBehaviourLogp).bytes.data(), 0, r.field(rollout::field::kBehaviourLogp).bytes.size());
  std::memset(r.field("h0").bytes.data(), 0, r.field("h0").bytes.size());
  for (int e = 0; e < 3; ++e) r.field("options_sampled").as<int32_t>()[e] = 2;
  r.param_version = 7;
  r.episodes.push_back({1.5f, 12, true});
  return r;
}

std::string reason_of(const proto::Rollout& r, int steps = 2, int max_envs = 8) {
  try {
    wire::validate_rollout(r, specs(), steps, max_envs);
  } catch (const wire::WireError& e) {
    return e.reason();
  }
  return "ok";
}

proto::Tensor& tensor(proto::Rollout& r, const std::string& name) {
  for (auto& t : *r.mutable_tensors()) {
    if (t.name() == name) return *t.mutable_tensor();
  }
  throw std::out_of_range(name);
}

}  // namespace

TEST(TensorCodecTest, RoundTripKeepsBytesDtypeAndShape) {
  const std::vector<float> v = {1.5f, -2.0f, 3.25f, 0.0f, 7.0f, 8.0f};
  proto::Tensor t;
  wire::encode_tensor(&t, {2, 3}, v.data());
  EXPECT_EQ(t.data().size(), 24u);
  const auto back = wire::decode_tensor<float>(t, "x", {2, 3});
  EXPECT_EQ(back.shape, (std::vector<int64_t>{2, 3}));
  for (int i = 0; i < 6; ++i) EXPECT_EQ(back.data[i], v[i]);
}

TEST(TensorCodecTest, WrongDtypeShapeOrByteCountIsRejected) {
  const std::vector<int16_t> v = {1, 2, 3, 4};
  proto::Tensor t;
  wire::encode_tensor(&t, {4}, v.data());
  EXPECT_THROW(wire::decode_tensor<float>(t, "x"), wire::WireError);
  EXPECT_THROW(wire::decode_tensor<int16_t>(t, "x", {2, 2}), wire::WireError);
  t.set_data(t.data().substr(0, 6));
  try {
    wire::decode_tensor<int16_t>(t, "x");
    FAIL();
  } catch (const wire::WireError& e) {
    EXPECT_EQ(e.reason(), "bad_shape");
  }
  t.clear_shape();
  t.add_shape(-3);
  EXPECT_THROW(wire::decode_tensor<int16_t>(t, "x"), wire::WireError);
}

TEST(EnvelopeTest, RoundTripAndHeaderChecks) {
  proto::Envelope e = wire::make_envelope("run-a");
  e.mutable_heartbeat()->set_actor_id(3);
  const std::string bytes = wire::encode_envelope(e);
  proto::Envelope back;
  EXPECT_EQ(wire::decode_envelope(bytes.data(), bytes.size(), "run-a", &back), wire::DecodeStatus::Ok);
  EXPECT_EQ(back.heartbeat().actor_id(), 3);
  EXPECT_EQ(wire::decode_envelope(bytes.data(), bytes.size(), "run-b", &back), wire::DecodeStatus::WrongRunId);
  EXPECT_EQ(wire::decode_envelope(bytes.data(), bytes.size(), "", &back), wire::DecodeStatus::Ok);
  e.set_protocol_version(wire::kProtocolVersion + 1);
  const std::string v2 = wire::encode_envelope(e);
  EXPECT_EQ(wire::decode_envelope(v2.data(), v2.size(), "", &back), wire::DecodeStatus::WrongVersion);
  const std::string garbage = "\xff\xff\xff\xff\x0f";
  EXPECT_EQ(wire::decode_envelope(garbage.data(), garbage.size(), "", &back), wire::DecodeStatus::Undecodable);
  proto::Envelope empty = wire::make_envelope("run-a");
  const std::string eb = wire::encode_envelope(empty);
  EXPECT_EQ(wire::decode_envelope(eb.data(), eb.size(), "", &back), wire::DecodeStatus::Empty);
}

TEST(RolloutCodecTest, RoundTripRestoresEveryField) {
  const rollout::Rollout r = sample_rollout();
  proto::Rollout p;
  wire::encode_rollout(r, &p);
  EXPECT_EQ(p.param_version(), 7u);
  ASSERT_EQ(p.episodes_size(), 1);
  EXPECT_EQ(p.episodes(0).length(), 12);
  const auto view = wire::validate_rollout(p, specs(), 2, 8);
  ASSERT_EQ(view.fields.size(), r.fields().size());
  for (size_t i = 0; i < r.fields().size(); ++i) {
    EXPECT_EQ(std::memcmp(view.fields[i], r.fields()[i].bytes.data(), r.fields()[i].bytes.size()), 0) << i;
  }
}

TEST(RolloutCodecTest, EveryKindOfBadRolloutIsRejectedWithItsReason) {
  proto::Rollout good;
  wire::encode_rollout(sample_rollout(), &good);
  EXPECT_EQ(reason_of(good), "ok");

  proto::Rollout r = good;
  tensor(r, rollout::field::kRewards).mutable_data()->replace(0, 4, "\x00\x00\xc0\x7f", 4);  // NaN
  EXPECT_EQ(reason_of(r), "non_finite");

  r = good;
  const float inf = INFINITY;
  tensor(r, "h0").mutable_data()->replace(4, 4, reinterpret_cast<const char*>(&inf), 4);
  EXPECT_EQ(reason_of(r), "non_finite");

  r = good;
  (*tensor(r, rollout::field::kActions).mutable_data())[1] = 9;
  EXPECT_EQ(reason_of(r), "bad_value");

  r = good;
  (*tensor(r, rollout::field::kViews).mutable_data())[0] = 11;  // object type 11 does not exist
  EXPECT_EQ(reason_of(r), "bad_value");

  r = good;
  (*tensor(r, rollout::field::kDones).mutable_data())[0] = 2;
  EXPECT_EQ(reason_of(r), "bad_value");

  r = good;
  const int32_t zero = 0;
  tensor(r, "options_sampled").mutable_data()->replace(0, 4, reinterpret_cast<const char*>(&zero), 4);
  EXPECT_EQ(reason_of(r), "bad_value") << "a count of 0 options";

  r = good;
  const float extreme = 3e38f;  // finite, but no MiniGrid reward
  tensor(r, rollout::field::kRewards).mutable_data()->replace(0, 4, reinterpret_cast<const char*>(&extreme), 4);
  EXPECT_EQ(reason_of(r), "out_of_range");

  r = good;
  tensor(r, rollout::field::kPositions).set_shape(0, 5);
  EXPECT_EQ(reason_of(r), "bad_shape");

  r = good;
  tensor(r, rollout::field::kRewards).set_dtype(proto::Tensor::FLOAT64);
  EXPECT_EQ(reason_of(r), "bad_dtype");

  r = good;
  r.mutable_tensors()->RemoveLast();
  EXPECT_EQ(reason_of(r), "missing_tensor");

  EXPECT_EQ(reason_of(good, 5), "bad_shape");    // the run uses 5 steps
  EXPECT_EQ(reason_of(good, 2, 2), "bad_shape");  // more envs than the actor has

  r = good;
  r.mutable_episodes(0)->set_episode_return(NAN);
  EXPECT_EQ(reason_of(r), "non_finite");
}

TEST(ParametersCodecTest, RoundTripAndNonFiniteRejection) {
  std::vector<float> flat = {0.5f, 1.0f, -2.0f};
  const std::vector<float> k = {4.0f};
  proto::Parameters p;
  wire::encode_parameters(&p, 12, "sig", flat.data(), 3, {{"K", {1}, k.data(), 1}});
  auto d = wire::decode_parameters(p);
  EXPECT_EQ(d.version, 12u);
  EXPECT_EQ(d.signature, "sig");
  ASSERT_EQ(d.flat.numel(), 3);
  EXPECT_EQ(d.flat.data[2], -2.0f);
  ASSERT_EQ(d.state.size(), 1u);
  EXPECT_EQ(d.state[0].name, "K");
  EXPECT_EQ(d.state[0].data[0], 4.0f);
  flat[1] = NAN;
  wire::encode_parameters(&p, 13, "sig", flat.data(), 3, {});
  EXPECT_THROW(wire::decode_parameters(p), wire::WireError);
}

TEST(ParametersCodecTest, SharedMemoryNoticeCarriesStateButNoValuesAndMustNotCarryBoth) {
  const std::vector<float> k = {4.0f};
  proto::Parameters p;
  wire::encode_parameter_notice(&p, 12, "sig", {{"K", {1}, k.data(), 1}});
  auto d = wire::decode_parameters(p);
  EXPECT_TRUE(d.in_shared_memory);
  EXPECT_EQ(d.version, 12u);
  EXPECT_EQ(d.flat.data, nullptr);
  ASSERT_EQ(d.state.size(), 1u);
  EXPECT_EQ(d.state[0].data[0], 4.0f);
  const std::vector<float> flat = {1.0f, 2.0f};
  wire::encode_tensor(p.mutable_flat(), {2}, flat.data());
  EXPECT_THROW(wire::decode_parameters(p), wire::WireError);
  // Re-encoding with values clears the notice flag.
  wire::encode_parameters(&p, 13, "sig", flat.data(), 2, {});
  d = wire::decode_parameters(p);
  EXPECT_FALSE(d.in_shared_memory);
  EXPECT_EQ(d.flat.numel(), 2);
}

TEST(CheckpointCodecTest, RoundTripKeepsEverything) {
  wire::CheckpointData d;
  d.run_id = "abc";
  d.version = 99;
  d.env_steps = 12345;
  d.updates = 98;
  d.episodes = 77;
  d.dropped_rollouts = 3;
  d.elapsed_s = 12.5;
  d.model_signature = "m";
  d.parameters = {1, 2, 3};
  d.method_state.arrays = {{"opt", {2}, {0.1f, 0.2f}}};
  d.method_state.add_count("updates", (uint64_t{1} << 40) + 7);  // beyond a float's 24 bits
  d.method_state.add_values("history", std::vector<double>{0.1, 1.0 / 3.0});
  d.config_text = "name: 'x'";
  d.rng_state = {1, 2, 3, 4};
  const auto back = wire::decode_checkpoint(wire::encode_checkpoint(d));
  EXPECT_EQ(back.run_id, "abc");
  EXPECT_EQ(back.version, 99u);
  EXPECT_EQ(back.env_steps, 12345u);
  EXPECT_EQ(back.updates, 98u);
  EXPECT_EQ(back.episodes, 77u);
  EXPECT_EQ(back.dropped_rollouts, 3u);
  EXPECT_EQ(back.elapsed_s, 12.5);
  EXPECT_EQ(back.parameters, d.parameters);
  ASSERT_EQ(back.method_state.arrays.size(), 1u);
  EXPECT_EQ(back.method_state.arrays[0].values, d.method_state.arrays[0].values);
  EXPECT_EQ(back.method_state.count("updates"), (uint64_t{1} << 40) + 7);
  EXPECT_EQ(back.method_state.values_of("history"), (std::vector<double>{0.1, 1.0 / 3.0})) << "doubles, exactly";
  EXPECT_THROW(back.method_state.count("episodes"), std::invalid_argument);
  EXPECT_EQ(back.rng_state, d.rng_state);
  EXPECT_FALSE(back.best_by_validation.has_value());
  EXPECT_THROW(wire::decode_checkpoint("garbage\xff"), wire::WireError);
}

// A checkpoint file is a header (magic, payload length, CRC-32) and the
// payload: a cut, an empty file or one flipped bit anywhere is refused.
TEST(CheckpointCodecTest, ATruncatedEmptyOrBitFlippedCheckpointIsRefusedAndABarePayloadStillReads) {
  wire::CheckpointData d;
  d.version = 7;
  d.parameters.assign(1000, 0.5f);
  d.rng_state = {1, 2, 3, 4};
  const std::string bytes = wire::encode_checkpoint(d);
  auto reason = [](const std::string& b) {
    try {
      wire::decode_checkpoint(b);
    } catch (const wire::WireError& e) {
      return e.reason();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(reason(bytes.substr(0, bytes.size() - 1)), "truncated");
  EXPECT_EQ(reason(bytes.substr(0, 10)), "truncated");
  EXPECT_EQ(reason(""), "incomplete") << "an empty file parses as an empty message without the required fields";
  for (size_t at : {size_t{25}, bytes.size() / 2, bytes.size() - 1}) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
    EXPECT_EQ(reason(flipped), "checksum") << "byte " << at;
  }
  std::string flipped_length = bytes;
  flipped_length[8] = static_cast<char>(flipped_length[8] ^ 0x01);
  EXPECT_EQ(reason(flipped_length), "truncated") << "the header's length no longer matches";
  // Checkpoints written before the header: the bare protobuf payload.
  const auto legacy = wire::decode_checkpoint(bytes.substr(20));
  EXPECT_EQ(legacy.version, 7u);
  EXPECT_EQ(legacy.parameters, d.parameters);
}

TEST(CheckpointCodecTest, KeepsTheBestByValidationWithItsCountsAsIntegers) {
  wire::CheckpointData d;
  d.version = 5;
  d.parameters = {1, 2};
  d.rng_state = {1, 2, 3, 4};
  wire::BestByValidation b;
  b.version = (uint64_t{1} << 40) + 3;  // beyond a float's 24 bits
  b.env_steps = 10000001;
  b.validation.episodes = 256;
  b.validation.success_rate = 0.90234375;
  b.validation.average_return = 0.3145612345678;
  b.validation.episode_length = 90.08984375;
  b.validation.rooms_reached = 5.93359375;
  b.parameters = {0.5f, -0.5f};
  d.best_by_validation = b;
  const auto back = wire::decode_checkpoint(wire::encode_checkpoint(d));
  ASSERT_TRUE(back.best_by_validation.has_value());
  EXPECT_EQ(back.best_by_validation->version, b.version);
  EXPECT_EQ(back.best_by_validation->env_steps, b.env_steps);
  EXPECT_EQ(back.best_by_validation->validation.episodes, 256);
  EXPECT_EQ(back.best_by_validation->validation.average_return, b.validation.average_return);
  EXPECT_EQ(back.best_by_validation->validation.rooms_reached, b.validation.rooms_reached);
  EXPECT_EQ(back.best_by_validation->parameters, b.parameters);
}

// Checkpoints written before best_by_validation was a field kept it in
// method_state; they resume with the same best.
TEST(CheckpointCodecTest, ReadsTheBestByValidationOfAnOlderCheckpointFromItsMethodState) {
  wire::CheckpointData d;
  d.version = 5;
  d.parameters = {1, 2};
  d.rng_state = {1, 2, 3, 4};
  std::vector<float> summary;
  rollout::append_count(1563, summary);
  rollout::append_count(500160, summary);
  for (float v : {256.0f, 0.75f, 0.25f, 80.5f, 4.5f}) summary.push_back(v);
  d.method_state.arrays = {{"curriculum", {1}, {4.0f}},
                    {"evaluation.best", {9}, summary},
                    {"evaluation.best_parameters", {2}, {0.5f, -0.5f}}};
  const auto back = wire::decode_checkpoint(wire::encode_checkpoint(d));
  ASSERT_TRUE(back.best_by_validation.has_value());
  EXPECT_EQ(back.best_by_validation->version, 1563u);
  EXPECT_EQ(back.best_by_validation->env_steps, 500160u);
  EXPECT_EQ(back.best_by_validation->validation.episodes, 256);
  EXPECT_EQ(back.best_by_validation->validation.success_rate, 0.75);
  EXPECT_EQ(back.best_by_validation->validation.rooms_reached, 4.5);
  EXPECT_EQ(back.best_by_validation->parameters, (std::vector<float>{0.5f, -0.5f}));
  ASSERT_EQ(back.method_state.arrays.size(), 1u) << "the method's own state only";
  EXPECT_EQ(back.method_state.arrays[0].name, "curriculum");
}
