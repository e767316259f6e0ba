// The session log of gcmsc-umi's stations (send, monitor): one JSON record a line,
// {"t":..,"event":..,<fields>,"text":..}, with the same fields for every command and telemetry
// message in both stations' logs; and reading it back (replay prints it, resend sends its
// logged primitives again).
#pragma once

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/uplink/messages.hpp"
#include "tools/umi/sequence.hpp"

namespace gcmsc::umi {

std::string jsonEscape(const std::string& s);
std::string num(double v);  ///< "%.6g"; "null" if not finite (JSON has no nan/inf)

/// The session log: one JSON record a line, {"t":..,"event":..,<fields>,"text":..}, flushed
/// after each record (a killed process leaves every record written before it).
class SessionLog {
 public:
  bool open(const std::string& path);  ///< empty path: no log (true)
  void record(double t, const char* event, const std::string& fields, const std::string& text);

 private:
  std::ofstream f_;
};

/// The JSON fields a logged message carries (without braces), the same in both stations' logs.
std::string statusJson(const uplink::StatusBlock& s);
std::string statusReportJson(const uplink::StatusReport& r);
std::string replyJson(const uplink::CommandReply& r);
std::string resultJson(const uplink::ResultReport& r);
/// A kGripperResult in the paper's units: width [mm], force [N], elapsed [ms].
std::string gripperResultJson(const uplink::GripperReport& g);
/// A sent kGripper: the order in the paper's units and its payload.
std::string gripperTxFields(const uplink::GripperOrder& g, const std::string& name);
std::string authorityJson(const uplink::AuthorityNotice& a);
/// Lower-case hex digits of d[0, n).
std::string hex(const std::uint8_t* d, std::size_t n);
/// A "tx" record's fields: type, command_id, and the encoded payload (payload_hex, step,
/// accept) of a primitive or the name (what, handover_to) of a simple command.
std::string txFields(uplink::MsgType t, std::uint32_t id, const uplink::PrimitiveCommand* pc,
                     const uplink::SimpleCommand* sc, const std::string& name);

/// The primitives a session log sent (its "tx" start/queue records, in order: parameter sets
/// and accept masks decoded from the logged payloads and validated again) as a sequence that
/// sendSequence() can send again: only those the remote accepted (a logged reply "accepted";
/// each one left out is described in skipped, file:line), or with all every one. False and
/// err (file:line) if none is left or one is bad; then seq is as it was and nothing is sent
/// (skipped still says what a log with nothing accepted left out).
bool loadLoggedSequence(const std::string& path, bool all, Sequence& seq,
                        std::vector<std::string>& skipped, std::string& err);

/// Prints a session log back (every record's text, with its time) on out; a line that is not a
/// record or a logged command that does not verify is named (file:line) on err. Exit code: the end
/// record's exit code; 2 if the log cannot be opened, a line is not a record, or with verify a
/// logged command does not decode and validate or the end record is missing.
int replayLog(const std::string& path, bool verify, std::FILE* out = stdout,
              std::FILE* err = stderr);

}  // namespace gcmsc::umi
