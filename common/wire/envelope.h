#pragma once
// Envelope framing: every message carries the protocol version and run id.
#include <string>

#include "irvic/wire.pb.h"

namespace irvic::wire {

constexpr uint32_t kProtocolVersion = 1;

std::string encode_envelope(const proto::Envelope& envelope);

enum class DecodeStatus { Ok, Undecodable, WrongVersion, WrongRunId, Empty };
const char* decode_status_name(DecodeStatus s);

// Parses and checks the header. An empty `expected_run_id` accepts any run.
DecodeStatus decode_envelope(const void* data, size_t size, const std::string& expected_run_id,
                             proto::Envelope* out);

// A fresh envelope with the header filled in.
proto::Envelope make_envelope(const std::string& run_id);

}  // namespace irvic::wire
