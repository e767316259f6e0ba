// The card's primitive behind the uplink's remote site (primitive_host.hpp).
#include "board/linux/primitive_host.hpp"

namespace gcmsc::board {

ValidationError BoardPrimitiveHost::start(const GcmscParams& p) {
  const ValidationError e = prim_.start(p, q_);
  if (e.ok()) pending_ = true;
  return e;
}

void BoardPrimitiveHost::abort(GcmscResult cause) {
  pending_ = false;
  prim_.abort(cause);
  if (exec_ != nullptr && exec_->state() == ExecState::kRunning) (void)exec_->requestStop();
}

void BoardPrimitiveHost::poll() {
  if (!pending_ || exec_ == nullptr) return;
  if (!prim_.running()) {
    pending_ = false;
    return;
  }
  // Still stopping the previous primitive. A fault is not cleared from here: requestStart()
  // refuses, and the station gets kAborted.
  if (exec_->state() == ExecState::kStopping) return;
  if (gate_ != nullptr && !gate_(gate_ctx_)) return;
  pending_ = false;
  if (exec_->requestStart() != ExecStatus::kOk) {
    ++refused_;
    prim_.abort(GcmscResult::kAborted);
  }
}

}  // namespace gcmsc::board
