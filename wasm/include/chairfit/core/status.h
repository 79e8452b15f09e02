// Status: how every fallible core operation reports failure. Exceptions never cross into JS
// (the core is built with -fno-exceptions); expected outcomes such as "no seat found" are a
// Status with a code and a human-readable message, not a crash.
#pragma once
#include <string>
#include <utility>

namespace chairfit {

enum class StatusCode {
  Ok = 0,
  InvalidInput,      // malformed file, bad JSON, out-of-range accessor, NaN ...
  Unsupported,       // a required extension or feature the core cannot handle
  NoSeat,            // a valid model with no surface a person could sit on
  TooLarge,          // over the size limits in LoadLimits
  SuspectScale,      // a model that looks drawn at another scale, refused until the caller chooses one
};

struct Status {
  StatusCode code = StatusCode::Ok;
  std::string message;  // one line, names the problem; empty when ok

  bool ok() const { return code == StatusCode::Ok; }
  static Status success() { return {}; }
  static Status error(StatusCode c, std::string m) { return {c, std::move(m)}; }
};

const char* statusCodeName(StatusCode code);

}  // namespace chairfit
