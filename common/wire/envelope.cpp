#include "common/wire/envelope.h"

namespace irvic::wire {

std::string encode_envelope(const proto::Envelope& envelope) {
  std::string out;
  envelope.SerializeToString(&out);
  return out;
}

const char* decode_status_name(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::Ok: return "ok";
    case DecodeStatus::Undecodable: return "undecodable";
    case DecodeStatus::WrongVersion: return "wrong_version";
    case DecodeStatus::WrongRunId: return "wrong_run_id";
    case DecodeStatus::Empty: return "empty_payload";
  }
  return "?";
}

DecodeStatus decode_envelope(const void* data, size_t size, const std::string& expected_run_id,
                             proto::Envelope* out) {
  if (size > static_cast<size_t>(INT32_MAX) || !out->ParseFromArray(data, static_cast<int>(size))) {
    return DecodeStatus::Undecodable;
  }
  if (out->protocol_version() != kProtocolVersion) return DecodeStatus::WrongVersion;
  if (!expected_run_id.empty() && out->run_id() != expected_run_id) return DecodeStatus::WrongRunId;
  if (out->payload_case() == proto::Envelope::PAYLOAD_NOT_SET) return DecodeStatus::Empty;
  return DecodeStatus::Ok;
}

proto::Envelope make_envelope(const std::string& run_id) {
  proto::Envelope e;
  e.set_protocol_version(kProtocolVersion);
  e.set_run_id(run_id);
  return e;
}

}  // namespace irvic::wire
