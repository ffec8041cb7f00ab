#pragma once
// The frozen model of a transfer run on the wire (Welcome.frozen_model).
#include "common/bonus/frozen_model.h"
#include "irvic/wire.pb.h"

namespace irvic::wire {

void encode_frozen_model(const bonus::FrozenModel& model, proto::FrozenModel* out);
// Throws WireError on a malformed message or non-finite values.
bonus::FrozenModel decode_frozen_model(const proto::FrozenModel& message);

}  // namespace irvic::wire
